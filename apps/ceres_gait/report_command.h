// `ceres_gait report DIR`: writes DIR/report.html, one self-contained page
// for a result, sweep or comparison directory (the table, the figures, the
// gait animation, the contact schedule and the provenance), by running
// scripts/report.py (see its docstring for what each kind of directory
// shows). The script and the interpreter are found as for `ceres_gait plot`
// (plot_command.h).
#ifndef CERES_GAIT_APPS_CERES_GAIT_REPORT_COMMAND_H_
#define CERES_GAIT_APPS_CERES_GAIT_REPORT_COMMAND_H_

#include <string>
#include <vector>

#include "apps/ceres_gait/flags.h"

namespace ceres_gait {
namespace cli {

// The argument vector (interpreter first) that writes the report of
// `directory`.
std::vector<std::string> ReportCommandFor(const std::string& directory);

// `report DIR`: the exit code (0 written, 2 with a one-line message on
// stderr when the arguments or the directory's files are wrong, nothing
// written; 1 when the page cannot be written).
int Report(const ParsedCommandLine& command_line);

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_REPORT_COMMAND_H_
