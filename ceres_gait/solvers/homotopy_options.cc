#include "ceres_gait/solvers/homotopy_options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace ceres_gait {
namespace {

bool Fail(const char* field,
          double value,
          const char* rule,
          std::string* error) {
  if (error != nullptr) {
    std::ostringstream message;
    message << "HomotopyOptions::" << field << " = " << value
            << ". Violated constraint: " << rule;
    *error = message.str();
  }
  return false;
}

// The method and the linear algebra: names among their choices.
bool ChoicesAreValid(const HomotopyOptions& options, std::string* error) {
  if (options.method != "interior_point" &&
      options.method != "augmented_lagrangian") {
    *error = "method = '" + options.method +
             "': expected interior_point or augmented_lagrangian";
    return false;
  }
  if (options.first_stage != "interior_point" &&
      options.first_stage != "augmented_lagrangian") {
    *error = "first_stage = '" + options.first_stage +
             "': expected interior_point or augmented_lagrangian";
    return false;
  }
  ceres::SparseLinearAlgebraLibraryType library;
  if (!ParseSparseLinearAlgebra(options.sparse_linear_algebra, &library)) {
    *error = "sparse_linear_algebra = '" + options.sparse_linear_algebra +
             "': expected suite_sparse, eigen_sparse or cx_sparse (one that "
             "the installed Ceres was built with)";
    return false;
  }
  if (options.linear_solver != "sparse_normal_cholesky" &&
      options.linear_solver != "sparse_schur") {
    *error = "linear_solver = '" + options.linear_solver +
             "': expected sparse_normal_cholesky or sparse_schur";
    return false;
  }
  if (options.trust_region_strategy != "levenberg_marquardt" &&
      options.trust_region_strategy != "dogleg") {
    *error = "trust_region_strategy = '" + options.trust_region_strategy +
             "': expected levenberg_marquardt or dogleg";
    return false;
  }
  return true;
}

// The relaxation schedule and the interior point's ordering and barrier
// coupling.
bool ScheduleIsValid(const HomotopyOptions& options, std::string* error) {
  if (!(std::isfinite(options.initial_relaxation) &&
        options.initial_relaxation > 0.0)) {
    return Fail("initial_relaxation",
                options.initial_relaxation,
                "0 < initial_relaxation",
                error);
  }
  if (!(std::isfinite(options.final_relaxation) &&
        options.final_relaxation > 0.0 &&
        options.final_relaxation <= options.initial_relaxation)) {
    return Fail("final_relaxation",
                options.final_relaxation,
                "0 < final_relaxation <= initial_relaxation",
                error);
  }
  KktOrdering ordering;
  if (!ParseKktOrdering(options.kkt_ordering, &ordering)) {
    *error = "kkt_ordering = '" + options.kkt_ordering +
             "': expected primal_first, matched_pairs or amd";
    return false;
  }
  if (options.hessian_differences != "forward" &&
      options.hessian_differences != "central") {
    *error = "hessian_differences = '" + options.hessian_differences +
             "': expected forward or central";
    return false;
  }
  if (options.dynamics_hessian != "own" &&
      options.dynamics_hessian != "differenced") {
    *error = "dynamics_hessian = '" + options.dynamics_hessian +
             "': expected own or differenced";
    return false;
  }
  if (!(std::isfinite(options.relaxation_per_barrier) &&
        options.relaxation_per_barrier >= 0.0)) {
    return Fail("relaxation_per_barrier",
                options.relaxation_per_barrier,
                "0 <= relaxation_per_barrier",
                error);
  }
  if (!(options.relaxation_reduction > 0.0 &&
        options.relaxation_reduction < 1.0)) {
    return Fail("relaxation_reduction",
                options.relaxation_reduction,
                "0 < relaxation_reduction < 1",
                error);
  }
  return true;
}

// The augmented Lagrangian's penalties and stages, the tolerances, the
// restarts, the mesh continuation and the threads.
bool StagesAreValid(const HomotopyOptions& options, std::string* error) {
  if (!(std::isfinite(options.initial_penalty) &&
        options.initial_penalty > 0.0)) {
    return Fail("initial_penalty",
                options.initial_penalty,
                "0 < initial_penalty",
                error);
  }
  if (!(std::isfinite(options.max_penalty) &&
        options.max_penalty >= options.initial_penalty)) {
    return Fail("max_penalty",
                options.max_penalty,
                "initial_penalty <= max_penalty",
                error);
  }
  if (!(options.penalty_growth >= 1.0 &&
        std::isfinite(options.penalty_growth))) {
    return Fail(
        "penalty_growth", options.penalty_growth, "1 <= penalty_growth", error);
  }
  if (!(options.stall_ratio > 0.0 && options.stall_ratio < 1.0)) {
    return Fail(
        "stall_ratio", options.stall_ratio, "0 < stall_ratio < 1", error);
  }
  if (!(options.smoothing_floor > 0.0 &&
        std::isfinite(options.smoothing_floor))) {
    return Fail("smoothing_floor",
                options.smoothing_floor,
                "0 < smoothing_floor",
                error);
  }
  if (options.max_backoffs < 0) {
    return Fail(
        "max_backoffs", options.max_backoffs, "0 <= max_backoffs", error);
  }
  if (options.max_polish_stages < 1) {
    return Fail("max_polish_stages",
                options.max_polish_stages,
                "1 <= max_polish_stages",
                error);
  }
  if (options.max_restarts < 0) {
    return Fail(
        "max_restarts", options.max_restarts, "0 <= max_restarts", error);
  }
  if (!(options.restart_relaxation > 0.0 &&
        std::isfinite(options.restart_relaxation))) {
    return Fail("restart_relaxation",
                options.restart_relaxation,
                "0 < restart_relaxation",
                error);
  }
  if (!(options.restart_gain >= 0.0 && std::isfinite(options.restart_gain))) {
    return Fail(
        "restart_gain", options.restart_gain, "0 <= restart_gain", error);
  }
  if (options.max_iterations_per_stage < 1) {
    return Fail("max_iterations_per_stage",
                options.max_iterations_per_stage,
                "1 <= max_iterations_per_stage",
                error);
  }
  if (!(options.feasibility_tolerance > 0.0)) {
    return Fail("feasibility_tolerance",
                options.feasibility_tolerance,
                "0 < feasibility_tolerance",
                error);
  }
  if (!(options.cost_change_tolerance > 0.0)) {
    return Fail("cost_change_tolerance",
                options.cost_change_tolerance,
                "0 < cost_change_tolerance",
                error);
  }
  if (!(options.stage_iterations_per_knot >= 0.0 &&
        std::isfinite(options.stage_iterations_per_knot))) {
    return Fail("stage_iterations_per_knot",
                options.stage_iterations_per_knot,
                "0 <= stage_iterations_per_knot",
                error);
  }
  if (!(options.stage_function_tolerance > 0.0 &&
        options.stage_function_tolerance < 1.0)) {
    return Fail("stage_function_tolerance",
                options.stage_function_tolerance,
                "0 < stage_function_tolerance < 1",
                error);
  }
  if (!(options.intermediate_function_tolerance >= 0.0 &&
        options.intermediate_function_tolerance < 1.0)) {
    return Fail("intermediate_function_tolerance",
                options.intermediate_function_tolerance,
                "0 <= intermediate_function_tolerance < 1",
                error);
  }
  if (options.mesh_continuation_knots < 0) {
    return Fail("mesh_continuation_knots",
                options.mesh_continuation_knots,
                "0 <= mesh_continuation_knots",
                error);
  }
  if (!(options.mesh_coarsening > 0.0 && options.mesh_coarsening < 1.0)) {
    return Fail("mesh_coarsening",
                options.mesh_coarsening,
                "0 < mesh_coarsening < 1",
                error);
  }
  if (!(options.mesh_initial_relaxation > 0.0 &&
        std::isfinite(options.mesh_initial_relaxation))) {
    return Fail("mesh_initial_relaxation",
                options.mesh_initial_relaxation,
                "0 < mesh_initial_relaxation",
                error);
  }
  if (options.num_threads < 1) {
    return Fail("num_threads", options.num_threads, "1 <= num_threads", error);
  }
  return true;
}

}  // namespace

