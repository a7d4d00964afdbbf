// The homotopy driver: invalid options are reported, not solved; the
// relaxation schedule reaches its final value with the expected number of
// stages; a non-convergent run says which constraint failed and where;
// a looser intermediate tolerance shortens only the early stages; restarts
// from the solution keep only improvements; every sparse library the
// installed Ceres has reaches the same simulation.
#include "ceres_gait/homotopy/homotopy_solver.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ceres_gait/transcription/builtin_problems.h"
#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

std::unique_ptr<GaitProblem> PassiveProblem(double h) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("hopper_passive", &spec, &error)) << error;
  EXPECT_TRUE(SetTimeStep(h, &spec, &error)) << error;
  std::unique_ptr<GaitProblem> problem;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

TEST(HomotopyOptions, IsValidNamesTheField) {
  HomotopyOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.relaxation_reduction = 1.5;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("relaxation_reduction"), std::string::npos);
  options = HomotopyOptions();
  options.final_relaxation = 1.0;  // above initial_relaxation
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("final_relaxation"), std::string::npos);
  options = HomotopyOptions();
  options.intermediate_function_tolerance = -1e-5;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("intermediate_function_tolerance"), std::string::npos);
}

TEST(HomotopySolver, InvalidOptionsSolveNothing) {
  auto problem = PassiveProblem(0.5);
  const Trajectory before = problem->trajectory();
  HomotopyOptions options;
  options.initial_penalty = -1.0;
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  EXPECT_EQ(summary.termination, HomotopyTermination::kInvalidOptions);
  EXPECT_NE(summary.message.find("initial_penalty"), std::string::npos);
  EXPECT_TRUE(summary.stages.empty());
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_EQ(problem->trajectory().q(3)[0], before.q(3)[0]);
}

