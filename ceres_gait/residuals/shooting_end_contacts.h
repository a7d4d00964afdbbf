// ShootingEndContacts: the contact conditions at a multiple-shooting phase's
// end state (notation: ceres_gait/residuals/shooting_interval_spec.h),
// before its impact or lift-off, with the end torque, that neither the nodes
// nor the event rows hold (ShootingOptions::end_contact_constraints): the
// normal-force and friction inequalities of the feet that stay closed
// (ceres_gait/residuals/closed_foot_rows.h), and lambda_x = 0 for a foot that
// lifts off. Forces in the model's force, gaps in length.
//
// Parameter blocks: as the interval's flow, s [2n], tau_j [nu], tau_j+1
// [nu], T_p [1] (ceres_gait/residuals/shooting_interval_flow.h).
#ifndef CERES_GAIT_RESIDUALS_SHOOTING_END_CONTACTS_H_
#define CERES_GAIT_RESIDUALS_SHOOTING_END_CONTACTS_H_

#include <array>
#include <memory>
#include <utility>

#include "ceres/cost_function.h"
#include "ceres/jet.h"
#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/residuals/closed_foot_rows.h"
#include "ceres_gait/residuals/shooting_flow_residual.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"

namespace ceres_gait {

// ShootingEndContacts: the contact conditions at the end state of a phase's
// last interval, before its impact or lift-off, with the interval's end
// torque, that no other block holds. With lambda = the constrained dynamics'
// contact forces of the phase's closed set at x_e = the flow's (q_e, q'_e):
//
//   feet that stay closed (kInequalities):
//     -lambda_y <= 0,  lambda_x - mu lambda_y <= 0,  -lambda_x - mu lambda_y <=
//     0
//   feet that lift off at the phase's end (kLiftOffTangential, equalities):
//     lambda_x = 0
//   open feet, only where the end state is no other node's (an acyclic
//   problem's last interval; kInequalities):
//     -phi_y <= 0
//
// The nodes hold the node constraints with each interval's start torque, but
// a phase's end state is no node of that phase (the node there is the next
// phase's start, after the impact), so without this block a stance foot may
// leave its friction cone at its last instant
// (docs/experiments/shooting_grids.md). Left out, because other rows hold them
// exactly: an open foot's gap (the positions do not jump, so it is the next
// node's gap, or the touchdown event phi_y = 0), and a leaving foot's -lambda_y
// (the lift-off event lambda_y = 0 at the same state and torque). With lambda_y
// = 0 the cone leaves only lambda_x = 0, one equality instead of two opposed
// inequalities. Rows repeated, or three rows in a plane of two, make the
// active constraints' Jacobian rank-deficient at the solution.
// dg/dp = dg/dx dx_e/dp + dg/dtau_end dtau_end/dp, the first factors by
// automatic differentiation.
enum class EndContactRows { kInequalities, kLiftOffTangential };

template <typename Model>
class ShootingEndContacts final : public FlowResidual<Model> {
 public:
  using Flow = ShootingFlow<Model>;
  using Base = FlowResidual<Model>;
  static constexpr int kN = Model::kNumCoordinates;
  static constexpr int kC = Model::kNumContacts;
  static constexpr int kNu = Model::kNumInputs;
  static constexpr int kVariables = 2 * kN + kNu;  // (x_e, tau_end)
  // At most -lambda_y and two friction rows per contact.
  static constexpr int kMaxRows = 3 * kC;

  ShootingEndContacts(std::shared_ptr<Flow> flow,
                      const double* smoothing,
                      double mu,
                      EndContactRows which)
      : Base(flow, smoothing, Rows(flow->spec(), which), {}),
        mu_(mu),
        which_(which) {}

