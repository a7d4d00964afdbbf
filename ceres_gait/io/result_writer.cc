#include "ceres_gait/io/result_writer.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/io/atomic_file.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/transcription/metrics.h"
#include "nlohmann/json.hpp"

namespace ceres_gait {
namespace {

using nlohmann::json;

json Number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

json Row(const double* values, int size) {
  json row = json::array();
  for (int i = 0; i < size; ++i) row.push_back(Number(values[i]));
  return row;
}

json ViolationJson(const GroupViolation& violation) {
  return {{"max", Number(violation.max_violation)}, {"knot", violation.knot}};
}

json StageJson(const HomotopyStage& stage) {
  return {{"index", stage.index},
          {"relaxation", stage.relaxation},
          {"penalty", stage.penalty},
          {"ceres_iterations", stage.ceres_iterations},
          {"ceres_termination", stage.ceres_termination},
          {"objective", Number(stage.objective)},
          {"gradient_max_norm", Number(stage.gradient_max_norm)},
          {"dynamics_defect", ViolationJson(stage.dynamics)},
          {"boundary_defect", ViolationJson(stage.boundary)},
          {"limit_violation", ViolationJson(stage.limits)},
          {"friction_violation", ViolationJson(stage.friction)},
          {"backed_off", stage.backed_off},
          {"contact_residual", ViolationJson(stage.contact_residual)},
          {"complementarity_violation", ViolationJson(stage.complementarity)},
          {"time_s", stage.time_in_seconds}};
}

json GaitJson(const GaitAnalysis& gait) {
  json stances = json::array();
  for (const Stance& stance : gait.stances) {
    stances.push_back({{"contact", stance.contact},
                       {"start_time", stance.start_time},
                       {"duration", stance.duration},
                       {"peak_force", Number(stance.peak_force)},
                       {"humps", stance.humps}});
  }
  json schedule = json::array();
  for (const std::vector<bool>& row : gait.in_contact) {
    std::string line;
    for (bool on : row) line += on ? '#' : '.';
    schedule.push_back(line);
  }
  return {{"label", gait.label},
          {"stride_time", gait.stride_time},
          {"double_support_fraction", gait.double_support_fraction},
          {"flight_fraction", gait.flight_fraction},
          {"duty_factors", gait.duty_factors},
          {"max_humps", gait.max_humps},
          {"footfall_order", gait.footfall_order},
          {"alternating", gait.alternating},
          {"stances", stances},
          {"contact_schedule", schedule}};
}

}  // namespace

std::string ResultJson(const GaitProblem& problem,
                       const HomotopySummary& summary,
                       const std::string& start,
                       const std::vector<StartRecord>& starts) {
  const Trajectory& trajectory = problem.trajectory();
  const ModelDescription& model = problem.model();
  const ProblemSpec& spec = problem.spec();
  json root;
  AddProvenance(&root);
  root["problem"] = json::parse(ProblemSpecToJson(spec));
  json parameters = model.default_parameters;
  for (const auto& [name, value] : spec.model_parameters) {
    parameters[name] = value;
  }
  json continuous = json::array();
  for (size_t i = 0; i < model.coordinates.size(); ++i) {
    if (problem.continuous_coordinates()[i]) {
      continuous.push_back(model.coordinates[i]);
    }
  }
  root["model"] = {{"name", model.name},
                   {"parameters", parameters},
                   {"coordinates", model.coordinates},
                   {"inputs", model.inputs},
                   {"contact_forces", model.contact_forces},
                   {"continuous_coordinates", continuous}};
  root["scheme"] = ToString(spec.scheme);
  root["knots"] = trajectory.num_knots();
  root["h"] = trajectory.h_value();
  root["usable"] = summary.IsSolutionUsable();
  root["message"] = summary.message;
  root["failed_constraint"] = summary.failed_constraint;
  root["termination"] = ToString(summary.termination);
  root["start"] = start;
  json start_list = json::array();
  for (const StartRecord& record : starts) {
    start_list.push_back({{"description", record.description},
                          {"scheme_path", record.scheme_path},
                          {"usable", record.usable},
                          {"objective", Number(record.objective)},
                          {"time_s", record.time_in_seconds},
                          {"gait", record.gait_label}});
  }
  root["starts"] = start_list;

  // Violations of the returned point (HomotopySummary::final_point); null
  // when nothing was solved.
  const bool solved = !summary.stages.empty();
  const HomotopyStage& point = summary.final_point;
  const auto measured = [solved](double value) {
    return solved ? Number(value) : json(nullptr);
  };
  json metrics;
  const WorkQuadrature quadrature = ResolvedWorkQuadrature(spec);
  metrics["positive_work"] =
      Number(PositiveWork(trajectory, model.motor_coordinates, quadrature));
  metrics["work_quadrature"] = ToString(quadrature);
  // The other rule, for comparison (equal when the power keeps its sign).
  const WorkQuadrature other = quadrature == WorkQuadrature::kDisplacement
                                   ? WorkQuadrature::kTrapezoidalPower
                                   : WorkQuadrature::kDisplacement;
  metrics[std::string("positive_work_") + ToString(other)] =
      Number(PositiveWork(trajectory, model.motor_coordinates, other));
  metrics["cost_of_transport"] = nullptr;
  if (spec.half_stride || spec.full_stride) {
    // W / (x_N - x_1), eq. 15, recomputed from the solution.
    const double distance = problem.Distance();
    metrics["distance"] = Number(distance);
    metrics["stride_time"] = Number(
        trajectory.time(trajectory.num_knots() - 1) - trajectory.time(0));
    metrics["speed"] = spec.speed;
    if (distance > 0.0) {
      metrics["cost_of_transport"] =
          Number(PositiveWork(trajectory, model.motor_coordinates, quadrature) /
                 distance);
    }
  }
  if (spec.cost == "positive_work") {
    // What the smoothed cost adds to the exact W at the final smoothing.
    metrics["positive_work_smoothing_bias"] =
        Number(SmoothedPositiveWork(trajectory,
                                    model.motor_coordinates,
                                    quadrature,
                                    problem.smoothing()) -
               PositiveWork(trajectory, model.motor_coordinates, quadrature));
  }
  metrics["max_dynamics_defect"] = measured(point.dynamics.max_violation);
  metrics["max_boundary_defect"] = measured(point.boundary.max_violation);
  metrics["max_limit_violation"] = measured(point.limits.max_violation);
  metrics["max_friction_violation"] = measured(point.friction.max_violation);
  metrics["max_complementarity_violation"] =
      measured(point.complementarity.max_violation);
  metrics["solve_time_s"] = summary.total_time_in_seconds;
  metrics["ceres_iterations"] = summary.total_ceres_iterations;
  metrics["method"] = summary.method;
  if (!summary.method_fallback.empty()) {
    metrics["method_fallback"] = summary.method_fallback;
  }
  metrics["homotopy_stages"] = summary.stages.size();
  metrics["backoffs"] = summary.num_backoffs;
  metrics["final_relaxation"] = measured(point.relaxation);
  metrics["final_objective_change"] = Number(summary.final_objective_change);
  root["metrics"] = metrics;
  root["gait"] = GaitJson(AnalyseGait(problem));

  json stages = json::array();
  for (const HomotopyStage& stage : summary.stages) {
    stages.push_back(StageJson(stage));
  }
  root["stages"] = stages;

  const int n = trajectory.num_coordinates();
  const int nu = trajectory.num_inputs();
  const int nc = trajectory.num_contact_forces();
  const std::vector<double> energies = problem.Energies();
  json t = json::array(), q = json::array(), qd = json::array(),
       tau = json::array(), lambda = json::array(), energy = json::array();
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    t.push_back(trajectory.time(k));
    q.push_back(Row(trajectory.q(k), n));
    qd.push_back(Row(trajectory.qd(k), n));
    std::vector<double> tau_k(nu), lambda_k(nc);
    if (problem.InputsAt(k, tau_k.data(), lambda_k.data())) {
      tau.push_back(Row(tau_k.data(), nu));
    } else {
      tau.push_back(json(std::vector<std::nullptr_t>(nu, nullptr)));
      std::copy(
          trajectory.lambda(k), trajectory.lambda(k) + nc, lambda_k.begin());
    }
    lambda.push_back(Row(lambda_k.data(), nc));
    energy.push_back(Number(energies[k]));
  }
  root["trajectory"] = {{"t", t},
                        {"q", q},
                        {"qd", qd},
                        {"tau", tau},
                        {"lambda", lambda},
                        {"energy", energy}};
  return root.dump(1) + "\n";
}

