// Refining a collocation result with the multiple-shooting reference: the
// result's contact sequence and trajectory become the shooting problem's
// sequence and initial guess (ceres_gait/shooting/multiple_shooting.h), and the
// collocation's energetic error is
//
//   |W_collocation - W_shooting| / W_shooting
//
// with W the problem's objective (the positive work, or the cost of
// transport of a gait).
//
// The shooting result.json has the keys of a collocation result where they
// apply (problem, model, scheme, knots, usable, message, failed_constraint,
// metrics, trajectory with t, q, qd, tau, lambda, energy per node), with
// method "multiple_shooting" and scheme "multiple_shooting", plus:
//   phases      per phase: contacts (names of the closed contacts), duration
//   collocation the refined result: path, scheme, objective,
//               energetic_error, and sequence (the prescribed sequence as
//               given, "@RESULT_DIR" or phases; null: the result's own)
//   resimulation the solution re-simulated phase by phase
//               (ceres_gait/shooting/resimulation.h): sequence_reproduced,
//               reproduced_up_to_grazes, max_deviation, max_event_offset,
//               extra_events, max_penetration, max_pull, summary, and per
//               phase its events (kind, contact, t from the phase start),
//               deviation, max_event_offset, grazed, and the held
//               simulation's lowest_gap and lowest_normal_force (contact,
//               value, t; null without such a foot); or error
//   shooting    intervals_per_phase, substeps, outer_iterations,
//               ceres_iterations, the options that change the problem
//               (newton_iterations, interior_clearance, work_cost_per_stage,
//               time_gauge and the gauge applied, time_gauge_applied,
//               iterations_per_solve), stationarity (of the last grid),
//               start (the shooting result a new sequence started from, or
//               null: the collocation result), the penalty and the multipliers
//               of every constraint block (group, node, values) the solve ended
//               with, from which ReadRefinement continues, and grids: per grid
//               solved (RefineOnFinerGrids), coarse to fine,
//               intervals_per_phase, substeps, objective, usable,
//               max_violation, stationarity, outer_iterations,
//               ceres_iterations, time_s
// trajectory rows are the shooting nodes (not uniform in time) plus the end
// of the stride; tau and tau_end of a row are the torques at the two ends
// of the interval that starts there (linear in between).
#ifndef CERES_GAIT_STUDIES_REFINE_H_
#define CERES_GAIT_STUDIES_REFINE_H_

#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/shooting/resimulation.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {

// A collocation result read back for refinement.
struct CollocationResult {
  std::string file;  // its result.json
  ProblemSpec spec;
  Trajectory trajectory;   // at the result's knots
  double objective = 0.0;  // metrics.positive_work or cost_of_transport
};

// Reads RESULT_DIR/result.json (or the .json file itself). False with a
// one-line *error naming the file for an unreadable file, a missing field or
// a multiple-shooting result (its nodes are not uniform in time).
bool ReadCollocationResult(const std::string& result_path,
                           CollocationResult* result,
                           std::string* error);

// One grid of a refinement (RefineOnFinerGrids): the solve on
// intervals_per_phase intervals per phase.
struct GridLevel {
  int intervals_per_phase = 0;
  int substeps = 0;  // RK4 steps per interval
  double objective = 0.0;
  bool usable = false;
  double max_violation = 0.0;
  double stationarity = 0.0;  // ShootingSolution::stationarity
  int outer_iterations = 0;
  int ceres_iterations = 0;
  double time_s = 0.0;
};

struct Refinement {
  std::string collocation_path;
  // The shooting result the solve started from (ShootingTrajectoryOnKnots)
  // when it prescribed another sequence than that result's; empty: it
  // started from the collocation result.
  std::string start_path;
  ProblemSpec spec;  // the collocation result's problem
  // The prescribed sequence as given to RefineCollocationResult; empty: the
  // result's own.
  std::string sequence_text;
  std::vector<ShootingPhase> sequence;
  double collocation_objective = 0.0;
  ShootingSolution shooting;
  // |W_collocation - W_shooting| / W_shooting.
  double energetic_error = 0.0;
  // The grids solved, coarse to fine; `shooting` is the last.
  std::vector<GridLevel> grids;
  // `shooting` re-simulated phase by phase by the event-driven simulation
  // (ceres_gait/shooting/resimulation.h); resimulation_error says why not when
  // it could not be.
  Resimulation resimulation;
  std::string resimulation_error;
};

// A GridLevel's figures of a solution integrated with `substeps` RK4 steps
// per interval.
GridLevel GridLevelOf(const ShootingSolution& solution, int substeps);

// The grids a shooting result.json records (its shooting.grids, as
// RefinementJson writes them), coarse to fine, into *levels; a grid without
// substeps (written before they were recorded) gets `default_substeps`.
// False when the list or one of its grids is malformed.
bool GridLevelsFromJson(const nlohmann::json& grids,
                        int default_substeps,
                        std::vector<GridLevel>* levels);

