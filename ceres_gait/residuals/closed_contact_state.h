// ClosedContactState: a multiple-shooting node on the ground (notation:
// ceres_gait/residuals/shooting_interval_spec.h): phi_y,c(q) = 0 [length]
// and the contact-point velocity (J q')_rows = 0 [length / time] for each
// closed contact c (the first node of a sequence that starts in stance).
//
// Parameter blocks: s [2n]. Residuals: one gap per closed contact, then one
// velocity per closed contact-force row (ceres::DYNAMIC).
#ifndef CERES_GAIT_RESIDUALS_CLOSED_CONTACT_STATE_H_
#define CERES_GAIT_RESIDUALS_CLOSED_CONTACT_STATE_H_

#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "ceres/cost_function.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"

namespace ceres_gait {

template <typename Model>
class ClosedContactState {
 public:
  static constexpr int kN = Model::kNumCoordinates;

  ClosedContactState(const Model& model, unsigned closed)
      : model_(model), rows_(ClosedForceRows<Model>(closed)), closed_(closed) {}

  int num_residuals() const {
    int contacts = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) contacts += closed_ >> c & 1u;
    return contacts + static_cast<int>(rows_.size());
  }

  template <typename T>
  bool operator()(const T* s, T* r) const {
    const Vec<T, kN> q = ConstVecMap<T, kN>(s);
    const Vec<T, kN> qd = ConstVecMap<T, kN>(s + kN);
    const Vec<T, Model::kNumContacts> gaps = model_.ContactGaps(q);
    // Evaluated here: an auto product would refer to the temporary Jacobian.
    const Vec<T, Model::kNumContactForces> velocity =
        model_.ContactJacobian(q) * qd;
    int row = 0;
    for (int c = 0; c < Model::kNumContacts; ++c) {
      if (closed_ >> c & 1u) r[row++] = gaps[c];
    }
    for (int force_row : rows_) r[row++] = velocity[force_row];
    return true;
  }

  static ceres::CostFunction* Create(const Model& model, unsigned closed) {
    auto* functor = new ClosedContactState(model, closed);
    const int rows = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<ClosedContactState,
                                           ceres::DYNAMIC,
                                           2 * kN>(functor, rows);
  }

 private:
  Model model_;
  std::vector<int> rows_;
  unsigned closed_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_CLOSED_CONTACT_STATE_H_
