// KktSystem (ceres_gait/solvers/kkt_system.h): the ordering, the assembly
// into a fixed pattern and the LDL^T factorisation of the KKT matrix.
#include "ceres_gait/solvers/kkt_system.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "Eigen/OrderingMethods"

namespace ceres_gait {
namespace {

// A primal column is dense when it is in more than max(kDenseColumnMinRows,
// kDenseColumnRatio * the average) Jacobian rows.
constexpr double kDenseColumnMinRows = 50.0;
constexpr double kDenseColumnRatio = 10.0;
// Iterative refinement stops below kRefinementTolerance |rhs|_inf, or when a
// step reduced the residual by less than 1 / kRefinementStall.
constexpr double kRefinementTolerance = 1e-12;
constexpr double kRefinementStall = 0.5;

}  // namespace

void KktSystem::ComputeOrdering(const std::vector<int>& hessian_rows,
                                const std::vector<int>& hessian_columns,
                                const std::vector<int>& jacobian_rows,
                                const std::vector<int>& jacobian_columns) {
  const int np = num_primal_;
  std::vector<std::vector<int>> columns_of_row(num_dual_);
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    columns_of_row[jacobian_rows[e]].push_back(jacobian_columns[e]);
  }
  for (std::vector<int>& columns : columns_of_row) {
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
  }
  // Private columns: in one Jacobian row and without an off-diagonal
  // Hessian entry (a slack). Such a row (its private columns first) is
  // eliminated first.
  std::vector<int> rows_of_column(np, 0);
  for (const std::vector<int>& columns : columns_of_row) {
    for (int j : columns) ++rows_of_column[j];
  }
  std::vector<bool> coupled(np, false);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    if (hessian_rows[e] != hessian_columns[e]) {
      coupled[hessian_rows[e]] = coupled[hessian_columns[e]] = true;
    }
  }
  const auto is_private = [&](int j) {
    return rows_of_column[j] == 1 && !coupled[j];
  };
  std::vector<bool> private_row(num_dual_, false);
  for (int i = 0; i < num_dual_; ++i) {
    for (int j : columns_of_row[i]) {
      if (is_private(j)) private_row[i] = true;
    }
  }
  // The primal graph: W's pattern, the diagonal and every pair of columns
  // that share a Jacobian row, private columns left out.
  std::vector<Eigen::Triplet<double, int>> edges;
  for (int j = 0; j < np; ++j) edges.emplace_back(j, j, 1.0);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    edges.emplace_back(hessian_rows[e], hessian_columns[e], 1.0);
    edges.emplace_back(hessian_columns[e], hessian_rows[e], 1.0);
  }
  for (const std::vector<int>& columns : columns_of_row) {
    for (int a : columns) {
      if (is_private(a)) continue;
      for (int b : columns) {
        if (!is_private(b)) edges.emplace_back(a, b, 1.0);
      }
    }
  }
  Matrix graph(np, np);
  graph.setFromTriplets(edges.begin(), edges.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(graph, order);
  // order.indices()[k]: the primal index eliminated k-th. Each dual row
  // follows the last of its sparse columns (a row without columns comes
  // first); dense columns (a free time step in every dynamics row) are left
  // out, or every row would wait for them at the end and fill in.
  std::vector<int> rank(np);
  for (int k = 0; k < np; ++k) rank[order.indices()[k]] = k;
  const double average =
      static_cast<double>(jacobian_rows.size()) / std::max(1, np);
  const auto dense = [&](int j) {
    return rows_of_column[j] >
           std::max(kDenseColumnMinRows, kDenseColumnRatio * average);
  };
  std::vector<std::vector<int>> rows_after(np);
  position_.assign(np + num_dual_, -1);
  int next = 0;
  for (int i = 0; i < num_dual_; ++i) {
    if (!private_row[i]) continue;
    for (int j : columns_of_row[i]) {
      if (is_private(j)) position_[j] = next++;
    }
    position_[np + i] = next++;
  }
  for (int i = 0; i < num_dual_; ++i) {
    if (private_row[i]) continue;
    if (columns_of_row[i].empty()) {
      position_[np + i] = next++;
      continue;
    }
    int last = -1;
    for (int j : columns_of_row[i]) {
      if (!dense(j) && (last < 0 || rank[j] > rank[last])) last = j;
    }
    if (last < 0) {
      last = columns_of_row[i][0];
      for (int j : columns_of_row[i]) {
        if (rank[j] > rank[last]) last = j;
      }
    }
    rows_after[last].push_back(i);
  }
  for (int k = 0; k < np; ++k) {
    const int j = order.indices()[k];
    if (position_[j] >= 0) continue;  // private, placed already
    position_[j] = next++;
    for (int i : rows_after[j]) position_[np + i] = next++;
  }
}

// AMD on the whole pattern of K (for a quasi-definite K any ordering
// factorises).
void KktSystem::ComputeAmdOrdering(const std::vector<int>& hessian_rows,
                                   const std::vector<int>& hessian_columns,
                                   const std::vector<int>& jacobian_rows,
                                   const std::vector<int>& jacobian_columns) {
  const int size = num_primal_ + num_dual_;
  std::vector<Eigen::Triplet<double, int>> edges;
  for (int k = 0; k < size; ++k) edges.emplace_back(k, k, 1.0);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    edges.emplace_back(hessian_rows[e], hessian_columns[e], 1.0);
    edges.emplace_back(hessian_columns[e], hessian_rows[e], 1.0);
  }
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    edges.emplace_back(
        num_primal_ + jacobian_rows[e], jacobian_columns[e], 1.0);
    edges.emplace_back(
        jacobian_columns[e], num_primal_ + jacobian_rows[e], 1.0);
  }
  Matrix graph(size, size);
  graph.setFromTriplets(edges.begin(), edges.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(graph, order);
  position_.assign(size, -1);
  for (int k = 0; k < size; ++k) position_[order.indices()[k]] = k;
}

