// SupernodalLdlt (ceres_gait/numerics/supernodal_ldlt.h): the symbolic
// analysis (elimination tree, postorder, rows of L, supernodes) and the
// dense-panel factorisation and solve.
#include "ceres_gait/numerics/supernodal_ldlt.h"

#include <algorithm>
#include <cmath>

namespace ceres_gait {
namespace {

// The elimination tree of the matrix whose row k has the columns
// row_columns[k] (< k) left of its diagonal (Liu's algorithm with path
// compression): parent[j], -1 for a root.
std::vector<int> EliminationTree(
    const std::vector<std::vector<int>>& row_columns) {
  const int n = static_cast<int>(row_columns.size());
  std::vector<int> parent(n, -1), ancestor(n, -1);
  for (int k = 0; k < n; ++k) {
    for (int i : row_columns[k]) {
      int r = i;
      while (ancestor[r] != -1 && ancestor[r] != k) {
        const int next = ancestor[r];
        ancestor[r] = k;
        r = next;
      }
      if (ancestor[r] == -1) {
        ancestor[r] = k;
        parent[r] = k;
      }
    }
  }
  return parent;
}

// The nodes of the forest in postorder (children in increasing order, each
// subtree contiguous, every node right after its last child's subtree).
std::vector<int> Postorder(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(n, -1), next(n, -1);
  // Children lists in increasing order: push in decreasing order.
  for (int j = n - 1; j >= 0; --j) {
    if (parent[j] < 0) continue;
    next[j] = head[parent[j]];
    head[parent[j]] = j;
  }
  std::vector<int> order, stack;
  order.reserve(n);
  for (int root = 0; root < n; ++root) {
    if (parent[root] >= 0) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int top = stack.back();
      const int child = head[top];
      if (child < 0) {
        order.push_back(top);
        stack.pop_back();
      } else {
        head[top] = next[child];  // the next child on the next visit
        stack.push_back(child);
      }
    }
  }
  return order;
}

}  // namespace

void SupernodalLdlt::Analyze(const Matrix& lower) {
  size_ = static_cast<int>(lower.cols());
  const int n = size_;
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  std::vector<std::vector<int>> row_columns(n);
  for (int j = 0; j < n; ++j) {
    for (int e = outer[j]; e < outer[j + 1]; ++e) {
      if (inner[e] > j) row_columns[inner[e]].push_back(j);
    }
  }
  const std::vector<int> parent = EliminationTree(row_columns);
  const std::vector<int> order = Postorder(parent);
  new_index_.assign(n, -1);
  for (int k = 0; k < n; ++k) new_index_[order[k]] = k;
  std::vector<int> new_parent(n, -1);
  for (int j = 0; j < n; ++j) {
    if (parent[j] >= 0) new_parent[new_index_[j]] = new_index_[parent[j]];
  }
  std::vector<std::vector<int>> new_row_columns(n);
  for (int j = 0; j < n; ++j) {
    for (int i : row_columns[j]) {
      const int a = new_index_[i], b = new_index_[j];
      new_row_columns[std::max(a, b)].push_back(std::min(a, b));
    }
  }
  ComputeRowsOfL(new_parent, new_row_columns);
  FormSupernodes(new_parent);
  MapEntries(lower);
  values_.assign(value_begin_.back(), 0.0);
  // Workspace for the widest panel and the tallest update (Factorize
  // allocates nothing).
  int max_width = 0, max_below = 0;
  for (int s = 0; s + 1 < static_cast<int>(first_.size()); ++s) {
    const int width = first_[s + 1] - first_[s];
    max_width = std::max(max_width, width);
    max_below = std::max(max_below, row_begin_[s + 1] - row_begin_[s] - width);
  }
  scaled_row_.resize(max_width);
  scaled_.resize(static_cast<size_t>(max_below) * max_width);
  update_.resize(static_cast<size_t>(max_below) * max_below);
  relative_.resize(max_below);
  postorder_pivots_.resize(n);
  pivots_.resize(n);
}

// Row k of L has an entry in column r for every r on the tree paths from the
// columns of A's row k up to k (its row subtree); visiting rows in order
// leaves each column's rows sorted.
void SupernodalLdlt::ComputeRowsOfL(
    const std::vector<int>& parent,
    const std::vector<std::vector<int>>& row_columns) {
  const int n = size_;
  column_rows_.assign(n, {});
  std::vector<int> mark(n, -1);
  factor_nonzeros_ = 0;
  for (int k = 0; k < n; ++k) {
    mark[k] = k;
    for (int c : row_columns[k]) {
      for (int r = c; mark[r] != k; r = parent[r]) {
        column_rows_[r].push_back(k);
        mark[r] = k;
        ++factor_nonzeros_;
      }
    }
  }
}

