#include "apps/ceres_gait/progress.h"

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

#include "glog/logging.h"

namespace ceres_gait {
namespace cli {
namespace {

// Prints the stage lines; shared by every solve of the process.
class StagePrinter {
 public:
  void Print(const HomotopyProgress& progress) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!header_printed_) {
      std::fprintf(stderr,
                   "%-24s %6s %5s %8s %5s %11s %9s %10s\n",
                   "solve",
                   "knots",
                   "stage",
                   "epsilon",
                   "iters",
                   "objective",
                   "violation",
                   "time [s]");
      header_printed_ = true;
    }
    std::string label = progress.label;
    label.erase(0, label.find_first_not_of(' '));
    std::fprintf(stderr,
                 "%-24s %6d %5d %8.1e %5d %11.4e %9.1e %10.3f%s\n",
                 label.empty() ? "-" : label.c_str(),
                 progress.num_knots,
                 progress.stage,
                 progress.relaxation,
                 progress.ceres_iterations,
                 progress.objective,
                 progress.worst_violation,
                 progress.time_in_seconds,
                 progress.backed_off ? "  back-off" : "");
  }

 private:
  std::mutex mutex_;
  bool header_printed_ = false;
};

std::atomic<int> num_hidden_warnings{0};

// Counts the warnings glog hands it (errors print on their own).
class WarningCounter : public google::LogSink {
 public:
  void send(google::LogSeverity severity,
            const char* /*full_filename*/,
            const char* /*base_filename*/,
            int /*line*/,
            const google::LogMessageTime& /*time*/,
            const char* /*message*/,
            size_t /*message_len*/) override {
    if (severity == google::GLOG_WARNING) ++num_hidden_warnings;
  }
};

}  // namespace

std::function<void(const HomotopyProgress&)> StageProgressToStderr() {
  static StagePrinter printer;
  return [](const HomotopyProgress& progress) { printer.Print(progress); };
}

void PrintOuterIteration(const ShootingSolution& iterate) {
  std::fprintf(stderr,
               "[outer %d] objective %.6g, max violation %.1e, %d "
               "iterations, %.1f s\n",
               iterate.outer_iterations,
               iterate.objective,
               iterate.max_violation,
               iterate.ceres_iterations,
               iterate.time_s);
}

void SetUpLogging(bool show_warnings) {
  if (show_warnings) {
    FLAGS_logtostderr = true;
    FLAGS_minloglevel = google::GLOG_INFO;
    return;
  }
  static WarningCounter counter;
  FLAGS_logtostderr = false;
  FLAGS_alsologtostderr = false;
  FLAGS_stderrthreshold = google::GLOG_ERROR;
  FLAGS_minloglevel = google::GLOG_WARNING;
  // No log files: the messages go to the counter and errors to stderr.
  for (google::LogSeverity severity : {google::GLOG_INFO,
                                       google::GLOG_WARNING,
                                       google::GLOG_ERROR,
                                       google::GLOG_FATAL}) {
    google::SetLogDestination(severity, "");
  }
  google::AddLogSink(&counter);
}

int NumHiddenWarnings() { return num_hidden_warnings.load(); }

}  // namespace cli
}  // namespace ceres_gait
