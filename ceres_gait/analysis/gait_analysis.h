// Gait analysis: the contact schedule of a solved motion and the name of the
// gait it shows (walking, elastic walking, running, hopping, standing).
//
// Input: the normal force of every contact on every interval of the grid
// (lambda_y,k acts on (t_{k-1}, t_k], k = 1 .. N-1), the time step, and
// whether the grid is a half stride. A half stride is completed into the full
// stride by its mirror (the same intervals with each contact's forces those of
// its left/right partner), so that every statistic below is over one full,
// cyclic stride. Other grids are analysed as they are (cyclic when `cyclic`).
//
// Rules (GaitAnalysisOptions holds the thresholds):
//   contact     a foot is in contact on an interval where its normal force
//               exceeds contact_force_threshold (default 1e-3 m0 g: relaxed
//               swing forces are ~epsilon / phi_y, far below);
//   stance      a maximal (cyclic) run of contact intervals of one foot;
//   double_support_fraction  share of the stride with every foot in contact;
//   flight_fraction          share of the stride with no foot in contact;
//   humps       of a stance: the local maxima of its normal force (the
//               stance padded with zero force on both sides) whose
//               topographic prominence is at least hump_prominence (default
//               0.1) times the stance's peak force;
//   label       standing        every foot in contact all the time;
//               running         a flight phase, no double support, and
//                               the feet alternate (footfall order L R L
//                               R ...);
//               hopping         a flight phase with the feet together
//                               (double support at least half the time
//                               that any foot is in contact), or a
//                               single-contact model with flight;
//               skipping        a flight phase, and some foot lands twice
//                               in a row (footfall order L R R L: a step
//                               and a hop on the same foot, as in a skip);
//               walking         no flight, and either two or more humps or
//                               double support over more than
//                               elastic_double_support (default 0.1) of the
//                               stride;
//               elastic_walking no flight, single-hump stances and double
//                               support of at most elastic_double_support;
//               other           nothing in contact, no stance found,
//                               flight with some double support and
//                               alternating feet, or a model with three or
//                               more than four contacts (the labels above
//                               are the biped's; the statistics are
//                               computed for any number of contacts).
//   Four contacts (HL, HR, FL, FR, the quadruped's) are labelled by
//   ceres_gait/analysis/quadruped_gait_label.h (walk, trot, pace, bound,
//   half_bound, transverse_gallop, rotary_gallop, pronk, other).
// footfall_order: the contacts in the order their stances begin over the
// (cyclic) stride; the feet alternate when no contact appears twice in a row
// (cyclically).
// The number of humps that decides walking vs elastic walking is the largest
// over the stances.
#ifndef CERES_GAIT_ANALYSIS_GAIT_ANALYSIS_H_
#define CERES_GAIT_ANALYSIS_GAIT_ANALYSIS_H_

#include <string>
#include <vector>

#include "ceres_gait/transcription/gait_problem.h"

namespace ceres_gait {

struct GaitAnalysisOptions {
  // Normal force above which a foot counts as in contact [m0 g].
  double contact_force_threshold = 1e-3;
  // Smallest prominence of a hump, relative to its stance's peak force.
  double hump_prominence = 0.1;
  // Largest double-support share of the stride of an elastic walk.
  double elastic_double_support = 0.1;
};

struct Stance {
  int contact = -1;
  double start_time = 0.0;  // from the start of the stride
  double duration = 0.0;
  double peak_force = 0.0;
  int humps = 0;
};

struct GaitAnalysis {
  // Per contact, per interval of the full stride: in contact.
  std::vector<std::vector<bool>> in_contact;
  double stride_time = 0.0;  // the full stride (both halves of a half stride)
  double double_support_fraction = 0.0;
  double flight_fraction = 0.0;
  // Per contact: the share of the stride it is in contact.
  std::vector<double> duty_factors;
  std::vector<Stance> stances;
  // The contact of each stance, in the order the stances begin.
  std::vector<int> footfall_order;
  bool alternating = true;
  int max_humps = 0;
  std::string label = "other";
};

// `normal_forces[c][j]` is the normal force of contact c on interval j
// (j = 0 .. N-2, interval j ending at knot j + 1); every contact has the same
// number of intervals. A half stride gives `mirror`, each contact's
// partner under the left/right mirror ({1, 0} for two legs): the full stride
// is the half stride followed by its mirror, contact c continuing with the
// forces of contact mirror[c]. Empty `mirror`: the grid is the whole stride.
// `cyclic`: the last interval is followed by the first (periodic and
// half-stride problems).
GaitAnalysis AnalyseGait(const std::vector<std::vector<double>>& normal_forces,
                         double time_step,
                         const std::vector<int>& mirror,
                         bool cyclic,
                         const GaitAnalysisOptions& options = {});

// The analysis of a solved problem: its normal forces on intervals 1 .. N-1,
// its time step, the mirror of a half stride (GaitProblem::MirroredContacts)
// and cyclic (periodic, half or full stride) as set.
GaitAnalysis AnalyseGait(const GaitProblem& problem,
                         const GaitAnalysisOptions& options = {});

// Humps of one stance's normal forces under the rule above (exposed for
// tests).
int CountHumps(const std::vector<double>& forces, double relative_prominence);

}  // namespace ceres_gait

#endif  // CERES_GAIT_ANALYSIS_GAIT_ANALYSIS_H_
