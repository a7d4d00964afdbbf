// The multiple-shooting reference of a biped speed sweep (paper Fig. 8): at
// every speed of a sweep, the collocation gait is refined by multiple
// shooting (ceres_gait/studies/refine.h) three times, with the walking, the
// running and the swap-walking contact sequence prescribed. The swap walk (L,
// R: one foot lands as the other leaves) is the limit of a walk whose double
// support shrinks to nothing; from v = 0.75 on it was the cheaper walk
// (docs/experiments/fig8_reference.md), where the L, LR, R walk did not
// converge. The figure then shows what each prescribed gait costs with accurate
// dynamics (the wrong-gait penalty), and how far each collocation scheme's COT
// is from it (the energetic error).
//
// Sequences: the walking sequence is that of the sweep's usable point
// labelled "walking" at the lowest speed, the running sequence that of the
// usable point labelled "running" at the highest speed (a partial-trapezoid
// point is preferred to a backward-Euler one at the same speed); its phase
// durations are scaled to the stride time of the point refined. A point
// whose own label is the prescribed gait keeps its own sequence. The swap
// walk's sequence is "L,R" with equal durations; it starts where the walk
// does.
// Start: at each speed, the sweep's usable candidate with the prescribed
// gait's label (a partial-trapezoid one first, then the lowest COT): the
// sweep keeps every candidate, and a running trajectory is the better guess
// for a running sequence even where a skip won. Without one, the usable
// partial-trapezoid point, else the backward-Euler one.
//
// Each (speed, gait) is written to shooting_<gait>/v<speed>/. An existing
// result.json there, written by multiple shooting on the same grids with
// the same substeps and options from the same collocation result, is read
// instead of solved (delete it to solve again): a biped refinement takes
// 10-30 minutes.
//
// Finer grids: with `finer_intervals` every reference is solved on
// options.intervals_per_phase and then on each finer grid in turn, from the
// grid before (RefineOnFinerGrids), the convergence check of the reference
// (docs/experiments/fig8_reference.md: a walk needs 64 cosine intervals for 0.1
// %). The result is written after every grid, and a result on the first grids
// of the chain is continued, not solved again; one solved on more grids than
// asked for (a longer chain with the same start) is read back. The table
// lists each reference's grids with the observed order and the
// extrapolated limit (ceres_gait/studies/grid_extrapolation.h).
//
// Results, in the sweep file (ceres_gait/studies/speed_sweep_file.h):
// "reference", one entry per speed and gait, with the penalty COT / min over
// the usable gaits at that speed (null unless at least two gaits are usable
// there); each point's "energetic_error" |COT - COT_shooting| / COT_shooting
// against the reference of its own gait label (null when its label is neither
// walking nor running, or that reference is not usable).
#ifndef CERES_GAIT_STUDIES_SPEED_SWEEP_REFERENCE_H_
#define CERES_GAIT_STUDIES_SPEED_SWEEP_REFERENCE_H_

#include <string>
#include <vector>

#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/studies/speed_sweep.h"

namespace ceres_gait {

// The gaits whose sequences the reference prescribes, in table order.
const std::vector<std::string>& ReferenceGaits();

// The index in `points` of the point whose contact sequence stands for
// `gait` (see the file comment), or -1 when the sweep has none.
int SequenceSource(const std::vector<SpeedSweepPoint>& points,
                   const std::string& gait);

// The collocation result refined at a speed for a gait.
struct RefinementStart {
  std::string directory;  // relative to the sweep's directory; "" if none
  std::string label;      // its gait label
};

// At `speed`, the usable candidate labelled `gait` (a partial-trapezoid one
// first, then the lowest COT), else the usable point (partial trapezoid
// first), else none.
RefinementStart StartToRefine(const std::vector<SpeedSweepPoint>& points,
                              double speed,
                              const std::string& gait);

// Fills the references' penalties and the points' energetic errors from the
// references' COT.
void CompareWithReferences(SpeedSweepResult* result);

// Reads sweep_dir/sweep.json, refines every speed with every gait's
// sequence, and writes sweep.json back with the references. False with
// *error on an unreadable sweep or an I/O failure; a refinement that fails
// or does not converge is a reference that is not usable. One progress line
// per refinement (and per finer grid) on stderr with `progress`. `jobs`
// refinements are solved at a time, each with options.num_threads Ceres
// threads; the results do not depend on `jobs`. `finer_intervals`: the finer
// grids, each a multiple of the one before (false with *error otherwise).
bool RefineSpeedSweep(const std::string& sweep_dir,
                      const ShootingOptions& options,
                      SpeedSweepResult* result,
                      std::string* error,
                      bool progress = true,
                      int jobs = 1,
                      const std::vector<int>& finer_intervals = {});

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_SPEED_SWEEP_REFERENCE_H_
