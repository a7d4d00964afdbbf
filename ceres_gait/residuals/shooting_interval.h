// ShootingInterval: one multiple-shooting interval's flow map and what its
// end must match (notation: ceres_gait/residuals/shooting_interval_spec.h;
// the flow: ceres_gait/residuals/shooting_interval_flow.h, the end state
// e = (q_e, q'_e) after the interval). Residuals, by the kind of the
// interval's end:
//   continue    r[0:2n] = s_next - e                  (continuity)
//   transition  r[0:2n] = s_next - (q_e, q'_e+), with q'_e+ the plastic
//               impact of C_p+1 (eqs. 9-10) when a contact closes; then one
//               event row per contact that changes: the gap phi_y,c(q_e) for
//               a touchdown, the normal force lambda_y,c(e; C_p) for a
//               lift-off (the event conditions);
//   periodic    r[0:2n] = e - s_first                  (last interval)
//   mirrored    r = (q_e[j] - Mirror(q_first)[j], j >= 1;
//                    q'_e - Mirror(q'_first);
//                    x_e - x_first - v D;
//                    alpha_L(e) - alpha_R(e))          (half stride)
// in the units of the state's entries (the gap a length, the force the
// model's force).
//
// Parameter blocks: s [2n], tau_j [nu], tau_j+1 [nu], T_p [1], s_next (or
// s_first) [2n], D [1]. The lift-off force uses tau_j+1.
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_H_

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "ceres/cost_function.h"
#include "ceres/jet.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/models/model_traits.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/shooting_flow_residual.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

// The residuals of an interval's end (see the file comment) from the flow
// x = (q_e, q'_e, W), the end torque, the next (or first) node and D.
template <typename Model, typename T>
void ShootingEndResiduals(const Model& model,
                          const ShootingIntervalSpec& spec,
                          const Vec<T, 2 * Model::kNumCoordinates + 1>& x,
                          const Vec<T, Model::kNumInputs>& tau,
                          const T* s_next,
                          const T* total_duration,
                          T* r) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kC = Model::kNumContacts;
  Vec<T, kN> q_end = x.template head<kN>();
  Vec<T, kN> qd_end = x.template segment<kN>(kN);
  int row = 2 * kN;
  switch (spec.end) {
    case IntervalEnd::kContinue:
      for (int i = 0; i < kN; ++i) {
        r[i] = s_next[i] - q_end[i];
        r[kN + i] = s_next[kN + i] - qd_end[i];
      }
      break;
    case IntervalEnd::kTransition: {
      const unsigned closing = spec.next_closed & ~spec.closed;
      const unsigned opening = spec.closed & ~spec.next_closed;
      const Vec<T, kC> gaps = model.ContactGaps(q_end);
      Vec<T, Model::kNumContactForces> lambda =
          Vec<T, Model::kNumContactForces>::Zero();
      if (opening != 0) {
        lambda =
            ConstrainedDynamics(model, q_end, qd_end, tau, spec.closed).lambda;
      }
      for (int c = 0; c < kC; ++c) {
        if (closing >> c & 1u) r[row++] = gaps[c];
        if (opening >> c & 1u) r[row++] = lambda[Model::NormalForceIndex(c)];
      }
      if (closing != 0) {
        qd_end = ImpactMap(model, q_end, qd_end, spec.next_closed).first;
      }
      for (int i = 0; i < kN; ++i) {
        r[i] = s_next[i] - q_end[i];
        r[kN + i] = s_next[kN + i] - qd_end[i];
      }
      break;
    }
    case IntervalEnd::kPeriodic:
      for (int i = 0; i < kN; ++i) {
        r[i] = q_end[i] - s_next[i];
        r[kN + i] = qd_end[i] - s_next[kN + i];
      }
      break;
    case IntervalEnd::kMirrored:
      if constexpr (HasMirror<Model>::value) {
        const Vec<T, kN> q_mirror =
            Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(s_next)));
        const Vec<T, kN> qd_mirror =
            Model::Mirror(Vec<T, kN>(ConstVecMap<T, kN>(s_next + kN)));
        r[0] = q_end[0] - s_next[0] - T(spec.speed) * total_duration[0];
        for (int i = 1; i < kN; ++i) r[i] = q_end[i] - q_mirror[i];
        for (int i = 0; i < kN; ++i) r[kN + i] = qd_end[i] - qd_mirror[i];
        if (spec.left_angle >= 0) {
          r[row++] = q_end[spec.left_angle] - q_end[spec.right_angle];
        }
      }
      break;
  }
}

