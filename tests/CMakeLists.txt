# GoogleTest suites mirroring the source folders, plus end-to-end CLI tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# ceres_gait_add_test(NAME SOURCE...): one executable per test file; each
# TEST becomes its own ctest case.
function(ceres_gait_add_test name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${CERES_GAIT_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ceres_gait::ceres_gait GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CERES_GAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CERES_GAIT_BINARY=$<TARGET_FILE:ceres_gait_cli>")
endfunction()

# models/
ceres_gait_add_test(hopper1d_test models/hopper1d_test.cc)
ceres_gait_add_test(continuous_coordinates_test models/continuous_coordinates_test.cc)
ceres_gait_add_test(planar_biped_test models/planar_biped_test.cc)
ceres_gait_add_test(planar_quadruped_test models/planar_quadruped_test.cc)
ceres_gait_add_test(known_models_test models/known_models_test.cc)
# residuals/
ceres_gait_add_test(residual_gradient_test residuals/residual_gradient_test.cc)
ceres_gait_add_test(biped_residual_gradient_test residuals/biped_residual_gradient_test.cc)
ceres_gait_add_test(biped_constraint_residual_test residuals/biped_constraint_residual_test.cc)
ceres_gait_add_test(dynamics_residual_test residuals/dynamics_residual_test.cc)
ceres_gait_add_test(dynamics_cost_function_test residuals/dynamics_cost_function_test.cc)
ceres_gait_add_test(dynamics_hessian_test residuals/dynamics_hessian_test.cc)
ceres_gait_add_test(augmented_lagrangian_test residuals/augmented_lagrangian_test.cc)
ceres_gait_add_test(cost_and_boundary_residual_test residuals/cost_and_boundary_residual_test.cc)
# test oracles
ceres_gait_add_test(discrete_passive_hopper_test oracles/discrete_passive_hopper_test.cc)
# ceres_gait/
ceres_gait_add_test(passive_hopper_analytic_test analysis/passive_hopper_analytic_test.cc)
ceres_gait_add_test(problem_spec_test transcription/problem_spec_test.cc)
ceres_gait_add_test(passive_hopper_solve_test homotopy/passive_hopper_solve_test.cc)
ceres_gait_add_test(warm_start_test transcription/warm_start_test.cc)
# homotopy/
ceres_gait_add_test(homotopy_solver_test homotopy/homotopy_solver_test.cc)
ceres_gait_add_test(homotopy_backoff_test homotopy/homotopy_backoff_test.cc)
ceres_gait_add_test(mesh_continuation_test homotopy/mesh_continuation_test.cc)
ceres_gait_add_test(active_hopper_solve_test homotopy/active_hopper_solve_test.cc)
ceres_gait_add_test(interior_point_homotopy_test homotopy/interior_point_homotopy_test.cc)
ceres_gait_add_test(gait_analysis_test analysis/gait_analysis_test.cc)
ceres_gait_add_test(quadruped_gait_label_test analysis/quadruped_gait_label_test.cc)
ceres_gait_add_test(biped_gait_problem_test transcription/biped_gait_problem_test.cc)
ceres_gait_add_test(quadruped_gait_problem_test
                    transcription/quadruped_gait_problem_test.cc)
ceres_gait_add_test(gait_transitions_test analysis/gait_transitions_test.cc)
ceres_gait_add_test(speed_sweep_test studies/speed_sweep_test.cc)
ceres_gait_add_test(gait_atlas_test studies/gait_atlas_test.cc)
ceres_gait_add_test(apex_sweep_test studies/apex_sweep_test.cc)
ceres_gait_add_test(speed_sweep_reference_test
                    studies/speed_sweep_reference_test.cc)
ceres_gait_add_test(loss_functions_test transcription/loss_functions_test.cc)
ceres_gait_add_test(tracking_loss_test transcription/tracking_loss_test.cc)
ceres_gait_add_test(user_model_test transcription/user_model_test.cc)
ceres_gait_add_test(trajectory_blocks_test transcription/trajectory_blocks_test.cc)
ceres_gait_add_test(gait_nlp_test transcription/gait_nlp_test.cc)
# shooting/
ceres_gait_add_test(hybrid_simulation_test shooting/hybrid_simulation_test.cc)
ceres_gait_add_test(multiple_shooting_test shooting/multiple_shooting_test.cc)
ceres_gait_add_test(fixed_size_cholesky_test numerics/fixed_size_cholesky_test.cc)
ceres_gait_add_test(supernodal_ldlt_test numerics/supernodal_ldlt_test.cc)
ceres_gait_add_test(node_spacing_test shooting/node_spacing_test.cc)
ceres_gait_add_test(grid_extrapolation_test studies/grid_extrapolation_test.cc)
ceres_gait_add_test(newton_minimizer_test solvers/newton_minimizer_test.cc)
ceres_gait_add_test(kkt_system_test solvers/kkt_system_test.cc)
ceres_gait_add_test(interior_point_test solvers/interior_point_test.cc)
ceres_gait_add_test(shooting_options_test shooting/shooting_options_test.cc)
# examples/: the parts of the examples that have an independent oracle
ceres_gait_add_test(stiffness_dynamics_test examples/stiffness_dynamics_test.cc)
# bench/: the IPOPT peer, when bench/ built it (IPOPT found)
if(TARGET ceres_gait_ipopt_peer)
  ceres_gait_add_test(ipopt_gait_solver_test bench/ipopt_gait_solver_test.cc)
  target_link_libraries(ipopt_gait_solver_test PRIVATE ceres_gait_ipopt_peer)
  set(CERES_GAIT_BENCH_HAS_IPOPT 1)
else()
  set(CERES_GAIT_BENCH_HAS_IPOPT 0)
endif()
# bench/: the child process under a wall-time limit of --time_limit
ceres_gait_add_test(time_limited_call_test bench/time_limited_call_test.cc)
target_link_libraries(time_limited_call_test PRIVATE ceres_gait_time_limited_call)
# bench/: ceres_gait_bench's flags, end to end on the passive hopper
add_test(NAME bench_flags
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_flags_test.sh
          $<TARGET_FILE:ceres_gait_bench> ${CERES_GAIT_BENCH_HAS_IPOPT})
# cli: end-to-end runs of the ceres_gait binary
ceres_gait_add_test(cli_test cli/cli_test.cc)
add_dependencies(cli_test ceres_gait_cli)
ceres_gait_add_test(cli_interface_test cli/cli_interface_test.cc)
add_dependencies(cli_interface_test ceres_gait_cli)
# io/
ceres_gait_add_test(input_limits_test io/input_limits_test.cc)
# cli: reliability (bad input, kill and resume, file-size limit, NaN,
# determinism) and the last-resort handler
ceres_gait_add_test(reliability_test cli/reliability_test.cc)
add_dependencies(reliability_test ceres_gait_cli)
ceres_gait_add_test(last_resort_test cli/last_resort_test.cc
                    ${PROJECT_SOURCE_DIR}/apps/ceres_gait/last_resort.cc)

# The sources follow .clang-format (checked where clang-format and git exist).
find_program(CERES_GAIT_CLANG_FORMAT clang-format)
find_program(CERES_GAIT_GIT git)
if(CERES_GAIT_CLANG_FORMAT AND CERES_GAIT_GIT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME clang_format
    COMMAND sh -c "'${CERES_GAIT_GIT}' ls-files '*.h' '*.cc' | xargs '${CERES_GAIT_CLANG_FORMAT}' --dry-run --Werror"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The library's includes go only downwards through its layers.
find_program(CERES_GAIT_LAYER_PYTHON python3)
if(CERES_GAIT_LAYER_PYTHON)
  add_test(NAME include_layers
    COMMAND ${CERES_GAIT_LAYER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
endif()

# scripts/: the plotting script on a synthetic comparison directory.
# Debian's interpreter, which has python3-matplotlib (scripts/setup.sh).
find_program(CERES_GAIT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(CERES_GAIT_PYTHON)
  add_test(NAME plot_passive_hopper_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_passive_hopper_test.py)
  add_test(NAME plot_active_hopper_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_active_hopper_test.py)
  add_test(NAME plot_biped_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_biped_test.py)
  set_tests_properties(plot_biped_test PROPERTIES
    ENVIRONMENT "CERES_GAIT_BINARY=$<TARGET_FILE:ceres_gait_cli>")
  add_test(NAME plot_quadruped_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_quadruped_test.py)
  set_tests_properties(plot_quadruped_test PROPERTIES
    ENVIRONMENT "CERES_GAIT_BINARY=$<TARGET_FILE:ceres_gait_cli>")
  add_test(NAME plot_sweep_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_sweep_test.py)
  add_test(NAME plot_atlas_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_atlas_test.py)
  set_tests_properties(plot_atlas_test PROPERTIES
    ENVIRONMENT "CERES_GAIT_BINARY=$<TARGET_FILE:ceres_gait_cli>")
  # `ceres_gait report` on each kind of directory, loaded in headless
  # Chromium (skipped, exit 77, without it).
  add_test(NAME report_browser_test
    COMMAND ${CERES_GAIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_test.py)
  set_tests_properties(report_browser_test PROPERTIES
    ENVIRONMENT "CERES_GAIT_BINARY=$<TARGET_FILE:ceres_gait_cli>"
    SKIP_RETURN_CODE 77)
  # Sweeps on a cluster: the GNU parallel recipe on a 2-shard biped sweep
  # against the unsharded one (skipped, exit 77, without parallel), and the
  # Slurm job-array script with a stand-in sbatch.
  add_test(NAME parallel_sweep_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/parallel_sweep_test.sh
            $<TARGET_FILE:ceres_gait_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(parallel_sweep_test PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME slurm_sweep_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_sweep_test.sh
            ${PROJECT_SOURCE_DIR})
endif()

# The installed package works for a consumer (find_package, link, run).
add_test(NAME install_consumer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# The Debian package (cpack -G DEB) installs and runs from its own files.
find_program(CERES_GAIT_DPKG_DEB dpkg-deb)
if(CERES_GAIT_DPKG_DEB)
  add_test(NAME install_deb
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run_deb_test.sh ${PROJECT_BINARY_DIR})
endif()