// Both methods, one solve per epsilon: the schedule's stages in order; the
// augmented Lagrangian adds at least one more at the final relaxation to
// confirm convergence.
TEST(HomotopySolver, ScheduleReachesTheFinalRelaxation) {
  for (const char* method : {"interior_point", "augmented_lagrangian"}) {
    SCOPED_TRACE(method);
    auto problem = PassiveProblem(0.2);
    HomotopyOptions options = problem->spec().homotopy;
    options.method = method;
    options.relaxation_per_barrier = 0.0;
    options.initial_relaxation = 1e-2;
    options.final_relaxation = 1e-9;
    options.relaxation_reduction = 0.1;
    HomotopySummary summary;
    SolveHomotopy(options, problem.get(), &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
    EXPECT_EQ(summary.method, method);
    // ceil(log(final/initial) / log(reduction)) + 1 schedule stages.
    const int schedule = static_cast<int>(std::ceil(
                             std::log(1e-9 / 1e-2) / std::log(0.1) - 1e-9)) +
                         1;
    const int confirming = options.method == "augmented_lagrangian" ? 1 : 0;
    ASSERT_GE(static_cast<int>(summary.stages.size()), schedule + confirming);
    for (int s = 0; s < schedule; ++s) {
      EXPECT_NEAR(summary.stages[s].relaxation,
                  1e-2 * std::pow(0.1, s),
                  1e-12 * std::pow(0.1, s));
    }
    EXPECT_LE(summary.stages.back().relaxation, 1e-9);
    EXPECT_LE(summary.stages.back().complementarity.max_violation, 1e-6);
    EXPECT_EQ(summary.termination, HomotopyTermination::kConverged);
    EXPECT_EQ(summary.failed_constraint, "");
    EXPECT_NE(summary.FullReport().find("stage  0"), std::string::npos);
  }
}

// The relaxation tied to the barrier (the default): three interior-point
// solves, epsilon_0 with h held until mu = epsilon_0 / kappa, epsilon
// following kappa mu down to kappa times the barrier's floor (tolerance / 10
// = 1e-9), then the final epsilon; the passive drop ends at the objective of
// one solve per epsilon (1e-6 relative: both are KKT points of the same
// final problem, whose solution the oracle test pins).
TEST(HomotopySolver, RelaxationFollowsTheBarrierToTheFinalRelaxation) {
  auto staged = PassiveProblem(0.2);
  HomotopyOptions options = staged->spec().homotopy;
  options.initial_relaxation = 1e-2;
  options.final_relaxation = 1e-9;
  options.relaxation_per_barrier = 0.0;
  HomotopySummary staged_summary;
  SolveHomotopy(options, staged.get(), &staged_summary);
  ASSERT_TRUE(staged_summary.IsSolutionUsable()) << staged_summary.message;

  auto tied = PassiveProblem(0.2);
  options.relaxation_per_barrier = 30.0;
  HomotopySummary summary;
  SolveHomotopy(options, tied.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  ASSERT_EQ(summary.stages.size(), 3u) << summary.FullReport();
  EXPECT_DOUBLE_EQ(summary.stages[0].relaxation, 1e-2);
  EXPECT_GT(summary.stages[1].relaxation, 1e-9);
  EXPECT_LE(summary.stages[1].relaxation, 30.0 * 1e-9 * (1.0 + 1e-12));
  EXPECT_DOUBLE_EQ(summary.stages[2].relaxation, 1e-9);
  EXPECT_LE(summary.stages.back().complementarity.max_violation, 1e-6);
  EXPECT_NEAR(tied->Objective(),
              staged->Objective(),
              1e-6 * std::abs(staged->Objective()) + 1e-12);

  options.relaxation_per_barrier = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("relaxation_per_barrier"), std::string::npos) << error;
}

// The KKT ordering changes the pivots, not the problem: every ordering ends
// the passive drop usable at the objective of the default (1e-6 relative:
// KKT points of the same final problem). An unknown name is rejected, naming
// the field.
TEST(HomotopySolver, EveryKktOrderingEndsAtTheSameDrop) {
  auto reference = PassiveProblem(0.2);
  HomotopyOptions options = reference->spec().homotopy;
  ASSERT_EQ(options.kkt_ordering, "primal_first");
  HomotopySummary summary;
  SolveHomotopy(options, reference.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  for (const char* ordering : {"matched_pairs", "amd"}) {
    SCOPED_TRACE(ordering);
    auto problem = PassiveProblem(0.2);
    options.kkt_ordering = ordering;
    HomotopySummary other;
    SolveHomotopy(options, problem.get(), &other);
    ASSERT_TRUE(other.IsSolutionUsable()) << other.message;
    EXPECT_GT(other.num_factorizations, 0);
    EXPECT_NEAR(problem->Objective(),
                reference->Objective(),
                1e-6 * std::abs(reference->Objective()) + 1e-12);
  }
  options.kkt_ordering = "nested_dissection";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("kkt_ordering"), std::string::npos) << error;
}

TEST(HomotopyOptions, SparseLibrariesAreCeresNamesInLowerCase) {
  ceres::SparseLinearAlgebraLibraryType type;
  ASSERT_TRUE(ParseSparseLinearAlgebra("suite_sparse", &type));
  EXPECT_EQ(type, ceres::SUITE_SPARSE);
  ASSERT_TRUE(ParseSparseLinearAlgebra("eigen_sparse", &type));
  EXPECT_EQ(type, ceres::EIGEN_SPARSE);
  EXPECT_FALSE(ParseSparseLinearAlgebra("SUITE_SPARSE", &type));
  EXPECT_FALSE(ParseSparseLinearAlgebra("no_sparse", &type));
  EXPECT_FALSE(ParseSparseLinearAlgebra("dense", &type));
  EXPECT_FALSE(ParseSparseLinearAlgebra("", &type));
  HomotopyOptions options;
  std::string error;
  options.sparse_linear_algebra = "cx_sparse";
  EXPECT_EQ(options.IsValid(&error),
            ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::CX_SPARSE))
      << error;
}

// The passive drop is a simulation: its solution is unique, so the linear
// algebra may change the path but not where it ends.
TEST(HomotopySolver, EverySparseLibraryReachesTheSameSimulation) {
  std::vector<double> reference;
  for (const char* library : {"suite_sparse", "eigen_sparse", "cx_sparse"}) {
    ceres::SparseLinearAlgebraLibraryType type;
    if (!ParseSparseLinearAlgebra(library, &type)) continue;
    auto problem = PassiveProblem(0.2);
    HomotopyOptions options = problem->spec().homotopy;
    options.sparse_linear_algebra = library;
    HomotopySummary summary;
    SolveHomotopy(options, problem.get(), &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << library;
    const Trajectory& trajectory = problem->trajectory();
    std::vector<double> heights;
    for (int k = 0; k < trajectory.num_knots(); ++k) {
      heights.push_back(trajectory.q(k)[0]);
    }
    if (reference.empty()) {
      reference = heights;
      continue;
    }
    ASSERT_EQ(heights.size(), reference.size());
    for (size_t k = 0; k < heights.size(); ++k) {
      EXPECT_NEAR(heights[k], reference[k], 1e-6) << library << " knot " << k;
    }
  }
}

TEST(HomotopySolver, NotConvergedSaysWhichConstraintAndWhere) {
  auto problem = PassiveProblem(0.1);
  HomotopyOptions options = problem->spec().homotopy;
  // Stop far from zero relaxation with one iteration per stage: the
  // complementarity (or the dynamics) cannot be met.
  options.final_relaxation = 1e-2;
  options.max_iterations_per_stage = 1;
  options.stage_iterations_per_knot = 0.0;
  options.max_polish_stages = 1;
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.termination, HomotopyTermination::kNotConverged);
  EXPECT_NE(summary.failed_constraint.find("at knot"), std::string::npos)
      << summary.failed_constraint;
  EXPECT_NE(summary.message.find(summary.failed_constraint), std::string::npos);
}

