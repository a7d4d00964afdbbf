// Running independent tasks on a few threads (see run_in_parallel.h).
#include "ceres_gait/studies/run_in_parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace ceres_gait {

bool RunInParallel(int jobs,
                   const std::vector<ParallelTask>& tasks,
                   std::string* error) {
  std::atomic<size_t> next{0};
  std::vector<std::string> errors(tasks.size());
  std::vector<char> ok(tasks.size(), 1);
  const auto worker = [&]() {
    for (size_t i = next++; i < tasks.size(); i = next++) {
      ok[i] = tasks[i](&errors[i]);
    }
  };
  std::vector<std::thread> threads;
  const int num_threads =
      std::max(1, std::min(jobs, static_cast<int>(tasks.size())));
  for (int j = 1; j < num_threads; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (!ok[i]) {
      *error = errors[i];
      return false;
    }
  }
  return true;
}

}  // namespace ceres_gait
