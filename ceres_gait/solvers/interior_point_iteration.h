// InteriorPoint: the state and the steps of one SolveInteriorPoint
// (solvers/interior_point.h), shared by its two source files:
// interior_point.cc (setup, evaluations, barrier, KKT factorisation with
// inertia correction, the iteration) and interior_point_line_search.cc (the
// step length). Not part of the public API.
#ifndef CERES_GAIT_SOLVERS_INTERIOR_POINT_ITERATION_H_
#define CERES_GAIT_SOLVERS_INTERIOR_POINT_ITERATION_H_

#include <chrono>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/solvers/interior_point.h"
#include "ceres_gait/solvers/kkt_system.h"
#include "ceres_gait/solvers/nlp.h"

namespace ceres_gait {
namespace interior_point_internal {

using Eigen::VectorXd;
constexpr double kMachineEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kScalingMax = 100.0;  // s_max of eq. (6)
// A pivot below this times the largest marks the KKT matrix singular.
constexpr double kSingularPivot = 1e-14;

// Adds the seconds since construction to *total on destruction.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* total)
      : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { *total_ += SecondsSince(start_); }

 private:
  double* total_;
  std::chrono::steady_clock::time_point start_;
};

inline bool Finite(const VectorXd& v) { return v.allFinite(); }

// The parts of the KKT error at a point (scaled units, eq. 5).
struct Errors {
  double dual = 0.0;             // ||grad f + J^T y - z_L + z_U||_inf
  double primal = 0.0;           // ||d||_inf
  double complementarity = 0.0;  // ||Z (V - L) e - mu e||_inf
  double scaled = 0.0;           // E_mu
};

// A primal-dual iterate in v-space.
struct Iterate {
  VectorXd v, y, z_lower, z_upper;
};

// A step: dv, dy, and the bound multipliers' dz.
struct Step {
  VectorXd v, y, z_lower, z_upper;
};

class InteriorPoint {
 public:
  InteriorPoint(const InteriorPointOptions& options,
                Nlp* nlp,
                InteriorPointSummary* summary)
      : options_(options), nlp_(nlp), summary_(summary) {}

  bool Setup(std::string* error);
  bool Initialize(const PrimalDualPoint* warm_start, std::string* error);
  void Run();
  void Finish(PrimalDualPoint* solution);

 private:
  // ---- the problem in v-space --------------------------------------------
  void SetupVariables();
  void SetupPatterns();
  bool ComputeScaling(std::string* error);
  void ReadRowBounds();
  void ScaleSlackBounds();
  double RelaxedBound(double bound, double direction) const;
  bool FollowBarrier();
  void ScatterX(const VectorXd& v);
  bool EvaluateValues(const VectorXd& v, double* f, VectorXd* d);
  bool EvaluateDerivatives(const VectorXd& v);
  bool EvaluateHessian(const VectorXd& v, const VectorXd& y);
  VectorXd JacobianTransposeTimes(const VectorXd& y) const;
  // ---- the barrier problem -----------------------------------------------
  double Barrier(const VectorXd& v, double f) const;
  VectorXd BarrierGradient(const VectorXd& v) const;
  VectorXd Sigma(const Iterate& it) const;
  Errors ComputeErrors(const Iterate& it,
                       const VectorXd& gradient,
                       const VectorXd& d,
                       double mu) const;
  bool Converged(const Errors& errors,
                 double tolerance,
                 double violation,
                 double violation_tolerance) const;
  double UnscaledViolation(const VectorXd& v, const VectorXd& d) const;
  void PushIntoBounds(double push, double frac, VectorXd* v) const;
  bool InitializeMultipliers(const PrimalDualPoint* warm_start);
  void LeastSquaresMultipliers(VectorXd* y);
  bool UpdateBarrier(const Errors& errors);
  // ---- the step ----------------------------------------------------------
  bool FactorizeWithInertiaCorrection();
  void SolveKkt(const VectorXd& rhs_v, const VectorXd& rhs_y, Step* step);
  void BoundMultiplierSteps(const Iterate& it, Step* step) const;
  double FractionToBoundary(const VectorXd& x,
                            const VectorXd& dx,
                            const VectorXd& lower,
                            const VectorXd& upper,
                            double tau) const;
  double FractionToBoundaryZ(const Iterate& it, const Step& step) const;
  void SafeguardZ(Iterate* it) const;
  // ---- the line search ---------------------------------------------------
  bool SearchStep(const Step& step, double alpha_max, double* alpha);
  void ResetMultipliersAfterShortSteps(double alpha);
  bool LineSearch(const Step& step, double alpha_max, double* alpha);
  bool TrySecondOrderCorrection(const Step& step,
                                double alpha,
                                const VectorXd& trial_d);
  bool Acceptable(double theta, double phi, double alpha, bool* f_type) const;
  bool InFilter(double theta, double phi) const;
  void Accept(const VectorXd& v, double f, const VectorXd& d, bool f_type);
  bool SoftRestoration(const Step& step, double alpha_max, double alpha_z);
  double CurvatureAlong(const VectorXd& dv) const;
  bool PenaltyLineSearch(const Step& step, double alpha_max, double* alpha);
  void PrintIteration(const Errors& errors, double alpha) const;

