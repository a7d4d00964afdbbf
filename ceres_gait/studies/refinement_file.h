// The files of a refinement (ceres_gait/studies/refine.h): the collocation
// result it reads, and the shooting result.json it writes and reads back to
// continue (a finished solve or a checkpoint of one in progress).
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
#ifndef CERES_GAIT_STUDIES_REFINEMENT_FILE_H_
#define CERES_GAIT_STUDIES_REFINEMENT_FILE_H_

#include <string>
#include <vector>

#include "ceres_gait/io/shooting_result_reader.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/studies/refinement.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {

// Reads RESULT_DIR/result.json (or the .json file itself). False with a
// one-line *error naming the file for an unreadable file, a missing field or
// a multiple-shooting result (its nodes are not uniform in time).
bool ReadCollocationResult(const std::string& result_path,
                           CollocationResult* result,
                           std::string* error);

// The grids a shooting result.json records (its shooting.grids, as
// RefinementJson writes them), coarse to fine, into *levels; a grid without
// substeps (written before they were recorded) gets `default_substeps`.
// False when the list or one of its grids is malformed.
bool GridLevelsFromJson(const nlohmann::json& grids,
                        int default_substeps,
                        std::vector<GridLevel>* levels);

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

// The text of the shooting result.json.
std::string RefinementJson(const Refinement& refinement,
                           const ShootingOptions& options);

// Writes output_dir/result.json atomically, creating the directory.
bool WriteRefinement(const Refinement& refinement,
                     const ShootingOptions& options,
                     const std::string& output_dir,
                     std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_REFINEMENT_FILE_H_
