# bench: timing programs (not tests; run them by hand on an idle machine).

# ceres_gait_bench: solve time of the passive hopper vs the number of knots,
# both schemes. Run: build/bench/ceres_gait_bench [--repetitions=5]
add_executable(ceres_gait_bench ceres_gait_bench.cc)
target_compile_options(ceres_gait_bench PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(ceres_gait_bench
  PRIVATE ceres_gait::ceres_gait gflags nlohmann_json::nlohmann_json)
