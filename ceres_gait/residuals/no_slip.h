// No slip of a loaded foot: condition (6) of the paper, Psi_x,i lambda_y,i =
// 0, relaxed to the band -b <= Psi_x,i lambda_y,i <= b (docs/method.md section
// 3.3) and written as two inequality constraints g <= 0 per contact for the
// augmented-Lagrangian wrapper:
//
//   g[2i]     =  Psi_x,i lambda_y,i - b     [velocity * force]
//   g[2i + 1] = -Psi_x,i lambda_y,i - b
//
//   Psi_x,i = (J(q) q')[Model::TangentialForceIndex(i)]
//
// the tangential contact-point velocity of contact i (for the biped the
// rolling-foot row of Model::ContactJacobian), lambda_y,i =
// lambda[Model::NormalForceIndex(i)] the normal force, and
//
//   b = max(epsilon, b_min).
//
// Why a floor: the Fischer-Burmeister contact keeps lambda_y = epsilon /
// phi_y > 0 in swing, so a band of epsilon alone turns (6) into |Psi_x| <=
// phi_y and its violation stalled at 2e-6 (measured); b_min ~ 3e-7 worked
// against a 1e-6 acceptance.
//
// epsilon is read through a pointer at every evaluation (the homotopy driver
// lowers it between solves); b_min is fixed at construction. Every contact of
// the model must have a tangential force.
//
// Parameter blocks, in order: q_k [kNumCoordinates], q'_k [kNumCoordinates],
// lambda_k [kNumContactForces]. Residuals: 2 kNumContacts.
#ifndef CERES_GAIT_RESIDUALS_NO_SLIP_H_
#define CERES_GAIT_RESIDUALS_NO_SLIP_H_

#include <algorithm>

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
class NoSlip {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNumResiduals = 2 * Model::kNumContacts;

  // `relaxation` points at epsilon and must outlive the functor;
  // `band_floor` is b_min >= 0.
  NoSlip(const Model& model, const double* relaxation, double band_floor)
      : model_(model), relaxation_(relaxation), band_floor_(band_floor) {
    CHECK(relaxation != nullptr);
    CHECK_GE(band_floor, 0.0);
    for (int i = 0; i < Model::kNumContacts; ++i) {
      CHECK_GE(Model::TangentialForceIndex(i), 0)
          << "contact " << i << " has no tangential force";
    }
  }

  // The band b = max(epsilon, b_min) at the current epsilon.
  double Band() const { return std::max(*relaxation_, band_floor_); }

  template <typename T>
  bool operator()(const T* q_ptr,
                  const T* qd_ptr,
                  const T* lambda,
                  T* residual) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(q_ptr);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(qd_ptr);
    const Vec<T, Model::kNumContactForces> velocity =
        model_.ContactJacobian(q) * qd;
    const T band(Band());
    for (int i = 0; i < Model::kNumContacts; ++i) {
      const T slip = velocity[Model::TangentialForceIndex(i)] *
                     lambda[Model::NormalForceIndex(i)];
      residual[2 * i] = slip - band;
      residual[2 * i + 1] = -slip - band;
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const double* relaxation,
                                     double band_floor) {
    return new ceres::AutoDiffCostFunction<NoSlip,
                                           kNumResiduals,
                                           kN,
                                           kN,
                                           Model::kNumContactForces>(
        new NoSlip(model, relaxation, band_floor));
  }

 private:
  Model model_;
  const double* relaxation_;
  double band_floor_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_NO_SLIP_H_