bool HomotopyOptions::IsValid(std::string* error) const {
  return ChoicesAreValid(*this, error) && ScheduleIsValid(*this, error) &&
         StagesAreValid(*this, error);
}

bool ParseSparseLinearAlgebra(const std::string& name,
                              ceres::SparseLinearAlgebraLibraryType* type) {
  // Ceres's names are the upper-case forms of the project's.
  if (std::any_of(name.begin(), name.end(), [](char c) {
        return std::isupper(static_cast<unsigned char>(c));
      })) {
    return false;
  }
  std::string upper = name;
  std::transform(upper.begin(), upper.end(), upper.begin(), [](char c) {
    return static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  });
  return ceres::StringToSparseLinearAlgebraLibraryType(upper, type) &&
         *type != ceres::NO_SPARSE &&
         ceres::IsSparseLinearAlgebraLibraryTypeAvailable(*type);
}

bool ParseKktOrdering(const std::string& name, KktOrdering* ordering) {
  if (name == "primal_first") {
    *ordering = KktOrdering::kPrimalFirst;
  } else if (name == "matched_pairs") {
    *ordering = KktOrdering::kMatchedPairs;
  } else if (name == "amd") {
    *ordering = KktOrdering::kAmd;
  } else {
    return false;
  }
  return true;
}

}  // namespace ceres_gait
