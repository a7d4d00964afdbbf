// Where a multiple-shooting solve (ceres_gait/shooting/multiple_shooting.h)
// starts: its nodes and torque nodes from a collocation trajectory
// (interpolated at the node times, moved onto the contacts of each phase)
// or from the solution on a coarser grid (integrated along its intervals),
// and the coarse solution's multipliers on the finer grid's blocks.
//
// The parameter memory: nodes [num_nodes][2n] (one per interval, and a last
// one for a motion that is not cyclic), torque nodes [P (M + 1)][nu]
// (interval (p, j) runs from torque p (M + 1) + j to the next) and the phase
// durations [P].
//
// Internal to the shooting: not part of the public API.
#ifndef CERES_GAIT_SHOOTING_SHOOTING_START_H_
#define CERES_GAIT_SHOOTING_SHOOTING_START_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "ceres_gait/models/contact_dynamics.h"
#include "ceres_gait/numerics/eigen_types.h"
#include "ceres_gait/numerics/fixed_size_cholesky.h"
#include "ceres_gait/residuals/shooting_interval_flow.h"
#include "ceres_gait/residuals/shooting_interval_spec.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/shooting/node_spacing.h"
#include "ceres_gait/solvers/constraint_set.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {
namespace internal {

// Linear interpolation of the collocation trajectory at time t.
void Interpolate(const Trajectory& trajectory,
                 double t,
                 std::vector<double>* q,
                 std::vector<double>* qd);

// Moves a node of a phase with the contacts `closed` onto their constraint
// manifold: the gaps of closed feet to 0 (minimum-norm Gauss-Newton steps in
// the metric of M) and then their contact-point velocity to 0 (the plastic
// impact map, the M-orthogonal projection). The interpolated collocation
// state is close to, but not on, that manifold (backward Euler holds the
// gap at the knots, so the continuous-time normal velocity of a stance foot
// is off by O(h)).
template <typename Model>
void ProjectOntoContacts(const Model& model,
                         unsigned closed,
                         std::vector<double>* node) {
  constexpr int kN = Model::kNumCoordinates;
  if (closed == 0) return;
  Vec<double, kN> q = ConstVecMap<double, kN>(node->data());
  std::vector<int> normal_rows;
  std::vector<int> contacts;
  for (int c = 0; c < Model::kNumContacts; ++c) {
    if (closed >> c & 1u) {
      normal_rows.push_back(Model::NormalForceIndex(c));
      contacts.push_back(c);
    }
  }
  const int m = static_cast<int>(contacts.size());
  for (int iteration = 0; iteration < 5; ++iteration) {
    const Vec<double, Model::kNumContacts> gaps = model.ContactGaps(q);
    Eigen::VectorXd gap(m);
    for (int i = 0; i < m; ++i) gap[i] = gaps[contacts[i]];
    if (gap.cwiseAbs().maxCoeff() < 1e-13) break;
    const FixedSizeCholesky<double, kN> factor(model.MassMatrix(q));
    const auto closed_jacobian = ClosedJacobian(model, q, factor, normal_rows);
    const Eigen::MatrixXd delassus =
        closed_jacobian.jacobian * closed_jacobian.inverse_mass_jt;
    q -= closed_jacobian.inverse_mass_jt * delassus.llt().solve(gap);
  }
  const Vec<double, kN> qd =
      ImpactMap(model,
                q,
                Vec<double, kN>(ConstVecMap<double, kN>(node->data() + kN)),
                closed)
          .first;
  std::copy(q.data(), q.data() + kN, node->begin());
  std::copy(qd.data(), qd.data() + kN, node->begin() + kN);
}

// The start on the collocation trajectory `guess`: each node its state at
// the node's time (moved onto the phase's contacts with
// options.project_initial_guess), each torque node the collocation torque of
// the interval that holds its time, the phases lasting `durations`.
template <typename Model>
void StartOnCollocation(const Model& model,
                        const Trajectory& guess,
                        const std::vector<ShootingPhase>& phases,
                        const ShootingOptions& options,
                        const std::vector<double>& durations,
                        std::vector<std::vector<double>>* nodes,
                        std::vector<std::vector<double>>* torques) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  const int num_phases = static_cast<int>(phases.size());
  const int m = options.intervals_per_phase;
  double phase_start = 0.0;
  std::vector<double> q, qd;
  for (int p = 0; p < num_phases; ++p) {
    for (int j = 0; j <= m; ++j) {
      const double t =
          phase_start + durations[p] * NodeFraction(options.node_spacing, m, j);
      if (j < m) {
        const int index = p * m + j;
        Interpolate(guess, t, &q, &qd);
        std::copy(q.begin(), q.end(), (*nodes)[index].begin());
        std::copy(qd.begin(), qd.end(), (*nodes)[index].begin() + kN);
        if (options.project_initial_guess) {
          ProjectOntoContacts(model, phases[p].closed, &(*nodes)[index]);
        }
      }
      // The collocation torque of the interval that holds t (inside the
      // phase: a little after its start, a little before its end).
      const double inside =
          t + (j == m ? -0.25 * IntervalFraction(options.node_spacing, m, j - 1)
                      : 0.25 * IntervalFraction(options.node_spacing, m, j)) *
                  durations[p];
      const int knot =
          std::clamp(static_cast<int>(std::ceil(inside / guess.h_value())),
                     1,
                     guess.num_knots() - 1);
      std::copy(guess.tau(knot),
                guess.tau(knot) + kNu,
                (*torques)[p * (m + 1) + j].begin());
    }
    phase_start += durations[p];
  }
  // A motion that is not cyclic has a last node of its own.
  if (static_cast<int>(nodes->size()) > num_phases * m) {
    Interpolate(guess, phase_start, &q, &qd);
    std::copy(q.begin(), q.end(), nodes->back().begin());
    std::copy(qd.begin(), qd.end(), nodes->back().begin() + kN);
  }
}

