// Tests of CallWithTimeLimit (bench/time_limited_call.h): a call that
// returns brings its text back (also text longer than a pipe's buffer); one
// that would run far past the limit is stopped near it; one whose process
// dies is reported as failed, naming how.
#include "bench/time_limited_call.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace {

TEST(TimeLimitedCallTest, AFinishedCallBringsItsTextBack) {
  std::string output;
  double elapsed_s = -1.0;
  // 1 MB: more than the pipe holds, so the parent must read while the child
  // writes.
  const std::string text(1 << 20, 'x');
  EXPECT_EQ(CallWithTimeLimit(
                [&text]() { return text + "end"; }, 30.0, &output, &elapsed_s),
            TimeLimitedOutcome::kFinished);
  EXPECT_EQ(output, text + "end");
  EXPECT_GE(elapsed_s, 0.0);
  EXPECT_LT(elapsed_s, 30.0);
}

TEST(TimeLimitedCallTest, ACallPastTheLimitIsStopped) {
  std::string output = "stale";
  double elapsed_s = 0.0;
  EXPECT_EQ(CallWithTimeLimit(
                []() {
                  sleep(60);
                  return std::string("too late");
                },
                0.2,
                &output,
                &elapsed_s),
            TimeLimitedOutcome::kTimedOut);
  EXPECT_TRUE(output.empty());
  EXPECT_GE(elapsed_s, 0.2);
  // Stopped near the limit, not after the call's minute (a loose bound: the
  // point is that the limit acts, not how fast).
  EXPECT_LT(elapsed_s, 20.0);
}

TEST(TimeLimitedCallTest, ADeadChildIsAFailure) {
  std::string output;
  double elapsed_s = 0.0;
  EXPECT_EQ(CallWithTimeLimit(
                []() {
                  _exit(3);
                  return std::string();
                },
                30.0,
                &output,
                &elapsed_s),
            TimeLimitedOutcome::kFailed);
  EXPECT_NE(output.find("exited with 3"), std::string::npos) << output;
  EXPECT_EQ(CallWithTimeLimit(
                []() {
                  std::abort();
                  return std::string();
                },
                30.0,
                &output,
                &elapsed_s),
            TimeLimitedOutcome::kFailed);
  EXPECT_NE(output.find("signal"), std::string::npos) << output;
}

}  // namespace
}  // namespace ceres_gait
