// The IPOPT peer of the homotopy solver (bench/ipopt_gait_solver.h): a thin
// Ipopt::TNLP adapter over the library's GaitNlp
// (ceres_gait/transcription/gait_nlp.h, which reads the NLP off the built
// GaitProblem), IPOPT's options, and the solve of one epsilon stage inside
// the library's stage loop (ceres_gait/homotopy/relaxation_stages.h), which
// the library's interior point runs too. The adapter keeps the primal-dual
// point between stages (IPOPT's warm start).
#include "bench/ipopt_gait_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <sstream>
#include <utility>

#include "IpIpoptApplication.hpp"
#include "IpRegOptions.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"
#include "ceres_gait/homotopy/relaxation_stages.h"
#include "ceres_gait/numerics/seconds_since.h"
#include "ceres_gait/transcription/gait_nlp.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/trajectory.h"

namespace ceres_gait {
namespace {

GaitNlpOptions NlpOptionsOf(const IpoptPeerOptions& options) {
  GaitNlpOptions nlp;
  nlp.cost_formulation = options.cost_formulation;
  nlp.slack_margin = options.slack_margin;
  nlp.hessian_step = options.hessian_step;
  nlp.hessian_differences = options.hessian_differences;
  nlp.own_block_hessians = options.own_block_hessians;
  return nlp;
}

// GaitNlp as an Ipopt::TNLP; the bound multipliers and row multipliers of
// the last solve are the next solve's warm start.
class GaitTnlp final : public Ipopt::TNLP {
 public:
  GaitTnlp(const IpoptPeerOptions& options, GaitProblem* problem)
      : nlp_(NlpOptionsOf(options), problem),
        exact_hessian_(options.exact_hessian) {}

  bool Build(std::string* error) {
    if (!nlp_.Build(error)) return false;
    z_lower_.assign(nlp_.num_variables(), 0.0);
    z_upper_.assign(nlp_.num_variables(), 0.0);
    multipliers_.assign(nlp_.num_rows(), 0.0);
    return true;
  }
  GaitNlp& nlp() { return nlp_; }
  bool finalized() const { return finalized_; }
  void ResetFinalized() { finalized_ = false; }

