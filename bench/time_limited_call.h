// A call run in a child process under a wall-time limit, for the bench: a
// case that would take hours (IPOPT at large N, the biped on fine grids) is
// stopped at the limit and reported as such, and the run goes on with the
// next case. The call's result comes back as text (the bench sends JSON),
// because the child's memory is gone when it ends.
#ifndef CERES_GAIT_BENCH_TIME_LIMITED_CALL_H_
#define CERES_GAIT_BENCH_TIME_LIMITED_CALL_H_

#include <functional>
#include <string>

namespace ceres_gait {

enum class TimeLimitedOutcome {
  kFinished,  // the call returned; *output is its text
  kTimedOut,  // stopped (SIGKILL) after limit_s seconds of wall time
  kFailed,    // the child could not be started, or died; *output says how
};

// Runs `call` in a forked child process and waits at most limit_s seconds
// (> 0) of wall time for it; *elapsed_s is the wall time waited. The parent
// must not hold locks in other threads when it calls this (the bench calls it
// between solves, from its only thread).
TimeLimitedOutcome CallWithTimeLimit(const std::function<std::string()>& call,
                                     double limit_s,
                                     std::string* output,
                                     double* elapsed_s);

}  // namespace ceres_gait

#endif  // CERES_GAIT_BENCH_TIME_LIMITED_CALL_H_
