// Newton steps on a whole ceres::Problem (see newton_minimizer.h).
#include "ceres_gait/solvers/newton_minimizer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "Eigen/Core"
#include "Eigen/SparseCholesky"
#include "Eigen/SparseCore"
#include "ceres/crs_matrix.h"
#include "ceres/manifold.h"

namespace ceres_gait {
namespace {

// The problem's variable blocks in tangent coordinates, and moves along them.
class TangentSpace {
 public:
  explicit TangentSpace(ceres::Problem* problem) : problem_(problem) {
    std::vector<double*> all;
    problem->GetParameterBlocks(&all);
    for (double* block : all) {
      if (problem->IsParameterBlockConstant(block)) continue;
      blocks_.push_back(block);
      sizes_.push_back(problem->ParameterBlockSize(block));
      offsets_.push_back(dimension_);
      dimension_ += problem->ParameterBlockTangentSize(block);
    }
  }
  int dimension() const { return dimension_; }
  const std::vector<double*>& blocks() const { return blocks_; }

  std::vector<std::vector<double>> Save() const {
    std::vector<std::vector<double>> values;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      values.emplace_back(blocks_[b], blocks_[b] + sizes_[b]);
    }
    return values;
  }
  void Restore(const std::vector<std::vector<double>>& values) const {
    for (size_t b = 0; b < blocks_.size(); ++b) {
      std::copy(values[b].begin(), values[b].end(), blocks_[b]);
    }
  }
  // x <- Plus(base, delta), projected onto the problem's bounds.
  void Move(const std::vector<std::vector<double>>& base,
            const Eigen::VectorXd& delta) const {
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const ceres::Manifold* manifold = problem_->GetManifold(blocks_[b]);
      const double* step = delta.data() + offsets_[b];
      if (manifold != nullptr) {
        manifold->Plus(base[b].data(), step, blocks_[b]);
      } else {
        for (int i = 0; i < sizes_[b]; ++i)
          blocks_[b][i] = base[b][i] + step[i];
      }
      for (int i = 0; i < sizes_[b]; ++i) {
        blocks_[b][i] =
            std::clamp(blocks_[b][i],
                       problem_->GetParameterLowerBound(blocks_[b], i),
                       problem_->GetParameterUpperBound(blocks_[b], i));
      }
    }
  }
  // The magnitude of the coordinate behind tangent direction j (for the
  // difference step); 1 for a block with a manifold.
  Eigen::VectorXd Scales() const {
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(dimension_);
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (problem_->GetManifold(blocks_[b]) != nullptr) continue;
      for (int i = 0; i < sizes_[b]; ++i) {
        scale[offsets_[b] + i] = std::max(1.0, std::abs(blocks_[b][i]));
      }
    }
    return scale;
  }

 private:
  ceres::Problem* problem_;
  std::vector<double*> blocks_;
  std::vector<int> sizes_;
  std::vector<int> offsets_;
  int dimension_ = 0;
};

using SparseMatrix = Eigen::SparseMatrix<double>;

SparseMatrix ToSparse(const ceres::CRSMatrix& crs) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(crs.values.size());
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) {
      entries.emplace_back(row, crs.cols[k], crs.values[k]);
    }
  }
  SparseMatrix matrix(crs.num_rows, crs.num_cols);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

// Columns adjacent to each column in the pattern of J^T J (itself included).
std::vector<std::vector<int>> HessianPattern(const ceres::CRSMatrix& jacobian) {
  std::vector<std::vector<int>> adjacent(jacobian.num_cols);
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int a = jacobian.rows[row]; a < jacobian.rows[row + 1]; ++a) {
      for (int b = jacobian.rows[row]; b < jacobian.rows[row + 1]; ++b) {
        adjacent[jacobian.cols[a]].push_back(jacobian.cols[b]);
      }
    }
  }
  for (int j = 0; j < jacobian.num_cols; ++j) {
    adjacent[j].push_back(j);
    std::sort(adjacent[j].begin(), adjacent[j].end());
    adjacent[j].erase(std::unique(adjacent[j].begin(), adjacent[j].end()),
                      adjacent[j].end());
  }
  return adjacent;
}

// Perturbation groups: columns of the same group have no non-dense row of H
// in common. Dense columns come last, one per group.
std::vector<std::vector<int>> ColourColumns(
    const std::vector<std::vector<int>>& adjacent,
    const std::vector<bool>& dense) {
  const int n = static_cast<int>(adjacent.size());
  std::vector<int> colour(n, -1);
  std::vector<std::vector<int>> groups;
  std::vector<int> seen;  // last column that forbade a colour
  for (int j = 0; j < n; ++j) {
    if (dense[j]) continue;
    for (int i : adjacent[j]) {
      if (dense[i]) continue;
      for (int k : adjacent[i]) {
        if (!dense[k] && colour[k] >= 0) {
          if (static_cast<int>(seen.size()) <= colour[k]) {
            seen.resize(colour[k] + 1, -1);
          }
          seen[colour[k]] = j;
        }
      }
    }
    int c = 0;
    while (c < static_cast<int>(seen.size()) && seen[c] == j) ++c;
    colour[j] = c;
    if (c == static_cast<int>(groups.size())) groups.emplace_back();
    groups[c].push_back(j);
  }
  for (int j = 0; j < n; ++j) {
    if (dense[j]) groups.push_back({j});
  }
  return groups;
}

