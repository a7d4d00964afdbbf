// The last resort of the ceres_gait command: nothing that goes wrong ends the
// process with an abort. An exception that escapes the command (or a thread
// it runs) becomes one line on stderr and exit code 3 (runtime failure); a
// file-size limit (ulimit -f) makes writes fail with an error instead of
// killing the process with SIGXFSZ.
#ifndef CERES_GAIT_APPS_CERES_GAIT_LAST_RESORT_H_
#define CERES_GAIT_APPS_CERES_GAIT_LAST_RESORT_H_

#include <functional>

namespace ceres_gait {
namespace cli {

// The exit code of a runtime failure (I/O, interrupted, unexpected).
constexpr int kRuntimeFailure = 3;

// Runs `command` and returns its exit code, or kRuntimeFailure with a message
// when an exception escapes it. Installs the terminate handler and ignores
// SIGXFSZ first.
int RunWithLastResort(const std::function<int()>& command);

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_LAST_RESORT_H_