// Reads RESULT_DIR/result.json (or the .json file itself), takes its
// contact sequence (or the one `sequence_text` gives when not empty, parsed
// by ParseContactSequence, with durations completed or scaled to the
// result's stride time as described there) and solves the shooting problem.
// RESULT_DIR may also hold a shooting result when `sequence_text` is given:
// its solution on uniform knots (ShootingTrajectoryOnKnots) is then the
// initial guess of the new sequence, and the energetic error is measured
// against the collocation result that shooting result refined.
// False with a one-line *error for an unreadable result or an unsupported
// sequence; a shooting solve that does not converge returns true with
// refinement->shooting.usable false.
bool RefineCollocationResult(const std::string& result_path,
                             const ShootingOptions& options,
                             const std::string& sequence_text,
                             Refinement* refinement,
                             std::string* error);

// Continues a refinement on finer grids: for each entry of
// `intervals_per_phase` (each a multiple of the previous grid's), the shooting
// problem on that grid started exactly on the previous solution
// (SolveMultipleShootingOnFinerGrid), with `options` otherwise. The last
// solve becomes refinement->shooting and the energetic error is the last
// grid's; every grid adds a row to refinement->grids. Halving the grid is
// how a user sees whether the torque parametrisation has converged: from an
// exact start on the nested grid an exact finer optimum is no worse, so the
// change of the objective from grid to grid measures what the grid costs
// (measured: end points reproducible to about 0.1 %, hopper_hop).
// False with *error for a grid that is not a multiple of the previous one.
bool RefineOnFinerGrids(const std::vector<int>& intervals_per_phase,
                        const ShootingOptions& options,
                        Refinement* refinement,
                        std::string* error);

// How a refinement's objective is named in its reports: "COT" for a cost of
// transport, else "W" (positive work).
const char* ObjectiveName(const Refinement& refinement);

// The grids of a refinement as a Markdown table, one row each: the grid and
// its RK4 steps, the objective and its change against the grid before, usable,
// the worst violation, the stationarity, iterations and time.
std::string GridTable(const Refinement& refinement);

// A contact sequence from text: phases separated by commas, each a set of
// closed contacts ("flight", "L", "R", "LR" for the biped; "flight",
// "stance" for the hopper) with an optional ":duration". Phases without a
// duration are given 0, which RefineCollocationResult replaces by an equal
// share of the stride time the others leave. "@RESULT_DIR" (or
// "@result.json") takes the contact sequence of another collocation result;
// its durations are scaled to the refined result's stride time there (they
// are kept negative here, as proportions).
bool ParseContactSequence(const ProblemSpec& spec,
                          const std::string& text,
                          const ShootingOptions& options,
                          std::vector<ShootingPhase>* phases,
                          std::string* error);

// Reads a shooting result written by WriteRefinement (RESULT_DIR/
// result.json or the file itself, method "multiple_shooting"): its problem,
// and of the solution what a re-simulation needs (the phases, the grid, the
// nodes' times, states and torques). False with a one-line *error naming the
// file and the field that is missing or inconsistent.
bool ReadShootingResult(const std::string& result_path,
                        ProblemSpec* spec,
                        ShootingSolution* solution,
                        std::string* error);

// A shooting solution of `spec` (its nodes are not uniform in time) as a
// collocation-style trajectory on `num_knots` uniform knots over its
// duration, the initial guess of another sequence: q and q' interpolated
// linearly between the nodes (across an impact too: the new solve projects
// its nodes onto their contacts), tau(k) the interval's linear torque at
// the middle of (t_k-1, t_k], lambda zero (a prescribed sequence does not
// read it). num_knots >= 2.
Trajectory ShootingTrajectoryOnKnots(const ProblemSpec& spec,
                                     const ShootingSolution& solution,
                                     int num_knots);

// True when result_path (RESULT_DIR or its result.json) holds a shooting
// result (method "multiple_shooting").
bool IsShootingResult(const std::string& result_path);

// Reads a shooting result back as a refinement to continue
// (RefineOnFinerGrids): ReadShootingResult's solution with its penalty and
// multipliers, the refined collocation (path, objective, the sequence as
// given), the grids solved so far, and in *options what the file records of
// the options it was solved with (intervals_per_phase, substeps,
// iterations_per_solve, newton_iterations, interior_clearance,
// work_cost_per_stage, time_gauge; the others keep their values). A result
// written before the penalty and multipliers were recorded continues from
// zero multipliers and the initial penalty. False with a one-line *error
// naming the file and the field.
bool ReadRefinement(const std::string& result_path,
                    Refinement* refinement,
                    ShootingOptions* options,
                    std::string* error);

// A checkpoint of the solve `refinement` is running (ShootingOptions::
// checkpoint): `refinement` (its collocation, sequence and the grids solved
// before) with `iterate` as its shooting solution and the energetic error
// of that iterate; not re-simulated (resimulation_error says so). Written
// with WriteRefinement it is a shooting result, not usable, that
// ReadRefinement continues from the iterate's penalty and multipliers.
Refinement CheckpointOf(const Refinement& refinement,
                        const ShootingSolution& iterate);

// The text of the shooting result.json.
std::string RefinementJson(const Refinement& refinement,
                           const ShootingOptions& options);

// Writes output_dir/result.json atomically, creating the directory.
bool WriteRefinement(const Refinement& refinement,
                     const ShootingOptions& options,
                     const std::string& output_dir,
                     std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_REFINE_H_