// Dense columns: more neighbours in H than a quarter of the columns (and than
// 60, so that a small problem has none).
std::vector<bool> DenseColumns(const std::vector<std::vector<int>>& adjacent) {
  const int n = static_cast<int>(adjacent.size());
  std::vector<bool> dense(n, false);
  for (int j = 0; j < n; ++j) {
    dense[j] = static_cast<int>(adjacent[j].size()) > std::max(60, n / 4);
  }
  return dense;
}

// The pattern of H, its dense columns and the perturbation groups.
struct Colouring {
  std::vector<std::vector<int>> adjacent;
  std::vector<bool> dense;
  std::vector<std::vector<int>> groups;
};

Colouring ColouringOf(const ceres::CRSMatrix& jacobian) {
  Colouring colouring;
  colouring.adjacent = HessianPattern(jacobian);
  colouring.dense = DenseColumns(colouring.adjacent);
  colouring.groups = ColourColumns(colouring.adjacent, colouring.dense);
  return colouring;
}

// H = J^T J + sym(S) at the current point of `space` (see the header), where
// `residuals` and `jacobian` were evaluated, and diag(J^T J) if
// `gauss_newton_diagonal` is not null. False if a perturbed point could not
// be evaluated. The parameters are restored on return.
bool AssembleHessian(ceres::Problem* problem,
                     const TangentSpace& space,
                     const ceres::Problem::EvaluateOptions& evaluate,
                     const Colouring& colouring,
                     const std::vector<double>& residuals,
                     const ceres::CRSMatrix& jacobian,
                     double relative_step,
                     SparseMatrix* hessian,
                     Eigen::VectorXd* gauss_newton_diagonal,
                     int* jacobian_evaluations) {
  const int n = space.dimension();
  const std::vector<std::vector<int>>& adjacent = colouring.adjacent;
  const std::vector<bool>& dense = colouring.dense;
  const SparseMatrix j_matrix = ToSparse(jacobian);
  const Eigen::VectorXd r =
      Eigen::Map<const Eigen::VectorXd>(residuals.data(), residuals.size());
  const auto base = space.Save();
  const Eigen::VectorXd scale = space.Scales();
  std::vector<Eigen::Triplet<double>> second_order;
  std::vector<int> owner(n, -1);
  bool evaluated = true;
  for (const std::vector<int>& group : colouring.groups) {
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (int j : group) step[j] = relative_step * scale[j];
    Eigen::VectorXd difference = Eigen::VectorXd::Zero(n);
    for (const double sign : {1.0, -1.0}) {
      space.Move(base, sign * step);
      ceres::CRSMatrix perturbed;
      ++*jacobian_evaluations;
      if (!problem->Evaluate(evaluate, nullptr, nullptr, nullptr, &perturbed)) {
        evaluated = false;
        break;
      }
      difference += sign * (ToSparse(perturbed).transpose() * r);
    }
    if (!evaluated) break;
    if (group.size() == 1 && dense[group[0]]) {
      const int j = group[0];
      for (int i = 0; i < n; ++i) {
        const double value = difference[i] / (2.0 * step[j]);
        if (value == 0.0) continue;
        // Column j, and row j by symmetry (its row is not differenced).
        // Between two dense columns each group gives half of the pair.
        if (i == j) {
          second_order.emplace_back(j, j, value);
          continue;
        }
        const double part = dense[i] ? 0.5 * value : value;
        second_order.emplace_back(i, j, part);
        second_order.emplace_back(j, i, part);
      }
    } else {
      for (int j : group) {
        for (int i : adjacent[j]) owner[i] = j;
      }
      for (int j : group) {
        for (int i : adjacent[j]) {
          if (dense[i] || owner[i] != j) continue;
          second_order.emplace_back(i, j, difference[i] / (2.0 * step[j]));
        }
      }
    }
  }
  space.Restore(base);
  if (!evaluated) return false;
  SparseMatrix s_matrix(n, n);
  s_matrix.setFromTriplets(second_order.begin(), second_order.end());
  const SparseMatrix gauss_newton =
      SparseMatrix(j_matrix.transpose() * j_matrix);
  if (gauss_newton_diagonal != nullptr) {
    *gauss_newton_diagonal = gauss_newton.diagonal();
  }
  *hessian =
      gauss_newton +
      SparseMatrix(0.5 * (s_matrix + SparseMatrix(s_matrix.transpose())));
  return true;
}

}  // namespace