  const InteriorPointOptions& options_;
  Nlp* nlp_;
  InteriorPointSummary* summary_;

  int n_ = 0, m_ = 0;              // the Nlp's sizes
  int nx_ = 0, ns_ = 0, nv_ = 0;   // free variables, slacks, v
  std::vector<int> free_;          // v index -> Nlp variable
  std::vector<int> slack_row_;     // slack index -> row
  std::vector<int> slack_of_row_;  // row -> slack index or -1
  std::vector<double> x_lower_, x_upper_, row_lower_, row_upper_;  // Nlp's
  std::vector<double> x_;   // the Nlp's x, fixed entries at their value
  VectorXd lower_, upper_;  // bounds of v (relaxed, scaled); +-inf: none
  std::vector<bool> has_lower_, has_upper_;
  VectorXd row_offset_;  // scaled l_r for equality rows, 0 otherwise
  double f_scale_ = 1.0;
  VectorXd row_scale_;
  // Jacobian entries kept (free columns): their Nlp entry, row, v column;
  // then one -1 per slack.
  std::vector<int> jacobian_source_, jacobian_rows_, jacobian_columns_;
  std::vector<int> hessian_source_, hessian_rows_, hessian_columns_;
  std::vector<double> nlp_jacobian_, nlp_hessian_, nlp_gradient_, nlp_rows_;
  std::vector<double> nlp_y_;
  std::vector<double> jacobian_values_, hessian_values_;
  KktSystem kkt_;

  // The current iterate and its values.
  Iterate it_;
  double f_ = 0.0;
  VectorXd d_, gradient_;  // d(v), grad f (v-space)
  double mu_ = 0.1, tau_ = 0.99;
  double delta_w_last_ = 0.0;
  bool last_iteration_corrected_ = false;
  double delta_w_ = 0.0;
  std::vector<std::pair<double, double>> filter_;
  double theta_max_ = 0.0, theta_min_ = 0.0;
  double penalty_ = 0.0;  // nu of the l1 merit function
  // The line search's reference values at the current iterate.
  double theta_ = 0.0, phi_ = 0.0, directional_ = 0.0;
  Step accepted_step_;  // the step taken (SOC: the corrected one)
  int acceptable_count_ = 0;
  int soft_restoration_count_ = 0;
  int short_steps_ = 0;  // consecutive steps with alpha < reset_alpha
  bool tiny_step_ = false;
  bool barrier_target_reached_ = false;
};

}  // namespace interior_point_internal
}  // namespace ceres_gait

#endif  // CERES_GAIT_SOLVERS_INTERIOR_POINT_ITERATION_H_
