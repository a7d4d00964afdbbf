// The biped's speed sweep (paper Figs. 8-9): the optimal gait and its cost of
// transport at every speed of a grid, for both schemes, with the gait
// transitions the optimiser finds.
//
// Starts per speed (none of them encodes a contact sequence):
//   up          warm start from the upward chain's best solution at the next
//               lower speed (continuation up), from warm_start_relaxation;
//   up_relaxed  the same guess from the problem's initial relaxation (it
//               re-explores the contact pattern; with relaxed_warm_start);
//   down, down_relaxed  the same from the downward chain at the next higher
//               speed (continuation down);
//   generic     SolveFromStarts with the problem's generic starts
//               (ceres_gait/homotopy/multi_start.h): `restarts` of them at
//               every speed, or with restarts = 0 only where a chain begins
//               (the lowest speed for up, the highest for down).
//   generic_al_first  the same generic starts with HomotopyOptions::
//               first_stage "augmented_lagrangian" (with the interior point
//               and penalty_first_stage_starts): stage 0 by the augmented
//               Lagrangian, whose soft constraints reach other contact
//               patterns (the biped at v = 0.25: a walk at COT 0.033 where
//               the interior point alone hopped at 0.43);
//   lower_<s>, upper_<s>  neighbour passes: warm starts from the best
//               solution (start <s>) at the next lower or higher speed,
//               when no chain started from it (neighbour_passes).
// The two chains are independent (each continues from its own best
// solution at the previous speed, counting the generic result there), so
// that an upward-only and a downward-only sweep are parts of the full one,
// and the two run in parallel with jobs >= 2. The neighbour passes then
// spread the best gait found anywhere to the speeds next to it: without
// them the full sweep was not the lower envelope of its parts (v = 1.1:
// COT 0.184 in the full sweep, 0.167 from the upward chain alone). Backward
// Euler is solved first; the partial trapezoidal scheme is then solved at each
// speed from the best partial_trapezoid_starts backward-Euler candidates of
// that speed (starts "from_<start>"), beginning at the problem's
// continuation_relaxation (docs/experiments/biped_gaits.md, "Starts of the
// speed sweep"). Each point keeps the usable candidate of lowest cost of
// transport.
//
// Why two warm starts: the biped's landscape is rugged, and which first
// relaxation wins changes from speed to speed. Measured (BE, N = 40, 300
// iterations per stage): v = 0.1 -> 0.15: from 1e-6 COT 0.122, from 1e-4
// 0.040, from 1e-2 0.0305 (a generic start: 0.0298); v = 0.3 -> 0.4: from
// 1e-6 0.0633, from 1e-4 0.0690, from 1e-2 0.0914. Warm starts run
// warm_start_iterations_per_stage Ceres iterations per stage: v = 0.3 ->
// 0.4 from 1e-6 took 21 s with 300 (0.0633) and 63 s with 1000 (0.0639);
// the partial trapezoidal solve from that point 44 s with 300 (0.0512) and
// 67 s with 1000 (0.0504).
//
// Layout of output_dir:
//   sweep.json                      the points and transitions (a shard
//                                   writes sweep_shard<i>of<n>.json)
//   <scheme>/v<speed>/<start>/      one result directory per candidate
// Resumable: a candidate whose result.json exists, is readable, was solved
// for the same scheme, speed and knots and not interrupted is read instead
// of solved (delete its directory to solve it again). Once
// problem.homotopy.stop_requested is set no further candidate starts: the
// one it stopped is written as interrupted, solved again by the next run.
//
// Sharding: shard i of n (1-based) takes the i-th of n contiguous blocks of
// the speed grid and runs both chains within it; `MergeSpeedSweeps` joins
// the parts' sweep files into one sweep.json.
#ifndef CERES_GAIT_STUDIES_SPEED_SWEEP_H_
#define CERES_GAIT_STUDIES_SPEED_SWEEP_H_

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "ceres_gait/analysis/gait_transitions.h"
#include "ceres_gait/transcription/problem_spec.h"