// Chains j, j + 1 with parent(j) = j + 1 merged into panels (relaxed, see
// the header). A chain's rows below its last column contain those of every
// column before it (struct(L_j) \ {j + 1} is in struct(L_{j+1})), so a
// panel's rows are its columns and then the rows of its last column.
void SupernodalLdlt::FormSupernodes(const std::vector<int>& parent) {
  const int n = size_;
  first_.assign(1, 0);
  long true_entries = n > 0 ? static_cast<long>(column_rows_[0].size()) + 1 : 0;
  for (int j = 0; j + 1 < n; ++j) {
    const long width = j + 2 - first_.back();
    const long below = static_cast<long>(column_rows_[j + 1].size());
    const long stored = width * (width + 1) / 2 + width * below;
    const long merged_true = true_entries + below + 1;
    const bool merge =
        parent[j] == j + 1 &&
        (width <= options_.small_width ||
         stored - merged_true <= options_.max_zero_fraction * stored);
    if (merge) {
      true_entries = merged_true;
    } else {
      first_.push_back(j + 1);
      true_entries = below + 1;
    }
  }
  first_.push_back(n);
  const int num = static_cast<int>(first_.size()) - 1;
  row_begin_.assign(1, 0);
  value_begin_.assign(1, 0);
  rows_.clear();
  supernode_of_.assign(n, -1);
  for (int s = 0; s < num; ++s) {
    for (int j = first_[s]; j < first_[s + 1]; ++j) {
      rows_.push_back(j);
      supernode_of_[j] = s;
    }
    const std::vector<int>& below = column_rows_[first_[s + 1] - 1];
    rows_.insert(rows_.end(), below.begin(), below.end());
    row_begin_.push_back(static_cast<int>(rows_.size()));
    const long height = row_begin_[s + 1] - row_begin_[s];
    value_begin_.push_back(value_begin_[s] +
                           height * (first_[s + 1] - first_[s]));
  }
  column_rows_.clear();
  column_rows_.shrink_to_fit();
}

void SupernodalLdlt::MapEntries(const Matrix& lower) {
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  entry_target_.assign(outer[size_], -1);
  for (int j = 0; j < size_; ++j) {
    for (int e = outer[j]; e < outer[j + 1]; ++e) {
      const int a = new_index_[inner[e]], b = new_index_[j];
      const int row = std::max(a, b), column = std::min(a, b);
      const int s = supernode_of_[column];
      const int* begin = rows_.data() + row_begin_[s];
      const int* end = rows_.data() + row_begin_[s + 1];
      const long position = std::lower_bound(begin, end, row) - begin;
      const long height = end - begin;
      entry_target_[e] =
          value_begin_[s] + (column - first_[s]) * height + position;
    }
  }
}

bool SupernodalLdlt::Factorize(const Matrix& lower) {
  std::fill(values_.begin(), values_.end(), 0.0);
  const double* a = lower.valuePtr();
  for (size_t e = 0; e < entry_target_.size(); ++e) {
    values_[entry_target_[e]] += a[e];
  }
  for (int s = 0; s + 1 < static_cast<int>(first_.size()); ++s) {
    if (!FactorPanel(s)) return false;
    UpdateAncestors(s);
  }
  for (int k = 0; k < size_; ++k) pivots_[k] = postorder_pivots_[new_index_[k]];
  return true;
}

// The panel [A11; A21] (updated by its descendants) becomes [L11; L21]:
// A11 = L11 D L11^T column by column, then L21 = A21 L11^{-T} D^{-1}. False
// at a pivot that is zero or not finite.
bool SupernodalLdlt::FactorPanel(int s) {
  const int width = first_[s + 1] - first_[s];
  const int height = row_begin_[s + 1] - row_begin_[s];
  Eigen::Map<Eigen::MatrixXd> panel(
      values_.data() + value_begin_[s], height, width);
  // Left-looking within the top block: column k gets the updates of the
  // columns before it, L(k:, k) -= L(k:, :k) D(:k) L(k, :k)^T, then its
  // pivot d_k and its scaling (only the lower triangle is read or written).
  Eigen::Map<Eigen::VectorXd> scaled_row(scaled_row_.data(), width);
  for (int k = 0; k < width; ++k) {
    auto column = panel.col(k).segment(k, width - k);
    if (k > 0) {
      scaled_row.head(k) = panel.row(k).head(k).transpose().cwiseProduct(
          postorder_pivots_.segment(first_[s], k));
      column.noalias() -= panel.block(k, 0, width - k, k) * scaled_row.head(k);
    }
    const double d = column[0];
    postorder_pivots_[first_[s] + k] = d;
    if (!std::isfinite(d) || d == 0.0) return false;
    column.tail(width - k - 1) /= d;
  }
  const int below = height - width;
  if (below == 0) return true;
  auto l21 = panel.bottomRows(below);
  const auto l11 = panel.topRows(width).triangularView<Eigen::UnitLower>();
  l11.transpose().solveInPlace<Eigen::OnTheRight>(l21);
  l21 = l21 *
        postorder_pivots_.segment(first_[s], width).cwiseInverse().asDiagonal();
  return true;
}

