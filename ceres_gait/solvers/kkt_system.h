// KktSystem: the regularised primal-dual (KKT) matrix of an interior-point
// step on a fixed sparsity pattern, its sparse LDL^T factorisation and its
// inertia:
//
//       [ W + D + delta_w I        J^T     ]   n_p primal rows
//   K = [                                  ]
//       [        J            -delta_c I   ]   n_d dual rows
//
// W: the Hessian of the Lagrangian (lower triangle, primal indices), D a
// diagonal (the barrier's Sigma), J the constraint Jacobian (dual row, primal
// column). The step is the solution of K u = r.
//
// Orderings (computed once, in Analyze). kAmd: AMD (Eigen's approximate
// minimum degree) on the whole pattern of K; it factorises a quasi-definite
// K (delta_c > 0 and W + D + delta_w I positive definite) in any order, but
// a dual row eliminated before its columns has the pivot -delta_c, and the
// growth (1 / delta_c) costs accuracy. kPrimalFirst (the default of the
// interior point): first every row that has a private column (one in that
// row alone, without off-diagonal Hessian entries: an inequality's slack s
// with the diagonal Sigma_s > 0), its private columns then the row, so the
// pivots are Sigma_s and -delta_c - 1 / Sigma_s (< 0 without any delta_c),
// and the row's other columns get J_r^T J_r / (1 / Sigma_s + delta_c), the
// pattern of J^T J (no fill beyond it); then AMD on the primal graph of
// W + J^T J (private columns left out), and every other dual row placed
// right after the last of its primal columns in that order, dense columns
// (in more than max(50, 10 x the average) rows: a free time step) left out. A
// dual pivot is then taken only after its (sparse) primal neighbours, so it is
// the Schur complement
//   -delta_c - J_i (W + D + delta_w I)^{-1} J_i^T   (restricted)
// and the factorisation K = P^T L diag(d) L^T P exists without pivoting
// whenever W + D + delta_w I is positive definite and J has full row rank
// (or delta_c > 0): the quasi-definite case. Elsewhere it may still exist;
// its inertia is that of K (Sylvester), read off the signs of d, which is
// what the interior point's inertia correction needs: (n_p, n_d, 0) exactly
// when the reduced Hessian is positive definite and J has full row rank.
// kMatchedPairs: the rows with a private column first, as above; then every
// other dual row is matched with one of its columns (rows of fewer columns
// choose first; each takes, of its free, sparse, not private columns, a
// bounded one (bounded_columns: a barrier term on the diagonal) before the
// others, and then the one in the fewest rows), and AMD orders the quotient
// graph in which a matched row and its column are one node (W's pattern and
// J's entries its edges); each column is followed by its matched row, so the
// row's pivot is -delta_c - J_ij^2 / d_j after its column's d_j, never
// -delta_c alone. A row left unmatched follows its last sparse column, as in
// kPrimalFirst. The inertia is read off d as before; a small d_j (a column
// whose W + D is near zero) makes the row's pivot large and costs accuracy,
// which the iterative refinement of Solve recovers only in part.
// Measured (biped, N = 40, backward Euler, one KKT matrix of a solve: K has
// 115k nonzeros in its lower triangle, n_p = 2295, n_d = 1827; nonzeros of L,
// flops sum_j |L_j|^2, relative residual after two refinement steps): kAmd
// 131k, 6.4e6, 2e-6; kPrimalFirst 374k with the inequality rows placed like
// the others, 232k, 2.3e7 and 1e-12 with them first; kMatchedPairs (without
// the bounded preference) 154k, 9.4e6, 2e-9. Over whole solves
// (docs/experiments/interior_point.md): kMatchedPairs factorises 2 times
// faster than kPrimalFirst, its unrefined solves are 12 times less accurate
// (median), and where the paths part the optima differ both ways.
// The symbolic analysis (elimination tree, rows of L, supernodes) is done
// once per pattern, in the ordering above (SupernodalLdlt); Factorize
// assembles the values into the fixed pattern and factorises in dense
// panels. On the biped's KKT matrix above (primal first, 232k nonzeros in
// L) it factorises 2.6 times faster than Eigen::SimplicialLDLT, with the
// same pivots (bench/kkt_factorization_bench.cc).
#ifndef CERES_GAIT_SOLVERS_KKT_SYSTEM_H_
#define CERES_GAIT_SOLVERS_KKT_SYSTEM_H_

#include <vector>

#include "Eigen/Core"
#include "Eigen/SparseCore"
#include "ceres_gait/numerics/supernodal_ldlt.h"

