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

// The graph edges every ordering starts from: the diagonal of `size` nodes
// and W's pattern, both ways.
std::vector<Eigen::Triplet<double, int>> DiagonalAndHessianEdges(
    int size,
    const std::vector<int>& hessian_rows,
    const std::vector<int>& hessian_columns) {
  std::vector<Eigen::Triplet<double, int>> edges;
  for (int k = 0; k < size; ++k) edges.emplace_back(k, k, 1.0);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    edges.emplace_back(hessian_rows[e], hessian_columns[e], 1.0);
    edges.emplace_back(hessian_columns[e], hessian_rows[e], 1.0);
  }
  return edges;
}

// AMD on the graph of `size` nodes with these edges: order.indices()[k] is
// the node eliminated k-th.
Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> AmdOrder(
    int size, const std::vector<Eigen::Triplet<double, int>>& edges) {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> graph(size, size);
  graph.setFromTriplets(edges.begin(), edges.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(graph, order);
  return order;
}

// The last of a row's sparse columns in `rank` (the last of all its columns
// when every one is dense).
int LastColumn(const std::vector<int>& columns,
               const std::vector<bool>& dense_column,
               const std::vector<int>& rank) {
  int last = -1;
  for (int j : columns) {
    if (!dense_column[j] && (last < 0 || rank[j] > rank[last])) last = j;
  }
  if (last >= 0) return last;
  for (int j : columns) {
    if (last < 0 || rank[j] > rank[last]) last = j;
  }
  return last;
}

}  // namespace

// The pattern facts both constrained orderings need: each row's columns,
// each column's row count, which columns are private (in one row alone and
// without an off-diagonal Hessian entry: a slack) and dense (in more than
// max(kDenseColumnMinRows, kDenseColumnRatio x the average) rows: a free
// time step), and which rows have a private column.
struct KktSystem::Pattern {
  std::vector<std::vector<int>> columns_of_row;
  std::vector<int> rows_of_column;
  std::vector<bool> private_column, dense_column, private_row;
};

KktSystem::Pattern KktSystem::AnalyzePattern(
    const std::vector<int>& hessian_rows,
    const std::vector<int>& hessian_columns,
    const std::vector<int>& jacobian_rows,
    const std::vector<int>& jacobian_columns) const {
  const int np = num_primal_;
  Pattern pattern;
  pattern.columns_of_row.resize(num_dual_);
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    pattern.columns_of_row[jacobian_rows[e]].push_back(jacobian_columns[e]);
  }
  for (std::vector<int>& columns : pattern.columns_of_row) {
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
  }
  pattern.rows_of_column.assign(np, 0);
  for (const std::vector<int>& columns : pattern.columns_of_row) {
    for (int j : columns) ++pattern.rows_of_column[j];
  }
  std::vector<bool> coupled(np, false);
  for (size_t e = 0; e < hessian_rows.size(); ++e) {
    if (hessian_rows[e] != hessian_columns[e]) {
      coupled[hessian_rows[e]] = coupled[hessian_columns[e]] = true;
    }
  }
  const double average =
      static_cast<double>(jacobian_rows.size()) / std::max(1, np);
  const double dense_rows =
      std::max(kDenseColumnMinRows, kDenseColumnRatio * average);
  pattern.private_column.resize(np);
  pattern.dense_column.resize(np);
  for (int j = 0; j < np; ++j) {
    pattern.private_column[j] = pattern.rows_of_column[j] == 1 && !coupled[j];
    pattern.dense_column[j] = pattern.rows_of_column[j] > dense_rows;
  }
  pattern.private_row.assign(num_dual_, false);
  for (int i = 0; i < num_dual_; ++i) {
    for (int j : pattern.columns_of_row[i]) {
      if (pattern.private_column[j]) pattern.private_row[i] = true;
    }
  }
  return pattern;
}