bool EvaluateNewtonHessian(ceres::Problem* problem,
                           const NewtonOptions& options,
                           Eigen::SparseMatrix<double>* hessian,
                           int* colours) {
  const TangentSpace space(problem);
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = space.blocks();
  evaluate.num_threads = options.num_threads;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem->Evaluate(evaluate, nullptr, &residuals, nullptr, &jacobian)) {
    return false;
  }
  const Colouring colouring = ColouringOf(jacobian);
  if (colours != nullptr) *colours = static_cast<int>(colouring.groups.size());
  int evaluations = 0;
  return AssembleHessian(problem,
                         space,
                         evaluate,
                         colouring,
                         residuals,
                         jacobian,
                         options.relative_step,
                         hessian,
                         /*gauss_newton_diagonal=*/nullptr,
                         &evaluations);
}

bool MinimizeWithNewtonSteps(ceres::Problem* problem,
                             const NewtonOptions& options,
                             NewtonSummary* summary) {
  *summary = NewtonSummary();
  const TangentSpace space(problem);
  const int n = space.dimension();
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = space.blocks();
  evaluate.num_threads = options.num_threads;

  double cost = 0.0;
  std::vector<double> residuals;
  std::vector<double> gradient;
  ceres::CRSMatrix jacobian;
  const auto evaluate_all = [&]() {
    ++summary->jacobian_evaluations;
    return problem->Evaluate(evaluate, &cost, &residuals, &gradient, &jacobian);
  };
  if (!evaluate_all()) {
    summary->message = "the problem could not be evaluated at the start";
    return false;
  }
  summary->initial_cost = cost;

  // The pattern of H, its dense columns and the perturbation groups.
  const Colouring colouring = ColouringOf(jacobian);
  summary->colours = static_cast<int>(colouring.groups.size());

  double nu = options.initial_damping;
  std::ostringstream why;
  bool stopped = false;
  for (int iteration = 0; iteration < options.max_iterations && !stopped;
       ++iteration) {
    const Eigen::Map<const Eigen::VectorXd> g(gradient.data(), n);
    summary->gradient_max_norm = g.lpNorm<Eigen::Infinity>();
    if (summary->gradient_max_norm <= options.gradient_tolerance) {
      why << "gradient " << summary->gradient_max_norm << " <= tolerance";
      break;
    }
    const auto base = space.Save();
    const std::vector<double> base_residuals = residuals;
    const std::vector<double> base_gradient = gradient;
    const double base_cost = cost;

    SparseMatrix hessian;
    Eigen::VectorXd diagonal;  // D = diag(J^T J), clamped below
    if (!AssembleHessian(problem,
                         space,
                         evaluate,
                         colouring,
                         residuals,
                         jacobian,
                         options.relative_step,
                         &hessian,
                         &diagonal,
                         &summary->jacobian_evaluations)) {
      why << "the problem could not be evaluated at a perturbed point";
      break;
    }
    for (int j = 0; j < n; ++j) {
      diagonal[j] = std::clamp(diagonal[j], 1e-6, 1e32);
    }

    // Damped steps until one reduces the cost.
    bool accepted = false;
    Eigen::SimplicialLLT<SparseMatrix> cholesky;
    bool analysed = false;
    for (int trial = 0; trial < options.max_damping_trials; ++trial) {
      SparseMatrix damped = hessian;
      for (int j = 0; j < n; ++j) damped.coeffRef(j, j) += nu * diagonal[j];
      if (!analysed) {
        cholesky.analyzePattern(damped);
        analysed = true;
      }
      cholesky.factorize(damped);
      if (cholesky.info() != Eigen::Success) {
        nu *= 10.0;
        continue;
      }
      const Eigen::VectorXd d = cholesky.solve(-g);
      const double predicted = -(g.dot(d) + 0.5 * d.dot(hessian * d));
      if (!(predicted > 0.0)) {
        nu *= 10.0;
        continue;
      }
      space.Move(base, d);
      double trial_cost = 0.0;
      if (!problem->Evaluate(
              evaluate, &trial_cost, nullptr, nullptr, nullptr) ||
          !std::isfinite(trial_cost)) {
        nu *= 10.0;
        continue;
      }
      const double rho = (base_cost - trial_cost) / predicted;
      if (rho > 1e-3) {
        nu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = std::max(nu, 1e-16);
        if (!evaluate_all()) {
          space.Restore(base);
          residuals = base_residuals;
          gradient = base_gradient;
          cost = base_cost;
          why << "the problem could not be evaluated at an accepted step";
          stopped = true;
          break;
        }
        accepted = true;
        ++summary->iterations;
        if (base_cost - cost <= options.function_tolerance * base_cost) {
          why << "cost change " << (base_cost - cost) / base_cost
              << " (relative) <= tolerance";
          stopped = true;
        }
        break;
      }
      nu *= 4.0;
    }
    if (!accepted && !stopped) {
      // The trials evaluated only the cost: the residuals, gradient and
      // Jacobian still belong to `base`.
      space.Restore(base);
      why << "no damping of " << options.max_damping_trials
          << " trials reduced the cost";
      break;
    }
  }
  const Eigen::Map<const Eigen::VectorXd> g(gradient.data(), n);
  summary->gradient_max_norm = g.lpNorm<Eigen::Infinity>();
  summary->final_cost = cost;
  summary->final_damping = nu;
  summary->message =
      why.str().empty() ? "maximum number of iterations" : why.str();
  return true;
}

}  // namespace ceres_gait
