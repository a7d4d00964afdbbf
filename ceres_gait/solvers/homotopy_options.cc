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

}  // namespace

bool HomotopyOptions::IsValid(std::string* error) const {
  if (method != "interior_point" && method != "augmented_lagrangian") {
    *error = "method = '" + method +
             "': expected interior_point or augmented_lagrangian";
    return false;
  }
  if (first_stage != "interior_point" &&
      first_stage != "augmented_lagrangian") {
    *error = "first_stage = '" + first_stage +
             "': expected interior_point or augmented_lagrangian";
    return false;
  }
  ceres::SparseLinearAlgebraLibraryType library;
  if (!ParseSparseLinearAlgebra(sparse_linear_algebra, &library)) {
    *error = "sparse_linear_algebra = '" + sparse_linear_algebra +
             "': expected suite_sparse, eigen_sparse or cx_sparse (one that "
             "the installed Ceres was built with)";
    return false;
  }
  if (linear_solver != "sparse_normal_cholesky" &&
      linear_solver != "sparse_schur") {
    *error = "linear_solver = '" + linear_solver +
             "': expected sparse_normal_cholesky or sparse_schur";
    return false;
  }
  if (trust_region_strategy != "levenberg_marquardt" &&
      trust_region_strategy != "dogleg") {
    *error = "trust_region_strategy = '" + trust_region_strategy +
             "': expected levenberg_marquardt or dogleg";
    return false;
  }
  if (!(std::isfinite(initial_relaxation) && initial_relaxation > 0.0)) {
    return Fail("initial_relaxation",
                initial_relaxation,
                "0 < initial_relaxation",
                error);
  }
  if (!(std::isfinite(final_relaxation) && final_relaxation > 0.0 &&
        final_relaxation <= initial_relaxation)) {
    return Fail("final_relaxation",
                final_relaxation,
                "0 < final_relaxation <= initial_relaxation",
                error);
  }
  KktOrdering ordering;
  if (!ParseKktOrdering(kkt_ordering, &ordering)) {
    *error = "kkt_ordering = '" + kkt_ordering +
             "': expected primal_first, matched_pairs or amd";
    return false;
  }
  if (!(std::isfinite(relaxation_per_barrier) &&
        relaxation_per_barrier >= 0.0)) {
    return Fail("relaxation_per_barrier",
                relaxation_per_barrier,
                "0 <= relaxation_per_barrier",
                error);
  }
  if (!(relaxation_reduction > 0.0 && relaxation_reduction < 1.0)) {
    return Fail("relaxation_reduction",
                relaxation_reduction,
                "0 < relaxation_reduction < 1",
                error);
  }
  if (!(std::isfinite(initial_penalty) && initial_penalty > 0.0)) {
    return Fail(
        "initial_penalty", initial_penalty, "0 < initial_penalty", error);
  }
  if (!(std::isfinite(max_penalty) && max_penalty >= initial_penalty)) {
    return Fail(
        "max_penalty", max_penalty, "initial_penalty <= max_penalty", error);
  }
  if (!(penalty_growth >= 1.0 && std::isfinite(penalty_growth))) {
    return Fail("penalty_growth", penalty_growth, "1 <= penalty_growth", error);
  }
  if (!(stall_ratio > 0.0 && stall_ratio < 1.0)) {
    return Fail("stall_ratio", stall_ratio, "0 < stall_ratio < 1", error);
  }
  if (!(smoothing_floor > 0.0 && std::isfinite(smoothing_floor))) {
    return Fail(
        "smoothing_floor", smoothing_floor, "0 < smoothing_floor", error);
  }
  if (max_backoffs < 0) {
    return Fail("max_backoffs", max_backoffs, "0 <= max_backoffs", error);
  }
  if (max_polish_stages < 1) {
    return Fail("max_polish_stages",
                max_polish_stages,
                "1 <= max_polish_stages",
                error);
  }
  if (max_restarts < 0) {
    return Fail("max_restarts", max_restarts, "0 <= max_restarts", error);
  }
  if (!(restart_relaxation > 0.0 && std::isfinite(restart_relaxation))) {
    return Fail("restart_relaxation",
                restart_relaxation,
                "0 < restart_relaxation",
                error);
  }
  if (!(restart_gain >= 0.0 && std::isfinite(restart_gain))) {
    return Fail("restart_gain", restart_gain, "0 <= restart_gain", error);
  }
  if (max_iterations_per_stage < 1) {
    return Fail("max_iterations_per_stage",
                max_iterations_per_stage,
                "1 <= max_iterations_per_stage",
                error);
  }
  if (!(feasibility_tolerance > 0.0)) {
    return Fail("feasibility_tolerance",
                feasibility_tolerance,
                "0 < feasibility_tolerance",
                error);
  }
  if (!(cost_change_tolerance > 0.0)) {
    return Fail("cost_change_tolerance",
                cost_change_tolerance,
                "0 < cost_change_tolerance",
                error);
  }
  if (!(stage_iterations_per_knot >= 0.0 &&
        std::isfinite(stage_iterations_per_knot))) {
    return Fail("stage_iterations_per_knot",
                stage_iterations_per_knot,
                "0 <= stage_iterations_per_knot",
                error);
  }
  if (!(stage_function_tolerance > 0.0 && stage_function_tolerance < 1.0)) {
    return Fail("stage_function_tolerance",
                stage_function_tolerance,
                "0 < stage_function_tolerance < 1",
                error);
  }
  if (!(intermediate_function_tolerance >= 0.0 &&
        intermediate_function_tolerance < 1.0)) {
    return Fail("intermediate_function_tolerance",
                intermediate_function_tolerance,
                "0 <= intermediate_function_tolerance < 1",
                error);
  }
  if (mesh_continuation_knots < 0) {
    return Fail("mesh_continuation_knots",
                mesh_continuation_knots,
                "0 <= mesh_continuation_knots",
                error);
  }
  if (!(mesh_coarsening > 0.0 && mesh_coarsening < 1.0)) {
    return Fail(
        "mesh_coarsening", mesh_coarsening, "0 < mesh_coarsening < 1", error);
  }
  if (!(mesh_initial_relaxation > 0.0 &&
        std::isfinite(mesh_initial_relaxation))) {
    return Fail("mesh_initial_relaxation",
                mesh_initial_relaxation,
                "0 < mesh_initial_relaxation",
                error);
  }
  if (num_threads < 1) {
    return Fail("num_threads", num_threads, "1 <= num_threads", error);
  }
  return true;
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
