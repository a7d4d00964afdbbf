// Newton steps on a whole ceres::Problem: the second-order phase that the
// Gauss-Newton steps of ceres::Solve do not have.
//
// ceres::Solve minimises F(x) = 1/2 |r(x)|^2 with the Gauss-Newton model
// J^T J of the Hessian. On an augmented Lagrangian at its multipliers that
// model drops the curvature of the constraints weighted by their multipliers,
// sum_k lambda_k nabla^2 c_k, which is the only curvature along the
// constraint manifold besides the cost's few residuals: the steps there are
// first order, and the objective creeps
// (docs/experiments/shooting_optimality.md, "Newton steps"). This minimiser
// uses the whole Hessian,
//
//   H = J^T J + sum_k r_k nabla^2 r_k,
//
// with J^T J from the exact (autodiff) Jacobian and the second-order part S
// differenced from Jacobians at perturbed points with the residuals held:
//
//   S e_j = (J(x + h_j e_j)^T r(x) - J(x - h_j e_j)^T r(x)) / (2 h_j).
//
// Columns whose rows of H do not overlap are perturbed together (a greedy
// colouring of H's pattern, which is that of J^T J). A few columns are dense
// (a phase duration enters every interval of its phase): each is a colour of
// its own, and its row of S is taken from its column, S being symmetric; the
// colouring ignores those rows. The residuals scale with sqrt(penalty), the
// differenced part does not grow with the penalty: r_k ~ lambda_k /
// sqrt(rho) and nabla^2 r_k ~ sqrt(rho) nabla^2 c_k.
//
// Steps solve (H + nu D) d = -g with D = diag(J^T J) (clamped as Ceres's
// Levenberg-Marquardt does), by a sparse Cholesky factorisation (Eigen); nu
// rises until the matrix is positive definite and the step reduces F by a
// useful fraction of the quadratic model's prediction, and falls after good
// steps. Manifolds (SubsetManifold) are honoured through Manifold::Plus and
// the problem's bounds by projection. Loss functions are used as
// Problem::Evaluate applies them (Ceres's first-order correction).
//
// Near a kink the steps do not converge: on the softplus of the shooting's
// positive power at delta <= 1e-4 the quadratic model holds only over steps
// that change the power by less than delta, whatever the difference step
// (1e-5 and 1e-8 measured, docs/experiments/shooting_optimality.md, "Newton
// steps").
#ifndef CERES_GAIT_SOLVERS_NEWTON_MINIMIZER_H_
#define CERES_GAIT_SOLVERS_NEWTON_MINIMIZER_H_

#include <string>

#include "Eigen/SparseCore"
#include "ceres/problem.h"

namespace ceres_gait {

struct NewtonOptions {
  // Accepted Newton steps at most (each costs 2 x colours Jacobian
  // evaluations for the Hessian and one per damping trial).
  int max_iterations = 10;
  // Stop when the cost falls by less than this (relative) in a step.
  double function_tolerance = 1e-14;
  // Stop when the largest gradient entry is below this.
  double gradient_tolerance = 1e-12;
  // Difference step h_j = relative_step * max(1, |x_j|) in tangent
  // coordinates. Central differences: the error is O(h^2).
  double relative_step = 1e-5;
  // The first damping nu, relative to D = diag(J^T J).
  double initial_damping = 1e-8;
  // Damping trials per step before giving up.
  int max_damping_trials = 20;
  // Problem::Evaluate's threads.
  int num_threads = 1;
};

struct NewtonSummary {
  int iterations = 0;            // accepted steps
  int jacobian_evaluations = 0;  // including the differenced ones
  int colours = 0;               // perturbation groups of the Hessian
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double gradient_max_norm = 0.0;  // at the final point
  double final_damping = 0.0;
  std::string message;
};

// Minimises `problem` from the current parameter values, which hold the
// result on return. False (with summary->message saying why) if the problem
// could not be evaluated; a run that stops on max_iterations or on its
// damping trials returns true with the best point found.
bool MinimizeWithNewtonSteps(ceres::Problem* problem,
                             const NewtonOptions& options,
                             NewtonSummary* summary);

// The Hessian H = J^T J + S at the problem's current parameter values, in
// the tangent coordinates of Problem::Evaluate's columns (all non-constant
// blocks, in the problem's order). *colours (optional): the perturbation
// groups used. False if the problem could not be evaluated.
bool EvaluateNewtonHessian(ceres::Problem* problem,
                           const NewtonOptions& options,
                           Eigen::SparseMatrix<double>* hessian,
                           int* colours = nullptr);

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_NEWTON_MINIMIZER_H_
