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
// The types are in ceres_gait/studies/refinement.h. The files a refinement
// reads and writes (ceres_gait/studies/refinement_file.h) are included here
// too: a caller of the refinement writes its result and reads it back.
#ifndef CERES_GAIT_STUDIES_REFINE_H_
#define CERES_GAIT_STUDIES_REFINE_H_

#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/studies/refinement.h"
#include "ceres_gait/studies/refinement_file.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// A GridLevel's figures of a solution integrated with `substeps` RK4 steps
// per interval.
GridLevel GridLevelOf(const ShootingSolution& solution, int substeps);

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
// A grid ended by options.stop_requested (ShootingSolution::interrupted)
// is adopted and ends the chain; no grid starts once the stop is requested.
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

// A checkpoint of the solve `refinement` is running (ShootingOptions::
// checkpoint): `refinement` (its collocation, sequence and the grids solved
// before) with `iterate` as its shooting solution and the energetic error
// of that iterate; not re-simulated (resimulation_error says so). Written
// with WriteRefinement it is a shooting result, not usable, that
// ReadRefinement continues from the iterate's penalty and multipliers.
Refinement CheckpointOf(const Refinement& refinement,
                        const ShootingSolution& iterate);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_REFINE_H_
