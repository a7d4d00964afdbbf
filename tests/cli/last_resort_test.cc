// The last-resort handler of the ceres_gait command
// (apps/ceres_gait/last_resort.h): an exception escaping the command, or one
// of its threads, is one line on stderr and exit code 3, never an abort.
#include "apps/ceres_gait/last_resort.h"

#include <csignal>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>

#include "gtest/gtest.h"

namespace ceres_gait {
namespace cli {
namespace {

TEST(LastResortTest, ReturnsTheCommandsExitCode) {
  EXPECT_EQ(RunWithLastResort([] { return 0; }), 0);
  EXPECT_EQ(RunWithLastResort([] { return 2; }), 2);
}

TEST(LastResortTest, AnEscapingExceptionIsOneLineAndExitThree) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunWithLastResort(
                []() -> int { throw std::out_of_range("number overflow"); }),
            kRuntimeFailure);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "ceres_gait: unexpected error: number overflow\n");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunWithLastResort([]() -> int { throw std::bad_alloc(); }),
            kRuntimeFailure);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "ceres_gait: unexpected error: out of memory\n");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunWithLastResort([]() -> int { throw 42; }), kRuntimeFailure);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "ceres_gait: unexpected error: unknown exception\n");
}

TEST(LastResortDeathTest, AnExceptionEscapingAThreadIsExitThree) {
  EXPECT_EXIT(RunWithLastResort([] {
                std::thread([] {
                  throw std::runtime_error("thrown in a worker");
                }).join();
                return 0;
              }),
              ::testing::ExitedWithCode(kRuntimeFailure),
              "unexpected error: thrown in a worker");
}

TEST(LastResortTest, AFileSizeLimitDoesNotKillTheProcess) {
  RunWithLastResort([] { return 0; });
  EXPECT_EQ(std::signal(SIGXFSZ, SIG_IGN), SIG_IGN);
}

}  // namespace
}  // namespace cli
}  // namespace ceres_gait
