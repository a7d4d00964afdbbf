// SupernodalLdlt: the sparse factorisation A = P^T L diag(d) L^T P of a
// symmetric matrix, without pivoting, in dense blocks (supernodes), for the
// interior point's KKT matrix.
//
// A is given by its lower triangle (column-major, rows sorted, the diagonal
// present) in the elimination order the caller chose (its KKT ordering);
// the factorisation keeps that order up to a postorder P of its elimination
// tree, which changes neither the fill nor, in exact arithmetic, the pivots
// d: it only makes each chain of columns whose parent is the next column
// contiguous, so that the columns of L with (nearly) the same rows below
// them are stored as one dense panel (a supernode).
//
// Analyze (once per pattern): the elimination tree (Liu's algorithm), its
// postorder, the rows of every column of L (each row's subtree walk), and
// the supernodes: a chain j, j+1, ... with parent(j) = j + 1 is merged while
// the explicit zeros the dense panel stores stay at most
// Options::max_zero_fraction of it, or while the panel is at most
// Options::small_width columns wide (relaxed amalgamation).
//
// Factorize (per matrix): right-looking over the supernodes. For a panel
// [L11; L21] of width w: the dense L11 diag(d) L11^T of its top block
// (column by column, no pivoting), L21 in place, then the update
//   U = L21 diag(d) L21^T
// (one dense product) subtracted from the panels of the ancestors that hold
// its rows and columns. The pivots d are what Eigen::SimplicialLDLT, the
// scalar up-looking factorisation this replaces, gives in the same order
// (the test compares them); the dense kernels are what makes it faster.
//
// Solve: L y = P b forward by panels, y /= d, L^T x = y backward.
#ifndef CERES_GAIT_NUMERICS_SUPERNODAL_LDLT_H_
#define CERES_GAIT_NUMERICS_SUPERNODAL_LDLT_H_

#include <vector>

#include "Eigen/Core"
#include "Eigen/SparseCore"

namespace ceres_gait {

class SupernodalLdlt {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  struct Options {
    // A chain is merged into one panel while the panel's explicit zeros
    // stay at most this fraction of its stored entries (default 0.2) ...
    double max_zero_fraction = 0.2;
    // ... or while it is at most this many columns wide (default 4).
    int small_width = 4;
  };

  SupernodalLdlt() = default;
  explicit SupernodalLdlt(const Options& options) : options_(options) {}

  // The pattern of A's lower triangle (n x n, compressed, every diagonal
  // entry present); A's values are not read.
  void Analyze(const Matrix& lower);
  // Factorises A (the pattern of Analyze). False when a pivot is zero or not
  // finite.
  bool Factorize(const Matrix& lower);
  // The pivots d, indexed as A's columns.
  const Eigen::VectorXd& pivots() const { return pivots_; }
  // x = A^{-1} b with the last factorisation.
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;

  // Nonzeros of L below its diagonal (as Eigen's simplicial L counts them),
  // and the entries the dense panels store (explicit zeros included).
  int factor_nonzeros() const { return factor_nonzeros_; }
  int stored_entries() const { return static_cast<int>(values_.size()); }
  int num_supernodes() const { return static_cast<int>(first_.size()) - 1; }

 private:
  void ComputeRowsOfL(const std::vector<int>& parent,
                      const std::vector<std::vector<int>>& row_columns);
  void FormSupernodes(const std::vector<int>& parent);
  void MapEntries(const Matrix& lower);
  bool FactorPanel(int s);
  void UpdateAncestors(int s);

  Options options_;
  int size_ = 0;
  // new_index_[k]: where A's column k is in the postorder.
  std::vector<int> new_index_;
  // column_rows_[j]: the rows of L's column j below the diagonal (postorder
  // indices, sorted); freed after FormSupernodes.
  std::vector<std::vector<int>> column_rows_;
  // Supernode s: columns first_[s] .. first_[s + 1] - 1; its panel's rows
  // (its columns, then the rows below them) rows_[row_begin_[s] ..
  // row_begin_[s + 1]); its panel (column-major, height = its row count)
  // at values_[value_begin_[s]].
  std::vector<int> first_, row_begin_, rows_, supernode_of_;
  std::vector<long> value_begin_;
  // Where each of A's stored entries goes in values_.
  std::vector<long> entry_target_;
  std::vector<double> values_;
  Eigen::VectorXd pivots_, postorder_pivots_;
  // Factorize's workspace, sized by Analyze for the widest panel and the
  // tallest update: a row of L times D, L21 D, the update U, and U's rows
  // in its target panel.
  std::vector<double> scaled_row_, scaled_, update_;
  std::vector<int> relative_;
  int factor_nonzeros_ = 0;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_NUMERICS_SUPERNODAL_LDLT_H_
