// Refining a collocation result with the multiple-shooting reference: the
// result's contact sequence and trajectory become the shooting problem's
// sequence and initial guess (shooting/multiple_shooting.h), and the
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
//   collocation the refined result: path, scheme, objective, and
//               energetic_error
//   shooting    intervals_per_phase, substeps, outer_iterations,
//               ceres_iterations
// trajectory rows are the shooting nodes (not uniform in time) plus the end
// of the stride; tau and tau_end of a row are the torques at the two ends
// of the interval that starts there (linear in between).
#ifndef CERES_GAIT_SHOOTING_REFINE_H_
#define CERES_GAIT_SHOOTING_REFINE_H_

#include <string>
#include <vector>

#include "ceres_gait/problem_spec.h"
#include "shooting/multiple_shooting.h"

namespace ceres_gait {

struct Refinement {
  std::string collocation_path;
  ProblemSpec spec;  // the collocation result's problem
  std::vector<ShootingPhase> sequence;
  double collocation_objective = 0.0;
  ShootingSolution shooting;
  // |W_collocation - W_shooting| / W_shooting.
  double energetic_error = 0.0;
};

// Reads RESULT_DIR/result.json (or the .json file itself), takes its
// contact sequence (or `sequence` when non-null, with durations completed
// or scaled to the result's stride time as ParseContactSequence describes)
// and solves the shooting problem. False with a one-line *error for an
// unreadable result or an unsupported sequence; a shooting solve that does not
// converge returns true with refinement->shooting.usable false.
bool RefineCollocationResult(const std::string& result_path,
                             const ShootingOptions& options,
                             const std::vector<ShootingPhase>* sequence,
                             Refinement* refinement,
                             std::string* error);

// The problem of a collocation result (RESULT_DIR or its result.json).
bool ReadRefinementProblem(const std::string& result_path,
                           ProblemSpec* spec,
                           std::string* error);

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

// The text of the shooting result.json.
std::string RefinementJson(const Refinement& refinement,
                           const ShootingOptions& options);

// Writes output_dir/result.json atomically, creating the directory.
bool WriteRefinement(const Refinement& refinement,
                     const ShootingOptions& options,
                     const std::string& output_dir,
                     std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_REFINE_H_
