// Nlp: an abstract sparse nonlinear program, the shape of a TNLP without any
// solver's types, so that the library's interior-point method
// (interior_point.h) and an external peer solve the identical problem:
//
//   min_x  f(x)
//   s.t.   row_lower <= c(x) <= row_upper     (m rows; an equality l = u)
//          x_lower   <=  x   <= x_upper       (n variables; fixed: l = u)
//
// A bound at or beyond kNlpInfinity in magnitude is absent. Derivatives:
//   grad f (dense, n), the Jacobian of c as triplets (row, column, value) on
//   a fixed pattern (JacobianStructure, then values in the same order), and
//   the Hessian of the Lagrangian
//     H(x, sigma, y) = sigma grad^2 f(x) + sum_r y_r grad^2 c_r(x)
//   as triplets of its lower triangle (row >= column) on a fixed pattern.
// A pattern entry may repeat (values add up). Every evaluation returns false
// when it cannot be computed at x (a failed or non-finite residual); the
// caller then rejects the point.
#ifndef CERES_GAIT_SOLVERS_NLP_H_
#define CERES_GAIT_SOLVERS_NLP_H_

namespace ceres_gait {

// Bounds at or beyond 1e19 in magnitude count as infinite; this is the value
// an implementation writes for "no bound".
constexpr double kNlpInfinity = 2e19;
constexpr double kNlpInfiniteBound = 1e19;

class Nlp {
 public:
  virtual ~Nlp() = default;

  virtual int num_variables() const = 0;
  virtual int num_rows() const = 0;
  virtual int num_jacobian_nonzeros() const = 0;
  virtual int num_hessian_nonzeros() const = 0;

  // x_lower, x_upper [n]; row_lower, row_upper [m].
  virtual void Bounds(double* x_lower,
                      double* x_upper,
                      double* row_lower,
                      double* row_upper) const = 0;
  // The primal starting point [n].
  virtual void StartingPoint(double* x) const = 0;

  virtual bool Objective(const double* x, double* f) = 0;
  virtual bool Gradient(const double* x, double* gradient) = 0;
  virtual bool Rows(const double* x, double* c) = 0;
  // rows, columns [num_jacobian_nonzeros()].
  virtual void JacobianStructure(int* rows, int* columns) const = 0;
  virtual bool JacobianValues(const double* x, double* values) = 0;
  // rows, columns [num_hessian_nonzeros()], rows[i] >= columns[i].
  virtual void HessianStructure(int* rows, int* columns) const = 0;
  virtual bool HessianValues(const double* x,
                             double sigma,
                             const double* y,
                             double* values) = 0;

  // Called by a barrier method with its barrier parameter mu at the start
  // and whenever mu decreases. True when the finite row bounds of Bounds()
  // have changed with it; which bounds are finite, and which rows are
  // equalities, must not change, and l <= u must hold (not re-checked). The
  // row values may shift by a constant at the same time (the solver
  // re-evaluates them, not the Jacobian). The default: nothing follows mu.
  virtual bool BarrierChanged(double /*mu*/) { return false; }

  // The solver's final point (called once per solve); the default keeps
  // nothing.
  virtual void FinalizeSolution(const double* /*x*/) {}
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_NLP_H_
