// The name of a four-legged gait from its contact schedule (Hildebrand's
// footfall phases), for a model whose four contacts are, in order, hind
// left, hind right, front left, front right (planar_quadruped: HL, HR, FL,
// FR).
//
// Phases. Each leg's touchdown phase p_c in [0, 1) is the start of its
// stance over the stride; d(a, b) in [0, 1/2] is the cyclic distance between
// p_a and p_b. Two legs are in phase when d <= phase_tolerance, in
// antiphase when |d - 1/2| <= phase_tolerance. The labels, tried in order:
//   other        some leg has no stance or more than one per stride;
//   pronk        all four legs in phase;
//   bound        the hind pair in phase and the front pair in phase (the
//                pairs apart);
//   half_bound   one pair in phase, the other not;
//   pace         each pair in antiphase, each side's legs in phase (HL with
//                FL, HR with FR);
//   trot         each pair in antiphase, the diagonals in phase (HL with
//                FR, HR with FL);
//   walk         each pair in antiphase, the front lagging the hind by
//                neither 0 nor 1/2 (a four-beat gait), mean duty factor at
//                least 1/2;
//   transverse_gallop / rotary_gallop
//                neither pair in phase nor both in antiphase: in each pair
//                the leg that lands second within the half cycle after the
//                other leads; the same side leading front and hind is
//                transverse (HL HR FL FR), opposite sides rotary (HL HR FR
//                FL);
//   other        the rest (a symmetric four-beat gait with duty factor
//                below 1/2).
#ifndef CERES_GAIT_ANALYSIS_QUADRUPED_GAIT_LABEL_H_
#define CERES_GAIT_ANALYSIS_QUADRUPED_GAIT_LABEL_H_

#include <array>
#include <string>

#include "ceres_gait/analysis/gait_analysis.h"

namespace ceres_gait {

struct QuadrupedGaitOptions {
  // Largest cyclic phase distance [stride] of legs "in phase", and from 1/2
  // of legs "in antiphase".
  double phase_tolerance = 0.1;
};

// Indices of the four contacts.
enum QuadrupedLeg {
  kHindLeft = 0,
  kHindRight = 1,
  kFrontLeft = 2,
  kFrontRight = 3
};

// The touchdown phase of each leg in [0, 1) (-1 when it has not exactly one
// stance), from an analysis of four contacts.
std::array<double, 4> TouchdownPhases(const GaitAnalysis& analysis);

// The label of the rules above for an analysis of four contacts.
std::string QuadrupedGaitLabel(const GaitAnalysis& analysis,
                               const QuadrupedGaitOptions& options = {});

}  // namespace ceres_gait

#endif  // CERES_GAIT_ANALYSIS_QUADRUPED_GAIT_LABEL_H_
