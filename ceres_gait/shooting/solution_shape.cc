// The shape check of a shooting solution (solution_shape.h).
#include "ceres_gait/shooting/solution_shape.h"

#include <cstddef>
#include <tuple>
#include <vector>

namespace ceres_gait {

bool CheckShootingSolutionShape(const ShootingSolution& solution,
                                int num_coordinates,
                                int num_inputs,
                                std::string* error) {
  const int m = solution.intervals_per_phase;
  if (solution.phases.empty() || m < 1) {
    *error = solution.phases.empty()
                 ? "phases: none"
                 : "intervals_per_phase: " + std::to_string(m) + ", need >= 1";
    return false;
  }
  const size_t num_rows = solution.phases.size() * static_cast<size_t>(m) + 1;
  if (solution.t.size() != num_rows) {
    *error = "t: " + std::to_string(solution.t.size()) + " rows, " +
             std::to_string(solution.phases.size()) + " phases of " +
             std::to_string(m) + " intervals have " + std::to_string(num_rows);
    return false;
  }
  // Each field, the rows it needs and their width.
  using Rows = std::vector<std::vector<double>>;
  for (const auto& [name, rows, needed, width] :
       {std::tuple<const char*, const Rows*, size_t, int>{
            "q", &solution.q, num_rows, num_coordinates},
        {"qd", &solution.qd, num_rows, num_coordinates},
        {"tau", &solution.tau, num_rows - 1, num_inputs},
        {"tau_end", &solution.tau_end, num_rows - 1, num_inputs}}) {
    if (rows->size() < needed) {
      *error = std::string(name) + ": " + std::to_string(rows->size()) +
               " rows, need " + std::to_string(needed);
      return false;
    }
    for (size_t k = 0; k < needed; ++k) {
      if ((*rows)[k].size() != static_cast<size_t>(width)) {
        *error = std::string(name) + "[" + std::to_string(k) +
                 "]: " + std::to_string((*rows)[k].size()) +
                 " values, the model has " + std::to_string(width);
        return false;
      }
    }
  }
  return true;
}

}  // namespace ceres_gait
