// Generic initial guesses: trajectories that carry no contact schedule and no
// force profile, so that the gait found is an outcome of the optimisation
// (docs/method.md, "Local minima and starts"). Every guess has tau = 0 and
// lambda = 0.
//
// Kinds (ProblemSpec::initial_guess), t = t_k - t_0, T = (N - 1) h:
//   hold           q_k = q0, q'_k = q'0 at every knot (q0: the model's
//                  nominal configuration with the fixed initial entries).
//   standing       hold, moving forward at the gait speed: x_k = x0 + v t,
//                  x'_k = v (half- and full-stride problems; otherwise as
//                  hold).
//   legs_crossing  standing, with the legs swinging past each other:
//                  alpha_L = -A sin(pi t / T), alpha_R = +A sin(pi t / T),
//                  which satisfies the half-stride conditions alpha_L(T) =
//                  alpha_R(T) and mirror symmetry.
//   linear_swing   standing, with alpha_L = A (1 - 2 t / T) = -alpha_R.
// A model with four legs (HL, HR, FL, FR) swings the pairs of
// ProblemSpec::swing_pairing as L and R: "lateral" HL and FL as L, HR and FR
// as R; "diagonal" HL and FR as L; "fore_aft" HL and HR as L.
// A = ProblemSpec::swing_amplitude. The hip motors follow the hip angles
// (u_alpha = alpha - alpha0, springs at rest); leg lengths and leg motors keep
// the nominal posture. Velocities are the time derivatives of the guess.
#ifndef CERES_GAIT_TRANSCRIPTION_GENERIC_GUESS_H_
#define CERES_GAIT_TRANSCRIPTION_GENERIC_GUESS_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ceres_gait/models/model_catalog.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {

// The swing pairings, the default ("lateral", every legged model's) first.
inline const std::vector<std::string>& SwingPairings() {
  static const std::vector<std::string> pairings = {
      "lateral", "diagonal", "fore_aft"};
  return pairings;
}

// True for a model whose legs take every pairing: four legs in left/right
// pairs.
inline bool TakesSwingPairings(const ModelDescription& model) {
  return model.has_legs && model.contacts.size() == 4;
}

// True when `leg` swings with the left leg (leg 0) under `pairing`: legs
// 0, 2 (lateral), 0, 3 (diagonal) or 0, 1 (fore_aft) of a four-legged model;
// for two legs, leg 0.
inline bool SwingsAsLeft(const std::string& pairing, int leg) {
  const bool side = leg % 2 == 0, hind = leg < 2;
  if (pairing == "diagonal") return side == hind;
  if (pairing == "fore_aft") return hind;
  return side;
}

// Writes the guess of spec.initial_guess into every knot of *trajectory,
// whose time step must be set.
template <typename Model>
void FillGenericGuess(const ProblemSpec& spec,
                      const Vec<double, Model::kNumCoordinates>& q0,
                      const Vec<double, Model::kNumCoordinates>& qd0,
                      Trajectory* trajectory) {
  constexpr int kN = Model::kNumCoordinates;
  const int num_knots = trajectory->num_knots();
  const double h = *trajectory->h();
  const double duration = h * (num_knots - 1);
  const double kPi = std::acos(-1.0);
  for (int k = 0; k < num_knots; ++k) {
    Vec<double, kN> q = q0;
    Vec<double, kN> qd = qd0;
    const double t = h * k;
    const bool moving =
        spec.initial_guess != "hold" && (spec.half_stride || spec.full_stride);
    if (moving) {
      q[0] += spec.speed * t;
      qd[0] = spec.speed;
    }
    if constexpr (HasLegs<Model>::value) {
      double angle = 0.0, rate = 0.0;  // alpha_R - alpha0 = -(alpha_L - alpha0)
      const double amplitude = spec.swing_amplitude;
      if (spec.initial_guess == "legs_crossing") {
        angle = amplitude * std::sin(kPi * t / duration);
        rate = amplitude * kPi / duration * std::cos(kPi * t / duration);
      } else if (spec.initial_guess == "linear_swing") {
        angle = -amplitude * (1.0 - 2.0 * t / duration);
        rate = 2.0 * amplitude / duration;
      }
      if (spec.initial_guess == "legs_crossing" ||
          spec.initial_guess == "linear_swing") {
        // One foot per leg; the legs swinging as L go one way.
        for (int leg = 0; leg < Model::kNumContacts; ++leg) {
          const double sign =
              SwingsAsLeft(spec.swing_pairing, leg) ? -1.0 : 1.0;
          const int alpha = Model::AlphaIndex(leg);
          q[alpha] = q0[alpha] + sign * angle;
          qd[alpha] = sign * rate;
          q[Model::HipMotorIndex(leg)] = q[alpha] - q0[alpha];
          qd[Model::HipMotorIndex(leg)] = qd[alpha];
        }
      }
    }
    std::copy(q.data(), q.data() + kN, trajectory->q(k));
    std::copy(qd.data(), qd.data() + kN, trajectory->qd(k));
    std::fill(
        trajectory->tau(k), trajectory->tau(k) + trajectory->num_inputs(), 0.0);
    std::fill(trajectory->lambda(k),
              trajectory->lambda(k) + trajectory->num_contact_forces(),
              0.0);
  }
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TRANSCRIPTION_GENERIC_GUESS_H_
