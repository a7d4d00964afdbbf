// ProblemSpec: every setting of a gait or motion problem, read from a problem
// file (JSON, or YAML with the same keys: problem_document.h) and validated.
//
// Problem file format (all keys optional unless noted; unknown keys are
// errors):
//
//   {
//     "name": "hopper_passive",                 // required
//     "description": "free text",
//     "model": {"name": "hopper1d",             // required
//               "parameters": {"zeta_l": 0.0}}, // overrides of the defaults
//     "scheme": "partial_trapezoid",            // or "backward_euler"
//     "time": {"h": 0.1, "duration": 6.0,       // any two of h, duration,
//              "knots": 61,                     // knots; all three must agree
//              "free": false,                   // h a decision variable in
//              "h_min": 0.01, "h_max": 0.2},    // [h_min, h_max] (h: start)
//     "initial_state": {"q": {"y": 1.3, "l": 1.0},   // fixed at knot 1
//                       "qd": {"y": 0.0}},
//     "locked_coordinates": ["u_l"],            // held at their initial value,
//                                               // zero velocity, every knot
//     "periodic": true,                         // q, q' of the last knot
//                                               // equal those of the first
//     "half_stride": {"speed": 0.3},            // mirrored half-stride gait
//                                               // at average speed v
//     "full_stride": {"speed": 0.5},            // full stride at average
//                                               // speed v, no mirror
//     "coordinate_limits": {"u_l": [-0.15, 0.15]},   // lower, upper
//     "contact": {"no_slip_floor": 3e-7},       // feet with friction
//     "initial_guess": {"kind": "legs_crossing",     // generic first guess
//                       "swing_amplitude": 0.3,
//                       "swing_pairing": "lateral"},
//     "restarts": 1,                            // generic starts tried
//     "cost": "positive_work",                  // none, positive_work or
//                                               // cost_of_transport
//     "work_quadrature": "auto",                // or displacement,
//                                               // trapezoidal_power
//     "scheme_continuation": true,              // PT also from the BE result
//                                               // ("only": not from the
//                                               // generic start)
//     "continuation_relaxation": 1e-8,          // its first epsilon (0:
//                                               // homotopy's initial one)
//     "seed": 0,                                // > 0: perturb the initial
//     "seed_perturbation": 0.05,                // guess by this much
//     "homotopy": {"final_relaxation": 1e-9, ...},   // HomotopyOptions fields
//     "tracking": [{"coordinate": "y", "knot": 4,    // measurements of q
//                   "value": 1.2, "sigma": 0.01}],
//     "losses": {"tracking": {"name": "cauchy",      // loss per residual
//                             "scale": 2.0}}         // group (see
//   }                                                // loss_functions.h)
//
// Built-in problems are such files, shipped under problems/ and compiled into
// the binary (ceres_gait/transcription/builtin_problems.h).
#ifndef CERES_GAIT_TRANSCRIPTION_PROBLEM_SPEC_H_
#define CERES_GAIT_TRANSCRIPTION_PROBLEM_SPEC_H_

#include <map>
#include <string>
#include <vector>

#include "ceres_gait/solvers/homotopy_options.h"
#include "ceres_gait/transcription/loss_functions.h"
#include "ceres_gait/transcription/metrics.h"
#include "ceres_gait/transcription/scheme.h"