// Every row with a private column first: its private columns, then the row.
int KktSystem::PlacePrivateRows(const Pattern& pattern) {
  const int np = num_primal_;
  position_.assign(np + num_dual_, -1);
  int next = 0;
  for (int i = 0; i < num_dual_; ++i) {
    if (!pattern.private_row[i]) continue;
    for (int j : pattern.columns_of_row[i]) {
      if (pattern.private_column[j]) position_[j] = next++;
    }
    position_[np + i] = next++;
  }
  return next;
}

// Places the primal columns in `order` (AMD's: order.indices()[k] is the
// column eliminated k-th; private ones, placed already, skipped), each
// followed by its matched row (pair_row, -1: none) and then by the unmatched
// rows whose last sparse column it is; from position `next` on.
void KktSystem::PlaceColumnsAndRows(const Pattern& pattern,
                                    const Permutation& order,
                                    const std::vector<int>& pair_row,
                                    int next) {
  const int np = num_primal_;
  std::vector<int> rank(np);
  for (int k = 0; k < np; ++k) rank[order.indices()[k]] = k;
  std::vector<std::vector<int>> rows_after(np);
  std::vector<bool> paired(num_dual_, false);
  for (int j = 0; j < np; ++j) {
    if (pair_row[j] >= 0) paired[pair_row[j]] = true;
  }
  for (int i = 0; i < num_dual_; ++i) {
    if (pattern.private_row[i] || paired[i]) continue;
    if (pattern.columns_of_row[i].empty()) {
      position_[np + i] = next++;
      continue;
    }
    rows_after[LastColumn(
                   pattern.columns_of_row[i], pattern.dense_column, rank)]
        .push_back(i);
  }
  for (int k = 0; k < np; ++k) {
    const int j = order.indices()[k];
    if (position_[j] >= 0) continue;  // private, placed already
    position_[j] = next++;
    if (pair_row[j] >= 0) position_[np + pair_row[j]] = next++;
    for (int i : rows_after[j]) position_[np + i] = next++;
  }
}

void KktSystem::ComputePrimalFirstOrdering(
    const Pattern& pattern,
    const std::vector<int>& hessian_rows,
    const std::vector<int>& hessian_columns) {
  const int np = num_primal_;
  // The primal graph: W's pattern, the diagonal and every pair of columns
  // that share a Jacobian row (the pattern of J^T J, private columns left
  // out: one sparse product, not a pair list per row).
  std::vector<Eigen::Triplet<double, int>> jacobian_entries;
  for (size_t i = 0; i < pattern.columns_of_row.size(); ++i) {
    for (int j : pattern.columns_of_row[i]) {
      if (!pattern.private_column[j]) {
        jacobian_entries.emplace_back(static_cast<int>(i), j, 1.0);
      }
    }
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> jacobian(num_dual_, np);
  jacobian.setFromTriplets(jacobian_entries.begin(), jacobian_entries.end());
  const Eigen::SparseMatrix<double, Eigen::ColMajor, int> shared =
      jacobian.transpose() * jacobian;
  std::vector<Eigen::Triplet<double, int>> edges =
      DiagonalAndHessianEdges(np, hessian_rows, hessian_columns);
  for (int j = 0; j < shared.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double, Eigen::ColMajor, int>::InnerIterator it(
             shared, j);
         it;
         ++it) {
      edges.emplace_back(it.row(), j, 1.0);
    }
  }
  const Permutation order = AmdOrder(np, edges);
  const int next = PlacePrivateRows(pattern);
  PlaceColumnsAndRows(pattern, order, std::vector<int>(np, -1), next);
}

