#include "apps/ceres_gait/last_resort.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

namespace ceres_gait {
namespace cli {
namespace {

// What an exception says, for the one-line message.
std::string Describe(const std::exception_ptr& exception) {
  if (!exception) return "terminated without an exception";
  try {
    std::rethrow_exception(exception);
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& caught) {
    return caught.what();
  } catch (...) {
    return "unknown exception";
  }
}

void Report(const std::string& what) {
  std::fprintf(stderr, "ceres_gait: unexpected error: %s\n", what.c_str());
  std::fflush(stderr);
}

// std::terminate's handler: an exception escaping a thread, or a noexcept
// function, ends here.
[[noreturn]] void TerminateWithMessage() {
  Report(Describe(std::current_exception()));
  _exit(kRuntimeFailure);
}

}  // namespace

int RunWithLastResort(const std::function<int()>& command) {
  std::set_terminate(TerminateWithMessage);
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    return command();
  } catch (...) {
    Report(Describe(std::current_exception()));
    return kRuntimeFailure;
  }
}

}  // namespace cli
}  // namespace ceres_gait