std::string GaitAnalysisJson(const GaitAnalysis& gait) {
  return GaitJson(gait).dump();
}

std::string TrajectoryCsv(const GaitProblem& problem) {
  const Trajectory& trajectory = problem.trajectory();
  const ModelDescription& model = problem.model();
  std::ostringstream csv;
  csv.precision(17);
  csv << "t";
  for (const std::string& name : model.coordinates) csv << ",q:" << name;
  for (const std::string& name : model.coordinates) csv << ",qd:" << name;
  for (const std::string& name : model.inputs) csv << ",tau:" << name;
  for (const std::string& name : model.contact_forces) {
    csv << ",lambda:" << name;
  }
  csv << ",energy\n";
  const std::vector<double> energies = problem.Energies();
  for (int k = 0; k < trajectory.num_knots(); ++k) {
    csv << trajectory.time(k);
    for (int i = 0; i < trajectory.num_coordinates(); ++i) {
      csv << "," << trajectory.q(k)[i];
    }
    for (int i = 0; i < trajectory.num_coordinates(); ++i) {
      csv << "," << trajectory.qd(k)[i];
    }
    std::vector<double> tau(trajectory.num_inputs());
    std::vector<double> lambda(
        trajectory.lambda(k),
        trajectory.lambda(k) + trajectory.num_contact_forces());
    const bool has_inputs = problem.InputsAt(k, tau.data(), lambda.data());
    for (double value : tau) {
      if (has_inputs) {
        csv << "," << value;
      } else {
        csv << ",nan";
      }
    }
    for (double value : lambda) csv << "," << value;
    csv << "," << energies[k] << "\n";
  }
  return csv.str();
}

bool WriteResult(const GaitProblem& problem,
                 const HomotopySummary& summary,
                 const std::string& output_dir,
                 std::string* error,
                 const std::string& start,
                 const std::vector<StartRecord>& starts) {
  // Render both files before touching the disk.
  const std::string result = ResultJson(problem, summary, start, starts);
  const std::string csv = TrajectoryCsv(problem);
  if (!MakeDirectories(output_dir, error)) return false;
  const std::vector<FileText> files = {{output_dir + "/trajectory.csv", csv},
                                       {output_dir + "/result.json", result}};
  return WriteFilesAtomically(files, error);
}

}  // namespace ceres_gait