TEST(HomotopyOptions, IsValidNamesTheRestartFields) {
  std::string error;
  HomotopyOptions options;
  options.max_restarts = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_restarts"), std::string::npos) << error;
  options = HomotopyOptions();
  options.restart_relaxation = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("restart_relaxation"), std::string::npos) << error;
  options = HomotopyOptions();
  options.restart_gain = std::nan("");
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("restart_gain"), std::string::npos) << error;
}

std::unique_ptr<GaitProblem> HoppingProblem() {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("hopper_hop", &spec, &error)) << error;
  spec.scheme = Scheme::kBackwardEuler;
  std::unique_ptr<GaitProblem> problem;
  EXPECT_TRUE(BuildGaitProblem(spec, nullptr, &problem, &error)) << error;
  return problem;
}

// The dynamics' own Hessian and the differenced one, forward and central,
// are the same second derivatives to the differences' error: on hopper_hop
// (backward Euler, N = 40) every combination ends usable at the default's
// W to 1e-6 relative (KKT points of the same problem). Unknown names are
// rejected, naming the field.
TEST(HomotopySolver, EveryHessianAssemblyEndsAtTheSameHop) {
  auto reference = HoppingProblem();
  HomotopyOptions options = reference->spec().homotopy;
  ASSERT_EQ(options.dynamics_hessian, "own");
  ASSERT_EQ(options.hessian_differences, "forward");
  HomotopySummary summary;
  SolveHomotopy(options, reference.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  for (const char* assembly : {"own", "differenced"}) {
    for (const char* differences : {"forward", "central"}) {
      SCOPED_TRACE(std::string(assembly) + ", " + differences);
      auto problem = HoppingProblem();
      options.dynamics_hessian = assembly;
      options.hessian_differences = differences;
      HomotopySummary other;
      SolveHomotopy(options, problem.get(), &other);
      ASSERT_TRUE(other.IsSolutionUsable()) << other.message;
      EXPECT_NEAR(problem->Objective(),
                  reference->Objective(),
                  1e-6 * std::abs(reference->Objective()));
    }
  }
  std::string error;
  options.dynamics_hessian = "exact";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("dynamics_hessian"), std::string::npos) << error;
  options.dynamics_hessian = "own";
  options.hessian_differences = "backward";
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("hessian_differences"), std::string::npos) << error;
}

// A looser function tolerance above the final epsilon only shortens the
// intermediate stages: the solve stays usable, and the final-epsilon stages,
// which keep stage_function_tolerance, reach the same W (backward Euler,
// N = 40: 0.46687 either way; 1e-4 allows for the settled test's own
// tolerance).
TEST(HomotopySolver, IntermediateToleranceShortensOnlyTheEarlyStages) {
  // A Ceres stage tolerance: the augmented-Lagrangian method's.
  auto tight = HoppingProblem();
  HomotopyOptions tight_options = tight->spec().homotopy;
  tight_options.method = "augmented_lagrangian";
  HomotopySummary tight_summary;
  SolveHomotopy(tight_options, tight.get(), &tight_summary);
  ASSERT_TRUE(tight_summary.IsSolutionUsable()) << tight_summary.message;

  auto loose = HoppingProblem();
  HomotopyOptions options = tight_options;
  options.intermediate_function_tolerance = 1e-5;
  HomotopySummary loose_summary;
  SolveHomotopy(options, loose.get(), &loose_summary);
  ASSERT_TRUE(loose_summary.IsSolutionUsable()) << loose_summary.message;

  const auto intermediate_iterations = [&](const HomotopySummary& summary) {
    int iterations = 0;
    for (const HomotopyStage& stage : summary.stages) {
      if (stage.relaxation > options.final_relaxation) {
        iterations += stage.ceres_iterations;
      }
    }
    return iterations;
  };
  EXPECT_LT(intermediate_iterations(loose_summary),
            intermediate_iterations(tight_summary));
  EXPECT_NEAR(
      loose->Objective(), tight->Objective(), 1e-4 * tight->Objective());
}

