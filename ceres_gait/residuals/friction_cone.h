// Linearised friction cone of one knot: condition (4) of the paper,
// (mu lambda_y)^2 - lambda_x^2 >= 0, written as its two linear half-planes
// (docs/method.md section 3.3), as inequality constraints g <= 0 for the
// augmented-Lagrangian wrapper:
//
//   g[2j]     =  lambda_x,i - mu lambda_y,i     [force]
//   g[2j + 1] = -lambda_x,i - mu lambda_y,i     [force]
//
// for every contact i of the model that has a tangential force
// (Model::TangentialForceIndex(i) >= 0), j counting those contacts in order,
// with lambda_x,i = lambda[Model::TangentialForceIndex(i)] and lambda_y,i =
// lambda[Model::NormalForceIndex(i)]. The quadratic form has a vanishing
// gradient at lambda = 0 and left lambda_x ~ 8e-4 in swing (measured); the
// half-planes do not. Together they also imply lambda_y >= 0 when mu > 0.
//
// mu (the friction coefficient, e.g. model.parameters().mu) is fixed at
// construction.
//
// Parameter blocks: lambda_k [kNumContactForces]. Residuals: 2 per contact
// with a tangential force, counted at construction (ceres::DYNAMIC).
#ifndef CERES_GAIT_RESIDUALS_FRICTION_CONE_H_
#define CERES_GAIT_RESIDUALS_FRICTION_CONE_H_

#include <vector>

#include "ceres/autodiff_cost_function.h"
#include "glog/logging.h"

namespace ceres_gait {

template <typename Model>
class FrictionCone {
 public:
  explicit FrictionCone(double mu) : mu_(mu) {
    CHECK_GE(mu, 0.0);
    for (int i = 0; i < Model::kNumContacts; ++i) {
      if (Model::TangentialForceIndex(i) >= 0) contacts_.push_back(i);
    }
  }

  int num_residuals() const { return 2 * static_cast<int>(contacts_.size()); }

  template <typename T>
  bool operator()(const T* lambda, T* residual) const {
    const T mu(mu_);
    for (size_t j = 0; j < contacts_.size(); ++j) {
      const int i = contacts_[j];
      const T& tangential = lambda[Model::TangentialForceIndex(i)];
      const T& normal = lambda[Model::NormalForceIndex(i)];
      residual[2 * j] = tangential - mu * normal;
      residual[2 * j + 1] = -tangential - mu * normal;
    }
    return true;
  }

  static ceres::CostFunction* Create(double mu) {
    auto* functor = new FrictionCone(mu);
    const int num_residuals = functor->num_residuals();
    CHECK_GT(num_residuals, 0) << "no contact has a tangential force";
    return new ceres::AutoDiffCostFunction<FrictionCone,
                                           ceres::DYNAMIC,
                                           Model::kNumContactForces>(
        functor, num_residuals);
  }

 private:
  double mu_;
  std::vector<int> contacts_;  // contacts with a tangential force
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_FRICTION_CONE_H_
