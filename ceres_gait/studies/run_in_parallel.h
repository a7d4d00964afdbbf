// Running independent tasks on a few threads: the speed sweep's starts and
// the sweep reference's refinements are solved this way, `jobs` at a time,
// each task on its own Ceres problem.
#ifndef CERES_GAIT_STUDIES_RUN_IN_PARALLEL_H_
#define CERES_GAIT_STUDIES_RUN_IN_PARALLEL_H_

#include <functional>
#include <string>
#include <vector>

namespace ceres_gait {

// A task returns false with *error on a failure that ends the run.
using ParallelTask = std::function<bool(std::string* error)>;

// Runs every task of `tasks` on min(jobs, tasks.size()) threads (the calling
// thread is one of them), each thread taking the next task not yet started.
// Every task runs even when another fails; false with the error of the first
// failed task in `tasks` order.
bool RunInParallel(int jobs,
                   const std::vector<ParallelTask>& tasks,
                   std::string* error);

}  // namespace ceres_gait

#endif  // CERES_GAIT_STUDIES_RUN_IN_PARALLEL_H_
