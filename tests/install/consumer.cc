// A consumer of the installed package, through the umbrella header only:
// solves the built-in passive hopper with the gait optimiser, then builds a
// ceres::Problem of its own from the public residual API (the hopper, its
// motor held, dropped from rest) and solves that too. Exits 0 only when both
// solutions are usable and the drop lands on the ground without sinking into
// it: the foot's lowest gap is 0 to 1e-6.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "ceres/ceres.h"
#include "ceres_gait/ceres_gait.h"

namespace {

bool SolveBuiltinProblem() {
  ceres_gait::ProblemSpec spec;
  std::string error;
  std::unique_ptr<ceres_gait::GaitProblem> problem;
  if (!ceres_gait::LoadProblem("hopper_passive", &spec, &error) ||
      !ceres_gait::SetTimeStep(0.5, &spec, &error) ||
      !ceres_gait::BuildGaitProblem(spec, nullptr, &problem, &error)) {
    std::cerr << error << "\n";
    return false;
  }
  ceres_gait::HomotopySummary summary;
  ceres_gait::SolveHomotopy(spec.homotopy, problem.get(), &summary);
  std::cout << summary.BriefReport() << "\n";
  return summary.IsSolutionUsable();
}

bool SolveOwnProblem() {
  const ceres_gait::Hopper1D hopper;
  const int num_knots = 61;
  ceres_gait::Trajectory trajectory(num_knots, 3, 1, 1);
  *trajectory.h() = 0.05;
  for (int k = 0; k < num_knots; ++k) {
    trajectory.q(k)[0] = 1.3;  // y
    trajectory.q(k)[1] = 1.0;  // l
    trajectory.q(k)[2] = 0.0;  // u_l
  }
  double relaxation = 1e-2;
  ceres::Problem problem;
  ceres_gait::TrajectoryBlocksOptions<ceres_gait::Hopper1D> options;
  options.relaxation = &relaxation;
  options.contact_loss = new ceres::HuberLoss(10.0);
  ceres_gait::TrajectoryBlocks blocks;
  ceres_gait::AddTrajectoryBlocks(
      hopper, options, &trajectory, &problem, &blocks);
  problem.SetParameterBlockConstant(trajectory.q(0));
  problem.SetParameterBlockConstant(trajectory.qd(0));
  problem.SetParameterBlockConstant(trajectory.h());
  // The motor held at u_l = 0; its torque is free and holds it.
  for (int k = 1; k < num_knots; ++k) {
    problem.SetManifold(trajectory.q(k), new ceres::SubsetManifold(3, {2}));
    problem.SetManifold(trajectory.qd(k), new ceres::SubsetManifold(3, {2}));
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres::Solver::Summary summary;
  for (; relaxation >= 1e-8; relaxation *= 0.01) {
    ceres::Solve(solver, &problem, &summary);
    if (!summary.IsSolutionUsable()) return false;
  }
  std::cout << summary.BriefReport() << "\n";
  const double lowest_gap = [&] {
    double lowest = INFINITY;
    for (int k = 0; k < num_knots; ++k) {
      lowest = std::min(
          lowest,
          hopper.ContactGaps(ceres_gait::Vec<double, 3>(trajectory.q(k)))[0]);
    }
    return lowest;
  }();
  std::cout << "lowest foot gap " << lowest_gap << "\n";
  return std::abs(lowest_gap) < 1e-6;
}

}  // namespace

int main() {
  const bool builtin = SolveBuiltinProblem();
  const bool own = SolveOwnProblem();
  return builtin && own ? 0 : 1;
}
