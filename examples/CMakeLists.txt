# Each example is a runnable, asserted use of the public API, and a test.
add_executable(hopper_drop hopper_drop.cc)
target_compile_options(hopper_drop PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(hopper_drop PRIVATE ceres_gait::ceres_gait)
if(BUILD_TESTING)
  add_test(NAME example_hopper_drop COMMAND hopper_drop)
endif()