// U = L21 D L21^T (lower triangle) subtracted from the ancestors' panels:
// U's columns that fall in one ancestor t are scattered with one map of
// their rows into t's rows.
void SupernodalLdlt::UpdateAncestors(int s) {
  const int width = first_[s + 1] - first_[s];
  const int height = row_begin_[s + 1] - row_begin_[s];
  const int below = height - width;
  if (below == 0) return;
  Eigen::Map<const Eigen::MatrixXd> panel(
      values_.data() + value_begin_[s], height, width);
  const auto l21 = panel.bottomRows(below);
  Eigen::Map<Eigen::MatrixXd> scaled(scaled_.data(), below, width);
  scaled = l21 * postorder_pivots_.segment(first_[s], width).asDiagonal();
  Eigen::Map<Eigen::MatrixXd> update(update_.data(), below, below);
  update.triangularView<Eigen::Lower>() = l21 * scaled.transpose();
  const int* rows = rows_.data() + row_begin_[s] + width;
  int* relative = relative_.data();
  for (int c = 0; c < below;) {
    const int t = supernode_of_[rows[c]];
    int end = c;
    while (end < below && rows[end] < first_[t + 1]) ++end;
    const int* target_rows = rows_.data() + row_begin_[t];
    const long target_height = row_begin_[t + 1] - row_begin_[t];
    for (int q = c, p = 0; q < below; ++q) {
      while (target_rows[p] != rows[q]) ++p;
      relative[q - c] = p;
    }
    for (int column = c; column < end; ++column) {
      double* target = values_.data() + value_begin_[t] +
                       (rows[column] - first_[t]) * target_height;
      for (int q = column; q < below; ++q) {
        target[relative[q - c]] -= update(q, column);
      }
    }
    c = end;
  }
}

Eigen::VectorXd SupernodalLdlt::Solve(const Eigen::VectorXd& b) const {
  const int num = static_cast<int>(first_.size()) - 1;
  Eigen::VectorXd y(size_), gathered;
  for (int k = 0; k < size_; ++k) y[new_index_[k]] = b[k];
  for (int s = 0; s < num; ++s) {
    const int width = first_[s + 1] - first_[s];
    const int height = row_begin_[s + 1] - row_begin_[s];
    Eigen::Map<const Eigen::MatrixXd> panel(
        values_.data() + value_begin_[s], height, width);
    auto ys = y.segment(first_[s], width);
    panel.topRows(width).triangularView<Eigen::UnitLower>().solveInPlace(ys);
    const int below = height - width;
    if (below == 0) continue;
    gathered.noalias() = panel.bottomRows(below) * ys;
    const int* rows = rows_.data() + row_begin_[s] + width;
    for (int q = 0; q < below; ++q) y[rows[q]] -= gathered[q];
  }
  y = y.cwiseQuotient(postorder_pivots_);
  for (int s = num - 1; s >= 0; --s) {
    const int width = first_[s + 1] - first_[s];
    const int height = row_begin_[s + 1] - row_begin_[s];
    Eigen::Map<const Eigen::MatrixXd> panel(
        values_.data() + value_begin_[s], height, width);
    auto ys = y.segment(first_[s], width);
    const int below = height - width;
    if (below > 0) {
      const int* rows = rows_.data() + row_begin_[s] + width;
      gathered.resize(below);
      for (int q = 0; q < below; ++q) gathered[q] = y[rows[q]];
      ys.noalias() -= panel.bottomRows(below).transpose() * gathered;
    }
    const auto l11 = panel.topRows(width).triangularView<Eigen::UnitLower>();
    l11.transpose().solveInPlace(ys);
  }
  Eigen::VectorXd x(size_);
  for (int k = 0; k < size_; ++k) x[k] = y[new_index_[k]];
  return x;
}

}  // namespace ceres_gait