int KktSystem::ValueIndex(int a, int b) const {
  const int row = std::max(position_[a], position_[b]);
  const int column = std::min(position_[a], position_[b]);
  const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[column];
  const int* end =
      matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[column + 1];
  return static_cast<int>(std::lower_bound(begin, end, row) -
                          matrix_.innerIndexPtr());
}

void KktSystem::Analyze(int num_primal,
                        int num_dual,
                        const std::vector<int>& hessian_rows,
                        const std::vector<int>& hessian_columns,
                        const std::vector<int>& jacobian_rows,
                        const std::vector<int>& jacobian_columns,
                        KktOrdering ordering) {
  num_primal_ = num_primal;
  num_dual_ = num_dual;
  if (ordering == KktOrdering::kPrimalFirst) {
    ComputeOrdering(
        hessian_rows, hessian_columns, jacobian_rows, jacobian_columns);
  } else {
    ComputeAmdOrdering(
        hessian_rows, hessian_columns, jacobian_rows, jacobian_columns);
  }
  const int size = num_primal + num_dual;
  std::vector<Eigen::Triplet<double, int>> entries;
  const auto add = [this, &entries](int a, int b) {
    entries.emplace_back(std::max(position_[a], position_[b]),
                         std::min(position_[a], position_[b]),
                         0.0);
  };
  for (int k = 0; k < size; ++k) add(k, k);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    add(hessian_rows[e], hessian_columns[e]);
  }
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    add(num_primal + jacobian_rows[e], jacobian_columns[e]);
  }
  matrix_.resize(size, size);
  matrix_.setFromTriplets(entries.begin(), entries.end());
  matrix_.makeCompressed();
  diagonal_index_.resize(size);
  for (int k = 0; k < size; ++k) diagonal_index_[k] = ValueIndex(k, k);
  hessian_index_.resize(hessian_rows.size());
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    hessian_index_[e] = ValueIndex(hessian_rows[e], hessian_columns[e]);
  }
  jacobian_index_.resize(jacobian_rows.size());
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    jacobian_index_[e] =
        ValueIndex(num_primal + jacobian_rows[e], jacobian_columns[e]);
  }
  factorization_.analyzePattern(matrix_);
}

bool KktSystem::Factorize(const double* hessian_values,
                          const double* jacobian_values,
                          const double* primal_diagonal,
                          double delta_w,
                          double delta_c) {
  double* values = matrix_.valuePtr();
  std::fill(values, values + matrix_.nonZeros(), 0.0);
  if (hessian_values != nullptr) {
    for (size_t e = 0; e < hessian_index_.size(); ++e) {
      values[hessian_index_[e]] += hessian_values[e];
    }
  }
  for (size_t e = 0; e < jacobian_index_.size(); ++e) {
    values[jacobian_index_[e]] += jacobian_values[e];
  }
  for (int k = 0; k < num_primal_; ++k) {
    values[diagonal_index_[k]] += primal_diagonal[k] + delta_w;
  }
  for (int i = 0; i < num_dual_; ++i) {
    values[diagonal_index_[num_primal_ + i]] -= delta_c;
  }
  factorization_.factorize(matrix_);
  num_positive_ = num_negative_ = 0;
  if (factorization_.info() != Eigen::Success) return false;
  // Read only after a factorisation that succeeded (Eigen asserts it).
  factor_nonzeros_ =
      static_cast<int>(factorization_.matrixL().nestedExpression().nonZeros());
  const Eigen::VectorXd& d = factorization_.vectorD();
  min_abs_pivot_ = d.size() > 0 ? std::abs(d[0]) : 0.0;
  max_abs_pivot_ = 0.0;
  for (int k = 0; k < d.size(); ++k) {
    if (!std::isfinite(d[k])) return false;
    min_abs_pivot_ = std::min(min_abs_pivot_, std::abs(d[k]));
    max_abs_pivot_ = std::max(max_abs_pivot_, std::abs(d[k]));
    if (d[k] > 0) {
      ++num_positive_;
    } else {
      ++num_negative_;
    }
  }
  return true;
}

void KktSystem::Solve(const Eigen::VectorXd& rhs,
                      Eigen::VectorXd* solution,
                      int refinement_steps,
                      double remove_delta_w,
                      double remove_delta_c) const {
  const int size = num_primal_ + num_dual_;
  Eigen::VectorXd permuted(size), shift(size);
  for (int k = 0; k < size; ++k) {
    permuted[position_[k]] = rhs[k];
    shift[position_[k]] = k < num_primal_ ? remove_delta_w : -remove_delta_c;
  }
  Eigen::VectorXd u = factorization_.solve(permuted);
  const double tolerance =
      kRefinementTolerance * std::max(1.0, permuted.lpNorm<Eigen::Infinity>());
  double last = std::numeric_limits<double>::infinity();
  for (int step = 0; step < refinement_steps; ++step) {
    // The residual of the system without the removed regularisation.
    const Eigen::VectorXd residual =
        permuted - matrix_.selfadjointView<Eigen::Lower>() * u +
        shift.cwiseProduct(u);
    const double norm = residual.lpNorm<Eigen::Infinity>();
    if (norm <= tolerance || norm > kRefinementStall * last) break;
    last = norm;
    u += factorization_.solve(residual);
  }
  solution->resize(size);
  for (int k = 0; k < size; ++k) (*solution)[k] = u[position_[k]];
}

}  // namespace ceres_gait