// The default method is the interior point, and its usable result is a KKT
// point: the final stage's scaled KKT error is below the interior point's
// tolerance (1e-8), and a restart from the result at the final relaxation
// alone (stage 0 from mu = 10 epsilon = 1e-8) and a solve again with the
// problem's whole schedule each move the objective by less than 0.1 %.
TEST(HomotopySolver, TheDefaultUsableResultIsAKktPoint) {
  auto problem = HoppingProblem();
  HomotopyOptions options = problem->spec().homotopy;
  ASSERT_EQ(options.method, "interior_point");
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  EXPECT_EQ(summary.method, "interior_point");
  EXPECT_LE(summary.final_point.gradient_max_norm, 1e-8);
  EXPECT_EQ(summary.final_point.penalty, -1.0);
  const double objective = problem->Objective();

  HomotopyOptions restart = options;
  restart.initial_relaxation = options.final_relaxation;
  HomotopySummary again;
  SolveHomotopy(restart, problem.get(), &again);
  ASSERT_TRUE(again.IsSolutionUsable()) << again.FullReport();
  EXPECT_LT(std::abs(problem->Objective() - objective),
            1e-3 * std::abs(objective));

  HomotopySummary whole;
  SolveHomotopy(options, problem.get(), &whole);
  ASSERT_TRUE(whole.IsSolutionUsable()) << whole.FullReport();
  EXPECT_LT(std::abs(problem->Objective() - objective),
            1e-3 * std::abs(objective));
}

// first_stage "augmented_lagrangian": the first stages are the augmented
// Lagrangian's at epsilon_0 (a penalty, Ceres terminations), the rest the
// interior point's over the whole schedule, and the result is a KKT point;
// an unknown first stage is refused by name.
TEST(HomotopySolver, AnAugmentedLagrangianFirstStageThenTheInteriorPoint) {
  auto problem = HoppingProblem();
  HomotopyOptions options = problem->spec().homotopy;
  options.first_stage = "augmented_lagrangian";
  HomotopySummary summary;
  SolveHomotopy(options, problem.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  ASSERT_GE(summary.stages.size(), 3u);
  EXPECT_GT(summary.stages.front().penalty, 0.0);
  EXPECT_EQ(summary.stages.front().relaxation, options.initial_relaxation);
  EXPECT_EQ(summary.final_point.penalty, -1.0);
  EXPECT_LE(summary.final_point.gradient_max_norm, 1e-8);
  EXPECT_LE(summary.final_point.relaxation, options.final_relaxation);

  options.first_stage = "penalty";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("first_stage"), std::string::npos) << error;
}

// Restarts from the solution never return a worse point than the solve they
// start from: a kept restart lowered the objective by more than
// restart_gain, a rejected one leaves the point exactly as it was.
TEST(HomotopySolver, RestartsKeepOnlyImprovements) {
  auto plain = HoppingProblem();
  HomotopySummary plain_summary;
  SolveHomotopy(plain->spec().homotopy, plain.get(), &plain_summary);
  ASSERT_TRUE(plain_summary.IsSolutionUsable()) << plain_summary.message;
  EXPECT_EQ(plain_summary.num_restarts, 0);

  auto restarted = HoppingProblem();
  HomotopyOptions options = restarted->spec().homotopy;
  options.max_restarts = 3;
  HomotopySummary summary;
  SolveHomotopy(options, restarted.get(), &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.message;
  EXPECT_GE(summary.num_restarts, 1);
  EXPECT_LE(summary.num_restarts, 3);
  EXPECT_LE(summary.num_restarts_kept, summary.num_restarts);
  EXPECT_GT(summary.stages.size(), plain_summary.stages.size());
  EXPECT_GT(summary.total_ceres_iterations,
            plain_summary.total_ceres_iterations);
  // The reported objective is the returned point's.
  EXPECT_NEAR(summary.final_point.objective, restarted->Objective(), 1e-12);
  const double bound =
      plain_summary.final_point.objective *
      std::pow(1.0 - options.restart_gain, summary.num_restarts_kept);
  EXPECT_LE(restarted->Objective(), bound + 1e-12);
  if (summary.num_restarts_kept == 0) {
    // Every restart rejected: the very point of the plain solve.
    const Trajectory& a = plain->trajectory();
    const Trajectory& b = restarted->trajectory();
    for (int k = 0; k < a.num_knots(); ++k) {
      for (int i = 0; i < a.num_coordinates(); ++i) {
        EXPECT_EQ(a.q(k)[i], b.q(k)[i]) << "knot " << k;
        EXPECT_EQ(a.qd(k)[i], b.qd(k)[i]) << "knot " << k;
      }
    }
    EXPECT_EQ(a.h_value(), b.h_value());
  }
  EXPECT_NE(summary.BriefReport().find("restarts kept"), std::string::npos);
}

}  // namespace
}  // namespace ceres_gait