  bool get_nlp_info(Ipopt::Index& n,
                    Ipopt::Index& m,
                    Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_rows();
    nnz_jac_g = nlp_.num_jacobian_nonzeros();
    nnz_h_lag = exact_hessian_ ? nlp_.num_hessian_nonzeros() : 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index /*n*/,
                       Ipopt::Number* x_l,
                       Ipopt::Number* x_u,
                       Ipopt::Index /*m*/,
                       Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    nlp_.Bounds(x_l, x_u, g_l, g_u);
    return true;
  }
  bool get_starting_point(Ipopt::Index /*n*/,
                          bool init_x,
                          Ipopt::Number* x,
                          bool init_z,
                          Ipopt::Number* z_L,
                          Ipopt::Number* z_U,
                          Ipopt::Index /*m*/,
                          bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) nlp_.StartingPoint(x);
    if (init_z) {
      std::copy(z_lower_.begin(), z_lower_.end(), z_L);
      std::copy(z_upper_.begin(), z_upper_.end(), z_U);
    }
    if (init_lambda) {
      std::copy(multipliers_.begin(), multipliers_.end(), lambda);
    }
    return true;
  }
  bool eval_f(Ipopt::Index /*n*/,
              const Ipopt::Number* x,
              bool /*new_x*/,
              Ipopt::Number& obj_value) override {
    return nlp_.Objective(x, &obj_value);
  }
  bool eval_grad_f(Ipopt::Index /*n*/,
                   const Ipopt::Number* x,
                   bool /*new_x*/,
                   Ipopt::Number* grad_f) override {
    return nlp_.Gradient(x, grad_f);
  }
  bool eval_g(Ipopt::Index /*n*/,
              const Ipopt::Number* x,
              bool /*new_x*/,
              Ipopt::Index /*m*/,
              Ipopt::Number* g) override {
    return nlp_.Rows(x, g);
  }
  bool eval_jac_g(Ipopt::Index /*n*/,
                  const Ipopt::Number* x,
                  bool /*new_x*/,
                  Ipopt::Index /*m*/,
                  Ipopt::Index /*nele_jac*/,
                  Ipopt::Index* iRow,
                  Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.JacobianStructure(iRow, jCol);
      return true;
    }
    return nlp_.JacobianValues(x, values);
  }
  bool eval_h(Ipopt::Index /*n*/,
              const Ipopt::Number* x,
              bool /*new_x*/,
              Ipopt::Number obj_factor,
              Ipopt::Index /*m*/,
              const Ipopt::Number* lambda,
              bool /*new_lambda*/,
              Ipopt::Index /*nele_hess*/,
              Ipopt::Index* iRow,
              Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (!exact_hessian_) return false;
    if (values == nullptr) {
      nlp_.HessianStructure(iRow, jCol);
      return true;
    }
    return nlp_.HessianValues(x, obj_factor, lambda, values);
  }
  void finalize_solution(Ipopt::SolverReturn /*status*/,
                         Ipopt::Index n,
                         const Ipopt::Number* x,
                         const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U,
                         Ipopt::Index m,
                         const Ipopt::Number* /*g*/,
                         const Ipopt::Number* lambda,
                         Ipopt::Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    finalized_ = true;
    if (z_L != nullptr) std::copy(z_L, z_L + n, z_lower_.begin());
    if (z_U != nullptr) std::copy(z_U, z_U + n, z_upper_.begin());
    if (lambda != nullptr) std::copy(lambda, lambda + m, multipliers_.begin());
    nlp_.FinalizeSolution(x);
  }

 private:
  GaitNlp nlp_;
  bool exact_hessian_;
  std::vector<double> z_lower_, z_upper_, multipliers_;
  bool finalized_ = false;
};

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

bool Converged(Ipopt::ApplicationReturnStatus status) {
  return status == Ipopt::Solve_Succeeded ||
         status == Ipopt::Solved_To_Acceptable_Level;
}

void SetOptions(const IpoptPeerOptions& options, Ipopt::OptionsList* list) {
  list->SetIntegerValue("print_level", options.print_level);
  list->SetStringValue("sb", "yes");  // no banner
  list->SetStringValue("linear_solver", "mumps");
  list->SetNumericValue("tol", options.tolerance);
  list->SetNumericValue("constr_viol_tol",
                        options.constraint_violation_tolerance);
  list->SetIntegerValue("max_iter", options.max_iterations_per_stage);
  list->SetStringValue("mu_strategy", options.mu_strategy);
  if (options.exact_hessian) {
    list->SetStringValue("hessian_approximation", "exact");
  } else {
    list->SetStringValue("hessian_approximation", "limited-memory");
    list->SetIntegerValue("limited_memory_max_history",
                          options.limited_memory_max_history);
  }
}

// options.ipopt_options, each as its registered type. False with *error on
// an unknown name or a value IPOPT refuses.
bool SetExtraOptions(const IpoptPeerOptions& options,
                     Ipopt::IpoptApplication* app,
                     std::string* error) {
  for (const auto& [name, value] : options.ipopt_options) {
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option =
        app->RegOptions()->GetOption(name);
    if (!Ipopt::IsValid(option)) {
      *error = "unknown IPOPT option '" + name + "'";
      return false;
    }
    bool ok = false;
    char* end = nullptr;
    switch (option->Type()) {
      case Ipopt::OT_Number: {
        const double number = std::strtod(value.c_str(), &end);
        ok = !value.empty() && *end == '\0' &&
             app->Options()->SetNumericValue(name, number);
        break;
      }
      case Ipopt::OT_Integer: {
        const long integer = std::strtol(value.c_str(), &end, 10);
        ok = !value.empty() && *end == '\0' &&
             app->Options()->SetIntegerValue(name, static_cast<int>(integer));
        break;
      }
      default:
        ok = app->Options()->SetStringValue(name, value);
        break;
    }
    if (!ok) {
      *error = "IPOPT option " + name + " = '" + value + "' is not valid";
      return false;
    }
  }
  return true;
}

