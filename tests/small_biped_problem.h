// The built-in biped problem on a small grid, for end-to-end tests: what
// `--knots=N` does to it (the free time step and its bounds scaled so that
// the stride time range is kept).
#ifndef CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_
#define CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_

#include <string>

#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "gtest/gtest.h"

namespace ceres_gait {

inline ProblemSpec SmallBipedSpec(int knots) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("biped", &spec, &error)) << error;
  SetKnots(knots, &spec);
  return spec;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_
