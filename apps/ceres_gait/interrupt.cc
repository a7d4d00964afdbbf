#include "apps/ceres_gait/interrupt.h"

#include <signal.h>

namespace ceres_gait {
namespace cli {
namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free,
              "the signal handler needs a lock-free flag");

extern "C" void HandleStopSignal(int /*signal*/) { stop_requested = true; }

}  // namespace

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  // A second signal takes the default action: the process ends.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>* StopFlag() { return &stop_requested; }

bool StopRequested() { return stop_requested.load(); }

}  // namespace cli
}  // namespace ceres_gait
