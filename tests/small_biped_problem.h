// The built-in biped problem on a small grid, for end-to-end tests: what
// `--knots=N` does to it (the free time step and its bounds scaled so that
// the stride time range is kept).
#ifndef CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_
#define CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_

#include <string>

#include "ceres_gait/builtin_problems.h"
#include "ceres_gait/problem_spec.h"
#include "gtest/gtest.h"

namespace ceres_gait {

inline ProblemSpec SmallBipedSpec(int knots) {
  ProblemSpec spec;
  std::string error;
  EXPECT_TRUE(LoadProblem("biped", &spec, &error)) << error;
  const double scale = (spec.knots - 1.0) / (knots - 1.0);
  spec.knots = knots;
  spec.h *= scale;
  spec.h_min *= scale;
  spec.h_max *= scale;
  spec.duration = spec.h * (knots - 1);
  return spec;
}

}  // namespace ceres_gait

#endif  // CERES_GAIT_TESTS_SMALL_BIPED_PROBLEM_H_