namespace ceres_gait {

// A measurement z +- sigma of one coordinate at one knot: a tracking
// residual (ceres_gait/residuals/coordinate_measurement.h) in the cost.
struct CoordinateMeasurementSpec {
  std::string coordinate;
  int knot = 0;
  double value = 0.0;
  double sigma = 1.0;  // > 0, in the coordinate's units
};

struct ProblemSpec {
  std::string name;
  std::string description;
  std::string model = "hopper1d";
  // Model parameters that differ from the model's defaults, by field name.
  std::map<std::string, double> model_parameters;
  Scheme scheme = Scheme::kPartialTrapezoid;
  // The time grid: knots = duration / h + 1 (all three resolved).
  int knots = 0;
  double h = 0.0;
  double duration = 0.0;
  // h is a decision variable in [h_min, h_max], starting from h.
  bool free_time_step = false;
  double h_min = 0.0;
  double h_max = 0.0;
  // Fixed entries of q and q' at the first knot, by coordinate name.
  std::map<std::string, double> initial_q;
  std::map<std::string, double> initial_qd;
  // Coordinates held at their initial value with zero velocity at every knot.
  std::vector<std::string> locked_coordinates;
  // q and q' of the last knot equal those of the first.
  bool periodic = false;
  // Half-stride gait boundary (docs/method.md section 3.5, models with Mirror):
  // the last knot is the left/right mirror of the first with x advanced by
  // speed * (t_end - t_0), and the hip angles are equal at the end. Excludes
  // `periodic`.
  bool half_stride = false;
  // Full-stride gait boundary (any model;
  // ceres_gait/residuals/stride_periodicity.h): the last knot equals the
  // first with x advanced by speed * (t_end - t_0); no mirror is assumed.
  // Excludes `periodic` and `half_stride`.
  bool full_stride = false;
  // Average forward speed v of a half or full stride [sqrt(l0 g)], > 0.
  double speed = 0.0;
  // Box limits lower <= q_i <= upper at every knot, by coordinate name, as
  // augmented-Lagrangian inequalities (the biped's actuator ranges).
  std::map<std::string, std::pair<double, double>> coordinate_limits;
  // Feet with a tangential force (the biped's): the no-slip band is
  // max(epsilon, no_slip_floor) (ceres_gait/residuals/no_slip.h). Lower it for
  // a tighter feasibility tolerance.
  double no_slip_floor = 3e-7;
  // The generic initial guess (ceres_gait/transcription/generic_guess.h):
  // "hold" (the initial state, or the model's nominal posture, at every knot),
  // "standing" (the nominal posture moving at the gait speed),
  // "legs_crossing" (legs swinging past each other, alpha_L = -alpha_R =
  // -swing_amplitude sin(pi t / T)) or "linear_swing" (alpha_L = -alpha_R
  // from +swing_amplitude to -swing_amplitude). None encodes contact.
  std::string initial_guess = "hold";
  double swing_amplitude = 0.3;  // [rad]
  // Which legs of a four-legged model swing together in legs_crossing and
  // linear_swing (ceres_gait/transcription/generic_guess.h): "lateral" (the
  // legs of one side: HL and FL against HR and FR; a two-legged model has
  // only this), "diagonal" (HL and FR against HR and FL) or "fore_aft" (the
  // hind pair against the front pair). A swing, not a contact schedule.
  std::string swing_pairing = "lateral";
  // Starts tried by `solve` when no initial guess is given: start i varies
  // the guess kind, the stride time and the seed
  // (ceres_gait/homotopy/multi_start.h); the usable result of lowest objective
  // is kept.
  int restarts = 1;
  // The objective: "none" (a pure simulation), "positive_work" (the
  // positive actuator work W, eqs. 14 and 18) or "cost_of_transport"
  // (W / (x_N - x_1), eq. 15; needs half_stride or full_stride).
  std::string cost = "none";
  // How positive work is charged per interval
  // (ceres_gait/transcription/metrics.h): "displacement", "trapezoidal_power",
  // or "auto" = displacement for backward Euler, trapezoidal_power for the
  // partial trapezoidal scheme.
  std::string work_quadrature = "auto";
  // When > 0, the initial guess (default or warm start) is perturbed
  // reproducibly: every q, q', tau and lambda entry moves by
  // seed_perturbation * U(-1, 1) (normalised units), U drawn from a
  // std::mt19937 seeded with `seed`. Different seeds reach different local
  // minima; 0 leaves the guess as it is.
  int seed = 0;
  // For the partial trapezoidal scheme: also solve the backward-Euler
  // problem and start from its solution, keeping the better usable result
  // (ceres_gait/homotopy/multi_start.h).
  bool scheme_continuation = true;
  // With scheme_continuation: solve the partial trapezoidal scheme only from
  // the backward-Euler solution, not also from the generic start (which
  // falls back to it when the backward-Euler solve is not usable). Measured
  // on the biped at v = 0.3 (N = 40): from the generic starts the partial
  // trapezoidal scheme settled at COT 0.54 and 0.74 after 25 stages, where
  // backward Euler found 0.039.
  bool continuation_only = false;
  // The first relaxation of the partial trapezoidal solve that starts from
  // the backward-Euler solution; 0: homotopy.initial_relaxation, as the
  // generic starts. Restarting at 1e-2 explores again: on hopper_hop it
  // found the optimum with the actuator at rest in early stance (0.2 % of W
  // before maximum compression; from 1e-8: 12 %). On the biped it left the
  // walk's basin (v = 0.3: COT 0.039 -> 0.40-0.46 in the first stage; from
  // 1e-8 it settled at 0.030), so biped.json sets 1e-8.
  double continuation_relaxation = 0.0;
  double seed_perturbation = 0.05;
  HomotopyOptions homotopy;
  // Measurements tracked by the solution (least-squares terms added to the
  // cost, in units of sigma).
  std::vector<CoordinateMeasurementSpec> tracking;
  // The loss function of each residual group; groups not listed are
  // trivial (plain least squares). ceres_gait/transcription/loss_functions.h.
  GroupLosses losses;
};

// Sets the time step and keeps the duration: knots = duration / h + 1.
// Returns false with *error (and leaves *spec unchanged) when h is not > 0 or
// does not divide the duration into whole steps.
bool SetTimeStep(double h, ProblemSpec* spec, std::string* error);

// Sets the number of knots (>= 2) and keeps the duration: h, and the bounds
// h_min and h_max of a free step, scale by (N - 1) / (knots - 1).
void SetKnots(int knots, ProblemSpec* spec);

// The work quadrature that `spec` uses ("auto" resolved by its scheme).
WorkQuadrature ResolvedWorkQuadrature(const ProblemSpec& spec);

// Parses and validates a problem file's text. `source` names the file in
// error messages ("problems/x.json: time.h = -1: must be > 0"). Returns false
// with a one-line *error on any problem.
bool ParseProblemSpec(const std::string& text,
                      const std::string& source,
                      ProblemSpec* spec,
                      std::string* error);

// Reads a problem file from disk and parses it.
bool ReadProblemSpecFile(const std::string& path,
                         ProblemSpec* spec,
                         std::string* error);

// The JSON text of a spec, with every setting explicit (for result.json and
// for round trips: ParseProblemSpec(ProblemSpecToJson(s)) == s).
std::string ProblemSpecToJson(const ProblemSpec& spec);

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_PROBLEM_SPEC_H_
