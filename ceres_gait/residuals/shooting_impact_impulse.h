// ShootingImpactImpulse: inequalities g <= 0 at a touchdown at the end of a
// multiple-shooting interval (notation:
// ceres_gait/residuals/shooting_interval_spec.h), one per foot that is
// closed before and after it: g = -Lambda_y,c, the normal impulse of the
// plastic impact (eqs. 9-10) [the model's force x time] at the interval's
// end e (before the impact) on a foot that was already down. A negative
// impulse would pull that foot onto the ground; the event-driven simulation
// releases it instead, so the prescribed sequence would not be what the
// dynamics does. And one per foot that the touchdown releases (closed
// before, open after: a swap L -> R): g = +Lambda_y,c of the impact with
// that foot kept closed as well. The simulation releases a foot only when
// that impulse would pull (and the plastic impact's complementarity has one
// solution), so a positive one means the foot stays down.
//
// Parameter blocks: s [2n], tau_j [nu], tau_j+1 [nu], T_p [1] (the
// interval's flow, shared: ceres_gait/residuals/shooting_interval_flow.h).
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_IMPACT_IMPULSE_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_IMPACT_IMPULSE_H_

#include <array>
#include <memory>
#include <utility>

#include "ceres/cost_function.h"
#include "ceres/jet.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_flow_residual.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

template <typename Model>
class ShootingImpactImpulse final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // No own blocks.
  ShootingImpactImpulse(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {}) {}

  // The feet that stay closed through a touchdown, and those it releases
  // (none: no rows).
  static unsigned StayingClosed(const ShootingIntervalSpec& spec) {
    if (!HasTouchdown(spec)) return 0u;
    return spec.closed & spec.next_closed;
  }
  static unsigned Released(const ShootingIntervalSpec& spec) {
    if (!HasTouchdown(spec)) return 0u;
    return spec.closed & ~spec.next_closed;
  }
  static int Rows(const ShootingIntervalSpec& spec) {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      rows += ((StayingClosed(spec) | Released(spec)) >> c) & 1u;
    }
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    const int rows = this->num_residuals();
    if (!any_jacobian) {
      Impulses<double>(x.template head<2 * kN>(), residuals);
      return AllFinite(residuals, rows);
    }
    // d g / d (q_e, q'_e), then the chain rule through the flow.
    using J = ceres::Jet<double, 2 * kN>;
    Vec<J, 2 * kN> end;
    for (int i = 0; i < 2 * kN; ++i) end[i] = J(x[i], i);
    std::array<J, kC> g;
    Impulses<J>(end, g.data());
    Eigen::Matrix<double, Eigen::Dynamic, 2 * kN, Eigen::RowMajor> dg(rows,
                                                                      2 * kN);
    for (int i = 0; i < rows; ++i) {
      residuals[i] = g[i].a;
      dg.row(i) = g[i].v.transpose();
    }
    this->WriteFlowJacobians(dg * flow_jacobian.template topRows<2 * kN>(),
                             jacobians);
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingImpactImpulse(std::move(flow), smoothing);
  }

 private:
  static bool HasTouchdown(const ShootingIntervalSpec& spec) {
    return spec.end == IntervalEnd::kTransition &&
           (spec.next_closed & ~spec.closed) != 0u;
  }

  // g_c = -Lambda_y,c for the feet that stay closed, then g_c = +Lambda_y,c
  // (with them kept closed) for the feet released, each in contact order.
  template <typename T>
  void Impulses(const Vec<T, 2 * kN>& end, T* g) const {
    const ShootingIntervalSpec& spec = this->flow().spec();
    const Vec<T, kN> q = end.template head<kN>();
    const Vec<T, kN> qd = end.template tail<kN>();
    int row = 0;
    if (StayingClosed(spec) != 0u) {
      const Vec<T, Model::kNumContactForces> impulse =
          ImpactMap(this->flow().model(), q, qd, spec.next_closed).second;
      for (int c = 0; c < kC; ++c) {
        if (StayingClosed(spec) >> c & 1u) {
          g[row++] = -impulse[Model::NormalForceIndex(c)];
        }
      }
    }
    if (Released(spec) != 0u) {
      const Vec<T, Model::kNumContactForces> impulse =
          ImpactMap(this->flow().model(), q, qd, spec.next_closed | spec.closed)
              .second;
      for (int c = 0; c < kC; ++c) {
        if (Released(spec) >> c & 1u) {
          g[row++] = impulse[Model::NormalForceIndex(c)];
        }
      }
    }
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_IMPACT_IMPULSE_H_