// One interval's constraint rows. The flow is differentiated with Jets over
// the 2n + 2 nu + 1 parameters it depends on (not over all blocks: a Jet
// over the next node and D as well made the interval 3x slower); the end
// rows are then differentiated once more over (x, tau_end) and, apart, over
// (s_next, D), on which they depend directly.
template <typename Model>
class ShootingInterval final : public FlowResidual<Model> {
 public:
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kC = Model::kNumContacts;
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;

  // Own blocks: s_next (or s_first) [2n], D [1].
  ShootingInterval(std::shared_ptr<Flow> flow, const double* smoothing)
      : Base(flow, smoothing, Rows(flow->spec()), {2 * kN, 1}) {}

  static int Rows(const ShootingIntervalSpec& spec) {
    int rows = 2 * kN;
    if (spec.end == IntervalEnd::kTransition) {
      for (int c = 0; c < kC; ++c) {
        rows += ((spec.closed ^ spec.next_closed) >> c) & 1u;
      }
    }
    if (spec.end == IntervalEnd::kMirrored && spec.left_angle >= 0) rows += 1;
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    constexpr int kStates = Flow::kStates;
    const int rows = this->num_residuals();
    const Flow& flow = this->flow();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    const Vec<double, kNu> tau = ConstVecMap<double, kNu>(parameters[2]);
    if (!any_jacobian) {
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           x,
                           tau,
                           parameters[4],
                           parameters[5],
                           residuals);
      return AllFinite(residuals, rows);
    }
    // d r / d (x, tau_end), with s_next and D held.
    {
      using J = ceres::Jet<double, kStates + kNu>;
      Vec<J, kStates> xj;
      for (int i = 0; i < kStates; ++i) xj[i] = J(x[i], i);
      Vec<J, kNu> tauj;
      for (int i = 0; i < kNu; ++i) tauj[i] = J(tau[i], kStates + i);
      std::array<J, 2 * kN + 1> held;
      for (int i = 0; i < 2 * kN; ++i) held[i] = J(parameters[4][i]);
      held[2 * kN] = J(parameters[5][0]);
      std::vector<J> r(rows);
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           xj,
                           tauj,
                           held.data(),
                           held.data() + 2 * kN,
                           r.data());
      Eigen::Matrix<double, Eigen::Dynamic, kStates + kNu, Eigen::RowMajor> end(
          rows, kStates + kNu);
      for (int i = 0; i < rows; ++i) {
        residuals[i] = r[i].a;
        end.row(i) = r[i].v.transpose();
      }
      // Chain rule into the blocks s, tau_start, tau_end, T; tau_end also
      // enters directly.
      this->WriteFlowJacobians(end.template leftCols<kStates>() * flow_jacobian,
                               jacobians);
      if (jacobians[2] != nullptr) {
        Eigen::Map<Eigen::Matrix<double,
                                 Eigen::Dynamic,
                                 Eigen::Dynamic,
                                 Eigen::RowMajor>>(jacobians[2], rows, kNu) +=
            end.template rightCols<kNu>();
      }
    }
    // d r / d (s_next, D), with x and tau_end held.
    if (jacobians[4] != nullptr || jacobians[5] != nullptr) {
      using J = ceres::Jet<double, 2 * kN + 1>;
      Vec<J, kStates> xj;
      for (int i = 0; i < kStates; ++i) xj[i] = J(x[i]);
      Vec<J, kNu> tauj;
      for (int i = 0; i < kNu; ++i) tauj[i] = J(tau[i]);
      std::array<J, 2 * kN + 1> free;
      for (int i = 0; i < 2 * kN; ++i) free[i] = J(parameters[4][i], i);
      free[2 * kN] = J(parameters[5][0], 2 * kN);
      std::vector<J> r(rows);
      ShootingEndResiduals(flow.model(),
                           flow.spec(),
                           xj,
                           tauj,
                           free.data(),
                           free.data() + 2 * kN,
                           r.data());
      for (int i = 0; i < rows; ++i) {
        if (jacobians[4] != nullptr) {
          for (int k = 0; k < 2 * kN; ++k) {
            jacobians[4][i * 2 * kN + k] = r[i].v[k];
          }
        }
        if (jacobians[5] != nullptr) jacobians[5][i] = r[i].v[2 * kN];
      }
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingInterval(std::move(flow), smoothing);
  }
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_INTERVAL_H_