namespace ceres_gait {

enum class KktOrdering {
  kPrimalFirst,   // AMD on the primal graph, each dual row after its columns
  kMatchedPairs,  // each dual row paired with a column, AMD on the pairs
  kAmd,           // AMD on the whole pattern of K
};

class KktSystem {
 public:
  // The pattern: the lower-triangle Hessian entries (row >= column, primal
  // indices; repeats allowed) and the Jacobian entries (dual row, primal
  // column; repeats allowed). Computes the ordering and the symbolic
  // factorisation. bounded_columns (optional, num_primal): the columns whose
  // diagonal carries a barrier term (D > 0, a bounded variable), which
  // kMatchedPairs pairs first.
  void Analyze(int num_primal,
               int num_dual,
               const std::vector<int>& hessian_rows,
               const std::vector<int>& hessian_columns,
               const std::vector<int>& jacobian_rows,
               const std::vector<int>& jacobian_columns,
               KktOrdering ordering = KktOrdering::kAmd,
               const std::vector<bool>& bounded_columns = {});

  // Assembles K from the values in pattern order (hessian_values null: W =
  // 0; primal_diagonal [num_primal]) and factorises it. False when a pivot
  // is zero or not finite; the inertia is then not meaningful.
  bool Factorize(const double* hessian_values,
                 const double* jacobian_values,
                 const double* primal_diagonal,
                 double delta_w,
                 double delta_c);
  int num_positive() const { return num_positive_; }
  double min_abs_pivot() const { return min_abs_pivot_; }
  double max_abs_pivot() const { return max_abs_pivot_; }
  int num_negative() const { return num_negative_; }
  // True when some pivot is below `relative` times the largest in magnitude:
  // K is singular to that precision (a rank-deficient J, delta_c = 0).
  bool NearlySingular(double relative) const {
    return min_abs_pivot_ < relative * max_abs_pivot_;
  }
  // True when the inertia is (num_primal, num_dual, 0).
  bool InertiaIsCorrect() const {
    return num_positive_ == num_primal_ && num_negative_ == num_dual_;
  }

  // Solves K0 u = rhs (primal entries first, then dual) with the last
  // factorisation of K, plus up to `refinement_steps` steps of iterative
  // refinement u += K^{-1} (rhs - K0 u) (until the residual is below 1e-12
  // max(1, |rhs|_inf) or falls by less than half in a step), where K0 = K -
  // remove_delta_w I_p + remove_delta_c I_d is K without (part of) its
  // regularisation.
  void Solve(const Eigen::VectorXd& rhs,
             Eigen::VectorXd* solution,
             int refinement_steps = 0,
             double remove_delta_w = 0.0,
             double remove_delta_c = 0.0) const;

  int num_primal() const { return num_primal_; }
  int num_dual() const { return num_dual_; }
  // Nonzeros of K's lower triangle, and of the factor L of the last
  // factorisation that succeeded (0 before one has).
  int matrix_nonzeros() const { return static_cast<int>(matrix_.nonZeros()); }
  int factor_nonzeros() const { return factor_nonzeros_; }
  // The matrix the last Factorize assembled: P K P^T, its lower triangle in
  // the elimination order (for comparing factorisations of it).
  const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& permuted_matrix()
      const {
    return matrix_;
  }

 private:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  using Permutation =
      Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

  // The elimination position of every primal and dual index.
  struct Pattern;
  Pattern AnalyzePattern(const std::vector<int>& hessian_rows,
                         const std::vector<int>& hessian_columns,
                         const std::vector<int>& jacobian_rows,
                         const std::vector<int>& jacobian_columns) const;
  int PlacePrivateRows(const Pattern& pattern);
  void PlaceColumnsAndRows(const Pattern& pattern,
                           const Permutation& order,
                           const std::vector<int>& pair_row,
                           int next);
  void ComputePrimalFirstOrdering(const Pattern& pattern,
                                  const std::vector<int>& hessian_rows,
                                  const std::vector<int>& hessian_columns);
  void ComputeMatchedPairOrdering(const Pattern& pattern,
                                  const std::vector<int>& hessian_rows,
                                  const std::vector<int>& hessian_columns,
                                  const std::vector<bool>& bounded_columns);
  void ComputeAmdOrdering(const std::vector<int>& hessian_rows,
                          const std::vector<int>& hessian_columns,
                          const std::vector<int>& jacobian_rows,
                          const std::vector<int>& jacobian_columns);
  // The index into matrix_.valuePtr() of the entry (a, b) of K (KKT
  // indices, either triangle).
  int ValueIndex(int a, int b) const;

  int num_primal_ = 0;
  int num_dual_ = 0;
  // position_[k]: where KKT index k (primal, then dual) is eliminated.
  std::vector<int> position_;
  // Where each pattern entry's value goes in matrix_.valuePtr().
  std::vector<int> hessian_index_, jacobian_index_, diagonal_index_;
  Matrix matrix_;  // P K P^T, lower triangle
  SupernodalLdlt factorization_;
  int num_positive_ = 0, num_negative_ = 0;
  double min_abs_pivot_ = 0.0, max_abs_pivot_ = 0.0;
  int factor_nonzeros_ = 0;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_KKT_SYSTEM_H_
