// The hopper's apex-height sweep (paper Fig. 5): the positive work W of the
// optimal hop against the apex height y(t0), per scheme.
//
// Per scheme the heights are solved in order, each warm-started from its
// neighbour's solution (the previous height) and from the generic default
// start; the usable result of lower W is kept (the two reach different local
// minima: measured 0.138 from one and 0.125 from the other at y = 1.3). Writes
// one result directory per point
// (<scheme>_apex_height<y>/) and sweep.json; prints a progress line per point
// on stderr. Once problem.homotopy.stop_requested is set no further height
// (and no reference) is solved: the point it stopped is written, marked
// interrupted, and sweep.json holds the points solved.
//
// With `shooting_reference`, each height is then refined by the
// multiple-shooting reference (ceres_gait/studies/refine.h) from its
// partial-trapezoid result (the backward-Euler one when that is the only usable
// scheme), on the finer grids too where `finer_intervals` asks for them,
// written to shooting_apex_height<y>/. sweep.json gains "reference" (one entry
// per height: apex_height, positive_work, usable, message, time_s, directory,
// refined) and every collocation point its "energetic_error"
// |W_collocation - W_shooting| / W_shooting (null without a usable
// reference).
#ifndef CERES_GAIT_STUDIES_APEX_SWEEP_H_
#define CERES_GAIT_STUDIES_APEX_SWEEP_H_

#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

struct ApexSweepOptions {
  // The problem (normally the built-in hopper_hop); its initial_state.q.y and
  // scheme are replaced per point.
  ProblemSpec problem;
  std::vector<double> apex_heights;
  std::vector<Scheme> schemes = {Scheme::kBackwardEuler,
                                 Scheme::kPartialTrapezoid};
  std::string output_dir = "out/hopper_hop_sweep";
  int verbosity = 0;
  // Refine every height with the multiple-shooting reference (off: it costs
  // about 40 s per height on hopper_hop).
  bool shooting_reference = false;
  ShootingOptions shooting;
  // Finer grids for the reference: after the solve on
  // shooting.intervals_per_phase, each of these in turn from the previous
  // solution (RefineOnFinerGrids); the last is the reference.
  std::vector<int> finer_intervals;
};

// The shooting reference of one apex height.
struct ApexSweepReference {
  double apex_height = 0.0;
  bool usable = false;
  std::string message;
  double positive_work = 0.0;
  double time_s = 0.0;    // all grids
  std::string directory;  // relative to output_dir
  std::string refined;    // the collocation directory it started from
};

struct ApexSweepPoint {
  Scheme scheme = Scheme::kBackwardEuler;
  double apex_height = 0.0;
  int knots = 0;
  bool usable = false;
  std::string message;
  double positive_work = 0.0;
  double h = 0.0;
  double stride_time = 0.0;   // (knots - 1) h
  double solve_time_s = 0.0;  // all starts of this point
  std::string directory;      // relative to output_dir
  std::string warm_start;     // directory of the neighbour that won, or ""
  // |W - W_shooting| / W_shooting; NaN without a usable reference.
  double energetic_error = NAN;
};

// False with *error on bad input or I/O failure; points that are not usable
// are reported in their entries.
// `references` may be null; it receives the shooting reference per height
// when options.shooting_reference is set.
bool RunApexSweep(const ApexSweepOptions& options,
                  std::vector<ApexSweepPoint>* points,
                  std::string* error,
                  std::vector<ApexSweepReference>* references = nullptr);

// The collocation rows, then the shooting rows (scheme "multiple_shooting")
// when `references` is non-empty.
std::string ApexSweepTable(
    const std::vector<ApexSweepPoint>& points,
    const std::vector<ApexSweepReference>& references = {});

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_APEX_SWEEP_H_
