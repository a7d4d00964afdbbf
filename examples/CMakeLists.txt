# Each example is a runnable, asserted use of the public API, and a test.
add_executable(hopper_drop hopper_drop.cc)
target_compile_options(hopper_drop PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(hopper_drop PRIVATE ceres_gait::ceres_gait)
if(BUILD_TESTING)
  add_test(NAME example_hopper_drop COMMAND hopper_drop)
endif()

add_executable(hopper_hop_example hopper_hop.cc)
set_target_properties(hopper_hop_example PROPERTIES OUTPUT_NAME hopper_hop)
target_compile_options(hopper_hop_example PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(hopper_hop_example PRIVATE ceres_gait::ceres_gait)
if(BUILD_TESTING)
  add_test(NAME example_hopper_hop COMMAND hopper_hop_example)
endif()

# Contact-aware estimation with the residual API (examples/contact_estimation/).
add_executable(contact_estimation contact_estimation/main.cc)
target_compile_options(contact_estimation PRIVATE ${CERES_GAIT_WARNINGS})
target_include_directories(contact_estimation PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(contact_estimation PRIVATE ceres_gait::ceres_gait)
if(BUILD_TESTING)
  add_test(NAME example_contact_estimation
           COMMAND contact_estimation --strides=2)
endif()
