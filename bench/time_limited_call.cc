// A call run in a child process under a wall-time limit
// (time_limited_call.h).
#include "bench/time_limited_call.h"

#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace ceres_gait {
namespace {

// Writes all of `text` to fd (the child's end of the pipe).
void WriteAll(int fd, const std::string& text) {
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    written += static_cast<size_t>(n);
  }
}

}  // namespace

TimeLimitedOutcome CallWithTimeLimit(const std::function<std::string()>& call,
                                     double limit_s,
                                     std::string* output,
                                     double* elapsed_s) {
  output->clear();
  *elapsed_s = 0.0;
  int fds[2];
  if (pipe(fds) != 0) {
    *output = std::string("pipe: ") + std::strerror(errno);
    return TimeLimitedOutcome::kFailed;
  }
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = fork();
  if (child < 0) {
    *output = std::string("fork: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return TimeLimitedOutcome::kFailed;
  }
  if (child == 0) {
    close(fds[0]);
    WriteAll(fds[1], call());
    close(fds[1]);
    _exit(0);  // no static destructors or atexit handlers of the parent's
  }
  close(fds[1]);
  const auto elapsed = [&start]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
        .count();
  };
  bool timed_out = false;
  char buffer[65536];
  while (true) {
    const double remaining = limit_s - elapsed();
    if (remaining <= 0.0) {
      timed_out = true;
      break;
    }
    pollfd readable = {fds[0], POLLIN, 0};
    const int wait_ms = static_cast<int>(
        std::min(std::ceil(remaining * 1e3), 3.6e6));  // at most an hour
    const int ready = poll(&readable, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // timed out: the loop checks the limit
    const ssize_t n = read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file: the child has written everything
    output->append(buffer, static_cast<size_t>(n));
  }
  close(fds[0]);
  if (timed_out) kill(child, SIGKILL);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  *elapsed_s = elapsed();
  if (timed_out) {
    output->clear();
    return TimeLimitedOutcome::kTimedOut;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *output =
        WIFSIGNALED(status)
            ? "the child died of signal " + std::to_string(WTERMSIG(status))
            : "the child exited with " + std::to_string(WEXITSTATUS(status));
    return TimeLimitedOutcome::kFailed;
  }
  return TimeLimitedOutcome::kFinished;
}

}  // namespace ceres_gait
