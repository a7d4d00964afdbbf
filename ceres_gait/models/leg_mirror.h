// The left/right mirror of a legged model whose legs come in left/right
// pairs (legs 2i and 2i + 1: the biped's L and R, the quadruped's HL/HR and
// FL/FR): each leg's hip angle, leg length and both motor positions are
// exchanged with those of its partner, every other coordinate kept. It
// applies equally to q, q' and q'' (SwapLeftAndRightLegs), and to the
// per-leg pairs of inputs and of contact forces (SwapLeftAndRightPairs).
// SwapLeftAndRightLegs's Model needs kNumCoordinates,
// kNumContacts (one foot per leg) and AlphaIndex, LengthIndex,
// HipMotorIndex, LegMotorIndex.
#ifndef CERES_GAIT_MODELS_LEG_MIRROR_H_
#define CERES_GAIT_MODELS_LEG_MIRROR_H_

#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

// The left/right partner of `leg`: 0 <-> 1, 2 <-> 3.
constexpr int MirrorPartner(int leg) { return leg ^ 1; }

template <typename Model, typename T>
Vec<T, Model::kNumCoordinates> SwapLeftAndRightLegs(
    const Vec<T, Model::kNumCoordinates>& q) {
  Vec<T, Model::kNumCoordinates> mirrored = q;
  for (int leg = 0; leg < Model::kNumContacts; ++leg) {
    const int other = MirrorPartner(leg);
    mirrored[Model::AlphaIndex(leg)] = q[Model::AlphaIndex(other)];
    mirrored[Model::LengthIndex(leg)] = q[Model::LengthIndex(other)];
    mirrored[Model::HipMotorIndex(leg)] = q[Model::HipMotorIndex(other)];
    mirrored[Model::LegMotorIndex(leg)] = q[Model::LegMotorIndex(other)];
  }
  return mirrored;
}

// A vector of two entries per leg (the inputs (tau_alpha, tau_l) or the
// contact forces (lambda_x, lambda_y) of each leg, leg after leg) with each
// leg's pair exchanged with its partner's.
template <typename T, int N>
Vec<T, N> SwapLeftAndRightPairs(const Vec<T, N>& v) {
  static_assert(N % 4 == 0, "two entries per leg, legs in left/right pairs");
  Vec<T, N> swapped;
  for (int leg = 0; leg < N / 2; ++leg) {
    swapped[2 * leg] = v[2 * MirrorPartner(leg)];
    swapped[2 * leg + 1] = v[2 * MirrorPartner(leg) + 1];
  }
  return swapped;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_MODELS_LEG_MIRROR_H_
