// Relaxed contact complementarity of one knot: conditions (2), (3) and (5) of
// the paper, phi_y >= 0, lambda_y >= 0, phi_y lambda_y = 0, relaxed to
// phi_y lambda_y = epsilon and written as one smoothed Fischer-Burmeister
// equality per contact (ceres_gait/numerics/smooth_functions.h):
//
//   r_i = FB(phi_y,i / h0, lambda_y,i; epsilon / h0)
//       = phi_y,i / h0 + lambda_y,i
//         - sqrt((phi_y,i / h0)^2 + lambda_y,i^2 + 2 epsilon / h0)
//
// for every contact i of the model, with phi_y,i = Model::ContactGaps(q)[i] and
// lambda_y,i = lambda[Model::NormalForceIndex(i)]. The gap is taken directly
// from q and divided by the fixed velocity scale h0 (e.g. the initial time
// step), which puts the residual in velocity-like units: unscaled, its weight
// shrinks like h^2 relative to the dynamics and a knot after lift-off can keep
// a ground force with its foot off the ground. The zero set is exactly
// phi_y > 0, lambda_y > 0, phi_y lambda_y = epsilon.
//
// epsilon is read through a pointer at every evaluation: the homotopy driver
// lowers it between solves. It must stay > 0.
//
// Parameter blocks, in order: q_k [kNumCoordinates],
// lambda_k [kNumContactForces]. Residuals: kNumContacts.
#ifndef CERES_GAIT_RESIDUALS_CONTACT_COMPLEMENTARITY_H_
#define CERES_GAIT_RESIDUALS_CONTACT_COMPLEMENTARITY_H_

#include "ceres/autodiff_cost_function.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/smooth_functions.h"

namespace ceres_gait {

template <typename Model>
class ContactComplementarity {
 public:
  static constexpr int kNumResiduals = Model::kNumContacts;

  // `relaxation` points at epsilon and must outlive the functor; `gap_scale`
  // is h0 > 0.
  ContactComplementarity(const Model& model,
                         const double* relaxation,
                         double gap_scale)
      : model_(model), relaxation_(relaxation), gap_scale_(gap_scale) {}

  template <typename T>
  bool operator()(const T* q_ptr, const T* lambda_ptr, T* residual) const {
    const Vec<T, Model::kNumCoordinates> q =
        ConstVecMap<T, Model::kNumCoordinates>(q_ptr);
    const Vec<T, Model::kNumContacts> gaps = model_.ContactGaps(q);
    const T inverse_scale(1.0 / gap_scale_);
    const T scaled_relaxation(*relaxation_ / gap_scale_);
    for (int i = 0; i < Model::kNumContacts; ++i) {
      residual[i] = FischerBurmeister(gaps[i] * inverse_scale,
                                      lambda_ptr[Model::NormalForceIndex(i)],
                                      scaled_relaxation);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const double* relaxation,
                                     double gap_scale) {
    return new ceres::AutoDiffCostFunction<ContactComplementarity,
                                           kNumResiduals,
                                           Model::kNumCoordinates,
                                           Model::kNumContactForces>(
        new ContactComplementarity(model, relaxation, gap_scale));
  }

 private:
  Model model_;
  const double* relaxation_;
  double gap_scale_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_CONTACT_COMPLEMENTARITY_H_
