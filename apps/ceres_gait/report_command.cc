#include "apps/ceres_gait/report_command.h"

#include <iostream>

#include "apps/ceres_gait/plot_command.h"

namespace ceres_gait {
namespace cli {

std::vector<std::string> ReportCommandFor(const std::string& directory) {
  return {PythonInterpreter(),
          ScriptsDirectory() + "/report.py",
          "--prog=ceres_gait report",
          "--",
          directory};
}

int Report(const ParsedCommandLine& command_line) {
  const std::vector<std::string>& positional = command_line.positional;
  if (positional.size() != 1) {
    std::cerr << "ceres_gait: report takes exactly one DIR (got "
              << positional.size() << ")\n";
    return 2;
  }
  const std::vector<std::string> command = ReportCommandFor(positional[0]);
  const int status = RunCommand(command);
  if (status == 127) {
    std::cerr << "ceres_gait: report: cannot run " << command[0]
              << " (run scripts/setup.sh, or set CERES_GAIT_PYTHON)\n";
    return 2;
  }
  return status;
}

}  // namespace cli
}  // namespace ceres_gait