namespace ceres_gait {

struct SpeedSweepOptions {
  // A half- or full-stride problem (the built-in biped, quadruped or
  // quadruped_symmetric); its speed and
  // scheme are replaced per point.
  ProblemSpec problem;
  // The speed grid [sqrt(l0 g)]; sorted and deduplicated by the sweep.
  std::vector<double> speeds;
  std::vector<Scheme> schemes = {Scheme::kBackwardEuler,
                                 Scheme::kPartialTrapezoid};
  // The continuation chains to run (at least one).
  bool upward = true;
  bool downward = true;
  // Generic starts at every speed (0: only where a chain begins, with the
  // problem's restarts).
  int restarts = 1;
  // With the interior point, also the generic starts "generic_al_first"
  // (each generic start again with an augmented-Lagrangian stage 0). Off by
  // default: on the default sweep (25 speeds x 2 schemes, N = 40) they took
  // 39 % of the solve time and changed none of the 50 winners (320 s with
  // them, 203 s without; docs/experiments/interior_point.md, "The dynamics'
  // own Hessian").
  bool penalty_first_stage_starts = false;
  // First relaxation of the warm starts "up" and "down", and Ceres
  // iterations per stage of every sweep solve (generic ones included).
  double warm_start_relaxation = 1e-6;
  int warm_start_iterations_per_stage = 300;
  // Also the warm starts "up_relaxed" and "down_relaxed".
  bool relaxed_warm_start = true;
  // Passes after the chains that warm-start every speed (from
  // warm_start_relaxation) from the best solution at each neighbouring
  // speed, whichever chain or start found it, when no chain started from
  // that solution yet: starts "lower_<start>" and "upper_<start>". A pass
  // that adds nothing ends them.
  int neighbour_passes = 2;
  // Backward-Euler candidates each partial trapezoidal point starts from.
  int partial_trapezoid_starts = 2;
  // A finished sweep's directory (its sweep.json; default "": none) whose
  // winner at a speed and scheme of this sweep seeds the starts "seed" (from
  // warm_start_relaxation) and "seed_relaxed" (from the problem's initial
  // relaxation, with relaxed_warm_start) there, resampled to this sweep's
  // knots: a fine grid continues the coarse sweep's gaits. The backward-Euler
  // seeds take part in the chains, neighbour passes and partial-trapezoid
  // starts like any candidate. A speed or scheme the seed sweep lacks, or
  // where its winner is not usable, gets no seed.
  std::string seed_sweep;
  // Solves run at a time (threads); each solve keeps
  // problem.homotopy.num_threads Ceres threads, so that the points do not
  // depend on jobs.
  int jobs = 1;
  // Shard shard_index of shard_count (1-based).
  int shard_index = 1;
  int shard_count = 1;
  std::string output_dir = "out/biped_sweep";
  int verbosity = 0;
  // One progress line per solve on stderr.
  bool progress = true;
};

// One start tried at one speed.
struct SweepCandidate {
  std::string start;      // up, down, generic, from_up, from_down, ...
  std::string directory;  // relative to the sweep's directory
  bool usable = false;
  double cost_of_transport = 0.0;
  std::string label;
  double solve_time_s = 0.0;
  bool reused = false;  // read from an earlier run
};

// One grid a reference was solved on (ceres_gait refine SWEEP_DIR
// --finer_intervals solves several, coarse to fine).
struct SweepReferenceGrid {
  int intervals_per_phase = 0;
  int substeps = 0;  // RK4 steps per interval
  double cost_of_transport = NAN;
  bool usable = false;
};

// The multiple-shooting reference at one speed with one prescribed contact
// sequence (ceres_gait/studies/speed_sweep_reference.h).
struct SpeedSweepReference {
  double speed = 0.0;
  // The prescribed sequence: "walking", "running" or "swap_walking"
  // (ReferenceGaits).
  std::string gait;
  bool usable = false;
  std::string message;
  double cost_of_transport = NAN;
  // cost_of_transport / the lowest usable reference COT at this speed (the
  // wrong-gait penalty; 1 for the better gait); NaN when not usable.
  double penalty = NAN;
  double time_s = 0.0;        // all grids
  std::string directory;      // relative to the sweep's directory
  std::string refined;        // the collocation point it started from
  std::string sequence_from;  // the collocation point whose sequence it has
  bool reused = false;        // read from an earlier run
  // The re-simulation's verdict (ResimulationVerdict); empty when the
  // solution was not re-simulated.
  std::string resimulation;
  // The contacts of the phases the solve left at the lower bound of a
  // phase's duration (PhasesAtLowerBound), e.g. "LR" when a walk's double
  // support collapsed; empty when none.
  std::string phases_at_lower_bound;
  // The grids solved, coarse to fine; the last is the reference's. Empty in
  // a sweep file written before the grids were recorded.
  std::vector<SweepReferenceGrid> grids;
};

struct SpeedSweepPoint {
  Scheme scheme = Scheme::kBackwardEuler;
  double speed = 0.0;
  int knots = 0;
  bool usable = false;
  std::string message;
  double cost_of_transport = 0.0;
  double positive_work = 0.0;
  double stride_time = 0.0;    // the full stride [sqrt(l0/g)]
  double stride_length = 0.0;  // the full stride [l0]
  std::string label;
  double double_support_fraction = 0.0;
  double flight_fraction = 0.0;
  int humps = 0;
  double solve_time_s = 0.0;  // all candidates
  std::string start;          // the winning candidate's start
  std::string directory;      // the winning candidate's directory
  std::vector<SweepCandidate> candidates;
  // |COT - COT_shooting| / COT_shooting against the reference of this
  // point's gait label at its speed; NaN without one.
  double energetic_error = NAN;
};

struct SpeedSweepResult {
  std::string problem;
  std::vector<SpeedSweepPoint> points;  // by scheme, then speed
  std::map<Scheme, std::vector<GaitTransition>> transitions;
  // By speed, then gait; empty unless the sweep was refined.
  std::vector<SpeedSweepReference> references;
  double wall_time_s = 0.0;
};

// False with *error on bad input or an I/O failure; points that are not
// usable are reported in their entries. Writes the sweep file.
bool RunSpeedSweep(const SpeedSweepOptions& options,
                   SpeedSweepResult* result,
                   std::string* error);

// Joins sweep files (paths of files, or directories whose sweep.json /
// sweep_shard*.json are read) into output_dir/sweep.json; for a speed and
// scheme found in several parts the better point wins. Point directories
// are rewritten relative to output_dir. Shooting references are not merged:
// refine the merged sweep (ceres_gait/studies/speed_sweep_reference.h).
bool MergeSpeedSweeps(const std::vector<std::string>& parts,
                      const std::string& output_dir,
                      SpeedSweepResult* result,
                      std::string* error);

// The per-gait transitions of each scheme's points.
void FindSweepTransitions(SpeedSweepResult* result);

// The table of points, then the transitions, then the references (with
// each collocation point's energetic error), as printed by the CLI.
std::string SpeedSweepTable(const SpeedSweepResult& result);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_SPEED_SWEEP_H_
