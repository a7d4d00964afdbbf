// The ceres_gait binary as a child process the reliability tests control:
// started through /bin/sh (so that a test can set a ulimit first), its
// output in a log file, watched until a file appears, killed with SIGKILL.
#ifndef CERES_GAIT_TESTS_CLI_TOOL_PROCESS_H_
#define CERES_GAIT_TESTS_CLI_TOOL_PROCESS_H_

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

namespace ceres_gait {

// The binary the tests run (CERES_GAIT_BINARY, set by tests/CMakeLists.txt).
inline std::string ToolBinary() {
  const char* binary = std::getenv("CERES_GAIT_BINARY");
  return binary == nullptr ? std::string() : std::string(binary);
}

inline std::string ReadText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

class ToolProcess {
 public:
  // Runs `shell_prefix exec BINARY arguments >log 2>&1` in /bin/sh; `exec`
  // makes the binary the child itself, so that Kill reaches it.
  ToolProcess(const std::string& arguments,
              const std::string& log,
              const std::string& shell_prefix = "")
      : log_(log) {
    const std::string command = shell_prefix + " exec " + ToolBinary() + " " +
                                arguments + " >" + log + " 2>&1";
    pid_ = fork();
    if (pid_ == 0) {
      execl(
          "/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ToolProcess(const ToolProcess&) = delete;
  ToolProcess& operator=(const ToolProcess&) = delete;
  ~ToolProcess() {
    if (!finished_) Kill();
  }

  // Polls every 10 ms until `condition` holds (true) or the process ends
  // (false, unless the condition holds then).
  bool WaitFor(const std::function<bool()>& condition) {
    while (!condition()) {
      if (Finished()) return condition();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // Waits up to `seconds` for the end; true when it ended.
  bool WaitAtMost(double seconds) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (Finished()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return Finished();
  }

  void Kill() {
    if (finished_) return;
    kill(pid_, SIGKILL);
    Reap(0);
  }

  // The exit code once ended; -signal when killed by a signal.
  int Wait() {
    if (!finished_) Reap(0);
    return exit_code_;
  }

  std::string Output() const { return ReadText(log_); }

 private:
  bool Finished() {
    if (!finished_) Reap(WNOHANG);
    return finished_;
  }
  void Reap(int options) {
    int status = 0;
    if (waitpid(pid_, &status, options) != pid_) return;
    finished_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }

  std::string log_;
  pid_t pid_ = -1;
  bool finished_ = false;
  int exit_code_ = -1;
};

struct ToolResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs the binary to its end.
inline ToolResult RunToEnd(const std::string& arguments,
                           const std::string& log,
                           const std::string& shell_prefix = "") {
  ToolProcess process(arguments, log, shell_prefix);
  ToolResult result;
  result.exit_code = process.Wait();
  result.output = process.Output();
  return result;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_CLI_TOOL_PROCESS_H_