void SetWarmStartOptions(const IpoptPeerOptions& options,
                         Ipopt::OptionsList* list) {
  list->SetStringValue("warm_start_init_point", "yes");
  list->SetNumericValue("warm_start_bound_push", options.warm_start_bound_push);
  list->SetNumericValue("warm_start_bound_frac", options.warm_start_bound_push);
  list->SetNumericValue("warm_start_slack_bound_push",
                        options.warm_start_bound_push);
  list->SetNumericValue("warm_start_slack_bound_frac",
                        options.warm_start_bound_push);
  list->SetNumericValue("warm_start_mult_bound_push",
                        options.warm_start_mult_bound_push);
  list->SetNumericValue("mu_init", options.warm_start_mu_init);
}

void Solve(const IpoptPeerOptions& options,
           GaitProblem* problem,
           IpoptPeerSummary* summary) {
  const HomotopyOptions& homotopy = problem->spec().homotopy;
  summary->message = RelaxationScheduleError(homotopy);
  if (!summary->message.empty()) return;
  Ipopt::SmartPtr<GaitTnlp> tnlp = new GaitTnlp(options, problem);
  std::string error;
  if (!tnlp->Build(&error)) {
    summary->message = "cannot build the NLP: " + error;
    return;
  }
  GaitNlp* nlp = &tnlp->nlp();
  summary->num_variables = nlp->num_variables();
  summary->num_fixed_variables = nlp->num_held();
  summary->num_constraints = nlp->num_rows();
  summary->num_jacobian_nonzeros = nlp->num_jacobian_nonzeros();
  summary->num_work_slacks = nlp->num_work_slacks();
  const bool slack = options.cost_formulation == "slack";

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  SetOptions(options, Ipopt::GetRawPtr(app->Options()));
  if (!SetExtraOptions(options, Ipopt::GetRawPtr(app), &error)) {
    summary->message = error;
    return;
  }
  // An empty file name: no ipopt.opt is read.
  Ipopt::ApplicationReturnStatus status = app->Initialize(std::string());
  if (status != Ipopt::Solve_Succeeded) {
    summary->message =
        std::string("IPOPT Initialize failed: ") + StatusName(status);
    return;
  }

  // The library's stages and stage loop (relaxation_stages.h), one IPOPT
  // solve per epsilon of the schedule (IPOPT's barrier cannot carry epsilon
  // down with it), each warm-started from the last.
  RelaxationPlanOptions plan_options;
  plan_options.smoothing_floor = slack ? 0.0 : options.smoothing_hold;
  plan_options.hold_time_step_in_first_stage =
      options.hold_time_step_in_first_stage;
  const std::vector<RelaxationStage> plan =
      PlanRelaxationStages(homotopy, plan_options);
  const auto solve = [&](int index, const RelaxationStage& planned) {
    const auto stage_start = std::chrono::steady_clock::now();
    if (index == 1) {
      SetWarmStartOptions(options, Ipopt::GetRawPtr(app->Options()));
      SetExtraOptions(options, Ipopt::GetRawPtr(app), &error);  // they win
    }
    tnlp->ResetFinalized();
    status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));

    IpoptPeerStage stage;
    stage.relaxation = planned.relaxation;
    stage.smoothing = slack ? 0.0 : planned.smoothing;
    stage.status = StatusName(status);
    if (Ipopt::IsValid(app->Statistics())) {
      stage.iterations = app->Statistics()->IterationCount();
    }
    summary->iterations += stage.iterations;
    stage.objective = problem->Objective();
    std::string failed;
    stage.max_violation =
        MeasureViolation(*problem, homotopy.feasibility_tolerance, &failed);
    stage.time_s = SecondsSince(stage_start);
    summary->stage_reports.push_back(stage);
    summary->stages = index + 1;
    char line[128];
    if (slack) {
      std::snprintf(line,
                    sizeof(line),
                    "IPOPT %s at epsilon %.1e (slack work cost)",
                    stage.status.c_str(),
                    planned.relaxation);
    } else {
      std::snprintf(line,
                    sizeof(line),
                    "IPOPT %s at epsilon %.1e, smoothing %.1e",
                    stage.status.c_str(),
                    planned.relaxation,
                    stage.smoothing);
    }
    summary->message = line;
    if (!tnlp->finalized()) {
      summary->message += " (no solution returned; stopped)";
      if (!nlp->evaluation_error().empty()) {
        summary->message +=
            "; last evaluation error: " + nlp->evaluation_error();
      }
      return false;
    }
    if (!problem->trajectory().AllFinite()) {
      summary->message += " (non-finite point; stopped)";
      return false;
    }
    return true;
  };
  RunRelaxationStages(plan, nlp, problem, solve);
  summary->function_evaluations = nlp->function_evaluations();
  summary->jacobian_evaluations = nlp->jacobian_evaluations();
  summary->hessian_evaluations = nlp->hessian_evaluations();
  summary->evaluation_time_s = nlp->evaluation_time();

  summary->objective = problem->Objective();
  summary->max_violation = MeasureViolation(
      *problem, homotopy.feasibility_tolerance, &summary->failed_constraint);
  const bool final_stage = summary->stages == static_cast<int>(plan.size());
  summary->usable = final_stage && tnlp->finalized() && Converged(status) &&
                    summary->failed_constraint.empty() &&
                    problem->trajectory().AllFinite();
  if (!summary->failed_constraint.empty()) {
    summary->message += "; not usable: " + summary->failed_constraint;
  }
}

}  // namespace