// The start of a finer grid on the coarse solution: coarse interval J of
// phase p becomes fine intervals J r ... J r + r - 1 (r = fine / coarse
// intervals per phase; the grids share their node spacing, which nests).
// Their torque nodes sample the coarse interval's
// linear torque, and their nodes are the coarse node integrated along it
// with the fine grid's substeps, so that the start is feasible up to the
// integration error.
template <typename Model>
void StartOnCoarseSolution(const Model& model,
                           const ShootingSolution& coarse,
                           int substeps,
                           const std::vector<double>& durations,
                           std::vector<std::vector<double>>* nodes,
                           std::vector<std::vector<double>>* torques) {
  constexpr int kN = Model::kNumCoordinates;
  constexpr int kNu = Model::kNumInputs;
  const int num_phases = static_cast<int>(coarse.phases.size());
  const int coarse_m = coarse.intervals_per_phase;
  const int m = static_cast<int>(torques->size()) / num_phases - 1;
  const int r = m / coarse_m;
  const NodeSpacing spacing = coarse.node_spacing;
  for (int p = 0; p < num_phases; ++p) {
    for (int big = 0; big < coarse_m; ++big) {
      const int c = p * coarse_m + big;
      const Vec<double, kNu> tau_a =
          ConstVecMap<double, kNu>(coarse.tau[c].data());
      const Vec<double, kNu> tau_b =
          ConstVecMap<double, kNu>(coarse.tau_end[c].data());
      Vec<double, 2 * kN> s;
      s.template head<kN>() = ConstVecMap<double, kN>(coarse.q[c].data());
      s.template tail<kN>() = ConstVecMap<double, kN>(coarse.qd[c].data());
      // Where fine node j lies in coarse interval `big` (0 to 1).
      const double big_start = NodeFraction(spacing, coarse_m, big);
      const double big_length = IntervalFraction(spacing, coarse_m, big);
      const auto within = [&](int j) {
        return (NodeFraction(spacing, m, j) - big_start) / big_length;
      };
      for (int i = 0; i < r; ++i) {
        const int j = big * r + i;
        const Vec<double, kNu> start = tau_a + within(j) * (tau_b - tau_a);
        const Vec<double, kNu> end =
            i + 1 == r
                ? tau_b
                : Vec<double, kNu>(tau_a + within(j + 1) * (tau_b - tau_a));
        const double length = durations[p] * IntervalFraction(spacing, m, j);
        std::copy(start.data(),
                  start.data() + kNu,
                  (*torques)[p * (m + 1) + j].begin());
        if (j + 1 == m) {
          std::copy(end.data(),
                    end.data() + kNu,
                    (*torques)[p * (m + 1) + m].begin());
        }
        std::copy(s.data(), s.data() + 2 * kN, (*nodes)[p * m + j].begin());
        ShootingIntervalSpec interval;
        interval.closed = coarse.phases[p].closed;
        interval.fraction = 1.0;
        interval.substeps = substeps;
        s = IntegrateShootingInterval(model,
                                      interval,
                                      /*delta=*/1.0,  // (the work is unused)
                                      s.data(),
                                      start,
                                      end,
                                      length)
                .template head<2 * kN>();
      }
    }
  }
  // A motion that is not cyclic has a last node of its own.
  if (static_cast<int>(nodes->size()) > num_phases * m) {
    std::copy(
        coarse.q.back().begin(), coarse.q.back().end(), nodes->back().begin());
    std::copy(coarse.qd.back().begin(),
              coarse.qd.back().end(),
              nodes->back().begin() + kN);
  }
}

// The coarse solution's multipliers on the finer grid's blocks (see
// SolveMultipleShootingOnFinerGrid). Blocks are matched by group, node and
// their order among the blocks of that group and node; a block whose
// coarse partner has another size keeps 0.
void TransferMultipliers(const ShootingSolution& coarse,
                         int m,
                         ConstraintSet* constraints);

}  // namespace internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_SHOOTING_SHOOTING_START_H_