void KktSystem::ComputeMatchedPairOrdering(
    const Pattern& pattern,
    const std::vector<int>& hessian_rows,
    const std::vector<int>& hessian_columns,
    const std::vector<bool>& bounded_columns) {
  const int np = num_primal_;
  // The matching: rows of fewer columns choose first; each takes, of its
  // free, sparse, not private columns, a bounded one (a barrier term on its
  // pivot) before others, and then the one in the fewest rows (the first
  // such).
  std::vector<int> rows;
  for (int i = 0; i < num_dual_; ++i) {
    if (!pattern.private_row[i]) rows.push_back(i);
  }
  std::stable_sort(rows.begin(), rows.end(), [&](int a, int b) {
    return pattern.columns_of_row[a].size() < pattern.columns_of_row[b].size();
  });
  const auto bounded = [&](int j) {
    return j < static_cast<int>(bounded_columns.size()) && bounded_columns[j];
  };
  const auto preferred = [&](int a, int b) {
    if (bounded(a) != bounded(b)) return bounded(a);
    return pattern.rows_of_column[a] < pattern.rows_of_column[b];
  };
  std::vector<int> pair_row(np, -1);
  for (int i : rows) {
    int best = -1;
    for (int j : pattern.columns_of_row[i]) {
      if (pair_row[j] >= 0 || pattern.private_column[j] ||
          pattern.dense_column[j]) {
        continue;
      }
      if (best < 0 || preferred(j, best)) best = j;
    }
    if (best >= 0) pair_row[best] = i;
  }
  // The quotient graph: one node per primal column, a matched row merged
  // into its column's node; W's pattern and J's entries as edges (an
  // unmatched row's entries are left out: it follows its last column).
  std::vector<int> node_of_row(num_dual_, -1);
  for (int j = 0; j < np; ++j) {
    if (pair_row[j] >= 0) node_of_row[pair_row[j]] = j;
  }
  std::vector<Eigen::Triplet<double, int>> edges =
      DiagonalAndHessianEdges(np, hessian_rows, hessian_columns);
  for (int i = 0; i < num_dual_; ++i) {
    const int node = node_of_row[i];
    if (node < 0) continue;
    for (int j : pattern.columns_of_row[i]) {
      edges.emplace_back(node, j, 1.0);
      edges.emplace_back(j, node, 1.0);
    }
  }
  const Permutation order = AmdOrder(np, edges);
  const int next = PlacePrivateRows(pattern);
  PlaceColumnsAndRows(pattern, order, pair_row, next);
}

// AMD on the whole pattern of K (for a quasi-definite K any ordering
// factorises).
void KktSystem::ComputeAmdOrdering(const std::vector<int>& hessian_rows,
                                   const std::vector<int>& hessian_columns,
                                   const std::vector<int>& jacobian_rows,
                                   const std::vector<int>& jacobian_columns) {
  const int size = num_primal_ + num_dual_;
  std::vector<Eigen::Triplet<double, int>> edges =
      DiagonalAndHessianEdges(size, hessian_rows, hessian_columns);
  for (size_t e = 0; e < jacobian_rows.size(); ++e) {
    edges.emplace_back(
        num_primal_ + jacobian_rows[e], jacobian_columns[e], 1.0);
    edges.emplace_back(
        jacobian_columns[e], num_primal_ + jacobian_rows[e], 1.0);
  }
  const Permutation order = AmdOrder(size, edges);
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
                        KktOrdering ordering,
                        const std::vector<bool>& bounded_columns) {
  num_primal_ = num_primal;
  num_dual_ = num_dual;
  if (ordering == KktOrdering::kAmd) {
    ComputeAmdOrdering(
        hessian_rows, hessian_columns, jacobian_rows, jacobian_columns);
  } else {
    const Pattern pattern = AnalyzePattern(
        hessian_rows, hessian_columns, jacobian_rows, jacobian_columns);
    if (ordering == KktOrdering::kPrimalFirst) {
      ComputePrimalFirstOrdering(pattern, hessian_rows, hessian_columns);
    } else {
      ComputeMatchedPairOrdering(
          pattern, hessian_rows, hessian_columns, bounded_columns);
    }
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
  factorization_.Analyze(matrix_);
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
  num_positive_ = num_negative_ = 0;
  if (!factorization_.Factorize(matrix_)) return false;
  factor_nonzeros_ = factorization_.factor_nonzeros();
  const Eigen::VectorXd& d = factorization_.pivots();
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
  Eigen::VectorXd u = factorization_.Solve(permuted);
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
    u += factorization_.Solve(residual);
  }
  solution->resize(size);
  for (int k = 0; k < size; ++k) (*solution)[k] = u[position_[k]];
}

}  // namespace ceres_gait