  static int Rows(const ShootingIntervalSpec& spec, EndContactRows which) {
    int rows = 0;
    for (int c = 0; c < kC; ++c) {
      switch (RowsOf(spec, which, c)) {
        case ContactRows::kNone:
          break;
        case ContactRows::kGap:
        case ContactRows::kTangentialForce:
          rows += 1;
          break;
        case ContactRows::kClosedFoot:
          rows += ClosedFootRows<Model>(c);
          break;
      }
    }
    return rows;
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const int rows = this->num_residuals();
    Vec<double, Flow::kStates> x;
    typename Flow::Jacobian flow_jacobian;
    const bool any_jacobian =
        this->EvaluateFlow(parameters, jacobians, &x, &flow_jacobian);
    using J = ceres::Jet<double, kVariables>;
    Vec<J, 2 * kN> end;
    for (int i = 0; i < 2 * kN; ++i) end[i] = J(x[i], i);
    Vec<J, kNu> tau;
    for (int i = 0; i < kNu; ++i) tau[i] = J(parameters[2][i], 2 * kN + i);
    std::array<J, kMaxRows> g;
    Conditions(end, tau, g.data());
    for (int r = 0; r < rows; ++r) residuals[r] = g[r].a;
    if (any_jacobian) {
      typename Base::FlowDerivative d_p =
          Base::FlowDerivative::Zero(rows, Flow::kInputs);
      for (int r = 0; r < rows; ++r) {
        const Eigen::Matrix<double, 1, 2 * kN> d_x =
            g[r].v.template head<2 * kN>().transpose();
        d_p.row(r) = d_x * flow_jacobian.template topRows<2 * kN>();
        d_p.row(r).template segment<kNu>(2 * kN + kNu) +=
            g[r].v.template tail<kNu>().transpose();
      }
      this->WriteFlowJacobians(d_p, jacobians);
    }
    return AllFinite(residuals, rows);
  }

  static ceres::CostFunction* Create(const Model& model,
                                     const ShootingIntervalSpec& spec,
                                     double mu,
                                     EndContactRows which,
                                     const double* smoothing,
                                     std::shared_ptr<Flow> flow = nullptr) {
    if (flow == nullptr) flow = std::make_shared<Flow>(model, spec);
    return new ShootingEndContacts(std::move(flow), smoothing, mu, which);
  }

 private:
  // What the block holds for contact c (the cases of the header comment).
  enum class ContactRows { kNone, kGap, kClosedFoot, kTangentialForce };
  static ContactRows RowsOf(const ShootingIntervalSpec& spec,
                            EndContactRows which,
                            int c) {
    const bool closed = spec.closed >> c & 1u;
    const bool leaving = spec.end == IntervalEnd::kTransition && closed &&
                         !(spec.next_closed >> c & 1u);
    if (which == EndContactRows::kLiftOffTangential) {
      return leaving && Model::TangentialForceIndex(c) >= 0
                 ? ContactRows::kTangentialForce
                 : ContactRows::kNone;
    }
    if (!closed) {
      return spec.end == IntervalEnd::kContinue ? ContactRows::kGap
                                                : ContactRows::kNone;
    }
    return leaving ? ContactRows::kNone : ContactRows::kClosedFoot;
  }

  // The rows of Rows(spec, which_), in contact order.
  template <typename T>
  void Conditions(const Vec<T, 2 * kN>& end,
                  const Vec<T, kNu>& tau,
                  T* g) const {
    const ShootingIntervalSpec& spec = this->flow().spec();
    const Vec<T, kN> q = end.template head<kN>();
    const Vec<T, kN> qd = end.template tail<kN>();
    const Vec<T, kC> gaps = this->flow().model().ContactGaps(q);
    Vec<T, Model::kNumContactForces> lambda =
        Vec<T, Model::kNumContactForces>::Zero();
    if (spec.closed != 0u) {
      lambda =
          ConstrainedDynamics(this->flow().model(), q, qd, tau, spec.closed)
              .lambda;
    }
    int row = 0;
    for (int c = 0; c < kC; ++c) {
      switch (RowsOf(spec, which_, c)) {
        case ContactRows::kNone:
          break;
        case ContactRows::kGap:
          g[row++] = -gaps[c];
          break;
        case ContactRows::kClosedFoot:
          row += WriteClosedFootRows<Model>(lambda, c, mu_, g + row);
          break;
        case ContactRows::kTangentialForce:
          g[row++] = lambda[Model::TangentialForceIndex(c)];
          break;
      }
    }
  }

  double mu_;
  EndContactRows which_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_RESIDUALS_SHOOTING_END_CONTACTS_H_
