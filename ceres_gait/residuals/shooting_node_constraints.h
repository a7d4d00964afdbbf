// ShootingNodeConstraints: inequalities g <= 0 at a multiple-shooting node
// (notation: ceres_gait/residuals/shooting_interval_spec.h): -phi_y of open
// contacts [length], -lambda_y of closed ones (lambda of the constrained
// dynamics at (s, tau) [the model's force]), and the friction half-planes
// +-lambda_x - mu lambda_y of closed feet with friction
// (ceres_gait/residuals/closed_foot_rows.h).
//
// Parameter blocks: s [2n], tau [nu]. Residuals: one per open contact, one
// or three per closed one (ceres::DYNAMIC).
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_NODE_CONSTRAINTS_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_NODE_CONSTRAINTS_H_

#include "ceres/autodiff_cost_function.h"
#include "ceres/cost_function.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/closed_foot_rows.h"

namespace ceres_gait {

template <typename Model>
class ShootingNodeConstraints {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;

  ShootingNodeConstraints(const Model& model, unsigned closed, double mu)
      : model_(model), closed_(closed), mu_(mu) {}

  int num_residuals() const {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      rows += closed_ >> c & 1u ? ClosedFootRows<Model>(c) : 1;
    }
    return rows;
  }

  template <typename T>
  bool operator()(const T* s, const T* tau, T* g) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(s);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(s + kN);
    const Vec<T, kC> gaps = model_.ContactGaps(q);
    Vec<T, Model::kNumContactForces> lambda =
        Vec<T, Model::kNumContactForces>::Zero();
    if (closed_ != 0) {
      lambda =
          ConstrainedDynamics(
              model_,
              q,
              qd,
              Vec<T, Model::kNumInputs>(ConstVecMap<T, Model::kNumInputs>(tau)),
              closed_)
              .lambda;
    }
    int row = 0;
    for (int c = 0; c < kC; ++c) {
      if (closed_ >> c & 1u) {
        row += WriteClosedFootRows<Model>(lambda, c, mu_, g + row);
      } else {
        g[row++] = -gaps[c];
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     unsigned closed,
                                     double mu) {
    auto* functor = new ShootingNodeConstraints(model, closed, mu);
    const int rows = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<ShootingNodeConstraints,
                                           ceres::DYNAMIC,
                                           2 * kN,
                                           Model::kNumInputs>(functor, rows);
  }

 private:
  Model model_;
  unsigned closed_;
  double mu_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_NODE_CONSTRAINTS_H_
