// Stopping a long command cleanly on SIGINT or SIGTERM.
//
// InstallStopHandlers makes the first SIGINT or SIGTERM only set a flag
// (async-signal-safe: a lock-free atomic), also where the process inherited
// SIGINT ignored, as a job started in the background of a script does. The
// solvers poll the flag (HomotopyOptions::stop_requested): the running Ceres
// solve is aborted, the best point so far is written marked usable: false
// with message "interrupted", and the command exits 3. A second signal
// ends the process at once (the handler resets itself); files are written
// atomically, so none is left half-written either way.
#ifndef CERES_GAIT_APPS_CERES_GAIT_INTERRUPT_H_
#define CERES_GAIT_APPS_CERES_GAIT_INTERRUPT_H_

#include <atomic>
#include <stdexcept>
#include <string>

namespace ceres_gait {
namespace cli {

// Installs the handlers of SIGINT and SIGTERM.
void InstallStopHandlers();

// The flag the handlers set, for HomotopyOptions::stop_requested.
const std::atomic<bool>* StopFlag();

// True once SIGINT or SIGTERM has arrived.
bool StopRequested();

// Thrown by a callback that ends a solve without a stop hook of its own
// (refine's checkpoint, after the checkpoint is written).
// Its message says what was kept.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& message)
      : std::runtime_error(message) {}
};

}  // namespace cli
}  // namespace ceres_gait

#endif  // CERES_GAIT_APPS_CERES_GAIT_INTERRUPT_H_