std::string IpoptPeerSummary::FullReport() const {
  std::ostringstream report;
  char line[256];
  for (size_t s = 0; s < stage_reports.size(); ++s) {
    const IpoptPeerStage& stage = stage_reports[s];
    std::snprintf(line,
                  sizeof(line),
                  "stage %2zu  eps %8.1e  delta %8.1e  iters %5d %-28s "
                  "objective %11.4e  violation %8.1e  %7.3f s\n",
                  s,
                  stage.relaxation,
                  stage.smoothing,
                  stage.iterations,
                  stage.status.c_str(),
                  stage.objective,
                  stage.max_violation,
                  stage.time_s);
    report << line;
  }
  std::snprintf(line,
                sizeof(line),
                "IPOPT peer: %d stages, %d iterations, %d g / %d jac / %d "
                "hess evaluations, %.3f s (%.3f s in callbacks), %s\n",
                stages,
                iterations,
                function_evaluations,
                jacobian_evaluations,
                hessian_evaluations,
                time_s,
                evaluation_time_s,
                usable ? "usable" : "NOT usable");
  report << line << message << "\n";
  return report.str();
}

void SolveWithIpopt(const IpoptPeerOptions& options,
                    GaitProblem* problem,
                    IpoptPeerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *summary = IpoptPeerSummary();
  try {
    Solve(options, problem, summary);
  } catch (const Ipopt::IpoptException& exception) {
    summary->usable = false;
    summary->message = "IPOPT exception: " + exception.Message();
  } catch (const std::exception& exception) {
    summary->usable = false;
    summary->message = std::string("exception: ") + exception.what();
  } catch (...) {
    summary->usable = false;
    summary->message = "unknown exception";
  }
  summary->time_s = SecondsSince(start);
}

}  // namespace ceres_gait
