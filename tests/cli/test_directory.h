// A test fixture with a fresh temporary directory per test, removed after
// it: the end-to-end tests of the binary write their results there.
#ifndef CERES_GAIT_TESTS_CLI_TEST_DIRECTORY_H_
#define CERES_GAIT_TESTS_CLI_TEST_DIRECTORY_H_

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace ceres_gait {

class TestDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* test =
        ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = std::filesystem::temp_directory_path() /
                 ("ceres_gait_" + std::string(test->test_suite_name()) + "_" +
                  std::to_string(getpid()) + "_" + test->name());
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  // The path of `name` in the test's directory.
  std::string Path(const std::string& name) const {
    return (directory_ / name).string();
  }
  // Writes `text` to Path(name) and returns that path.
  std::string WriteFile(const std::string& name, const std::string& text) {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }

  std::filesystem::path directory_;
};

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_CLI_TEST_DIRECTORY_H_
