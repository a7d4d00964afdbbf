cmake_minimum_required(VERSION 3.16)
project(ceres_gait VERSION 0.1.0 LANGUAGES CXX)

# Autodiff code is very slow without optimisation: Release unless told.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CERES_GAIT_BUILD_EXAMPLES "Build the examples" ON)
option(CERES_GAIT_BUILD_BENCHMARKS "Build bench/" ON)
# libFuzzer harnesses of the parsers, tests/fuzz/ (clang; scripts/fuzz.sh).
option(CERES_GAIT_BUILD_FUZZERS "Build the fuzz harnesses (clang)" OFF)
include(CTest)

find_package(Ceres 2.1 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(gflags REQUIRED)

set(CERES_GAIT_WARNINGS -Wall -Wextra -Wpedantic)

# ---- built-in problem files, compiled into the library -----------------------
set(CERES_GAIT_PROBLEM_FILES
  ${PROJECT_SOURCE_DIR}/problems/biped.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_hop.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_passive.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_stand.json
)
set(CERES_GAIT_BUILTIN_SOURCE ${PROJECT_BINARY_DIR}/generated/builtin_problems_data.cc)
# The list goes to the script with "|" separators (a ";" would split the
# argument).
string(REPLACE ";" "|" CERES_GAIT_PROBLEM_FILE_ARG "${CERES_GAIT_PROBLEM_FILES}")
add_custom_command(
  OUTPUT ${CERES_GAIT_BUILTIN_SOURCE}
  COMMAND ${CMAKE_COMMAND} "-DPROBLEM_FILES=${CERES_GAIT_PROBLEM_FILE_ARG}"
          -DOUTPUT=${CERES_GAIT_BUILTIN_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_problems.cmake
  DEPENDS ${CERES_GAIT_PROBLEM_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_problems.cmake
  COMMENT "Embedding the built-in problem files"
  VERBATIM)

# ---- the library ------------------------------------------------------------
add_library(ceres_gait
  # The layers, lowest first: a file includes only from its own layer and
  # the layers listed before it (tests/check_layers.py checks it).
  # models/
  ceres_gait/models/model_catalog.cc
  # residuals/
  ceres_gait/residuals/augmented_lagrangian_cost_function.cc
  # solvers/
  ceres_gait/solvers/homotopy_options.cc
  ceres_gait/solvers/constraint_set.cc
  ceres_gait/solvers/newton_minimizer.cc
  # transcription/
  ceres_gait/transcription/scheme.cc
  ceres_gait/transcription/trajectory.cc
  ceres_gait/transcription/problem_spec.cc
  ceres_gait/transcription/builtin_problems.cc
  ceres_gait/transcription/loss_functions.cc
  ceres_gait/transcription/gait_problem.cc
  ceres_gait/transcription/metrics.cc
  ${CERES_GAIT_BUILTIN_SOURCE}
  # shooting/
  ceres_gait/shooting/multiple_shooting.cc
  ceres_gait/shooting/node_spacing.cc
  ceres_gait/shooting/resimulation.cc
  ceres_gait/shooting/solution_shape.cc
  # analysis/
  ceres_gait/analysis/gait_analysis.cc
  ceres_gait/analysis/passive_hopper_analytic.cc
  ceres_gait/analysis/gait_transitions.cc
  # homotopy/
  ceres_gait/homotopy/homotopy_solver.cc
  ceres_gait/homotopy/multi_start.cc
  # io/
  ceres_gait/io/atomic_file.cc
  ceres_gait/io/result_writer.cc
  ceres_gait/io/result_reader.cc
  ceres_gait/io/input_limits.cc
  # studies/
  ceres_gait/studies/passive_comparison.cc
  ceres_gait/studies/apex_sweep.cc
  ceres_gait/studies/speed_sweep.cc
  ceres_gait/studies/speed_sweep_file.cc
  ceres_gait/studies/speed_sweep_reference.cc
  ceres_gait/studies/run_in_parallel.cc
  ceres_gait/studies/grid_extrapolation.cc
  ceres_gait/studies/refine.cc
)
add_library(ceres_gait::ceres_gait ALIAS ceres_gait)
target_compile_features(ceres_gait PUBLIC cxx_std_17)
target_compile_options(ceres_gait PRIVATE ${CERES_GAIT_WARNINGS})
target_include_directories(ceres_gait PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(ceres_gait
  PUBLIC Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json)

# ---- the command-line tool --------------------------------------------------
add_executable(ceres_gait_cli
  apps/ceres_gait/main.cc
  apps/ceres_gait/flags.cc
  apps/ceres_gait/plot_command.cc
  apps/ceres_gait/last_resort.cc
)
target_compile_definitions(ceres_gait_cli PRIVATE
  CERES_GAIT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
set_target_properties(ceres_gait_cli PROPERTIES OUTPUT_NAME ceres_gait)
target_compile_options(ceres_gait_cli PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(ceres_gait_cli PRIVATE ceres_gait::ceres_gait gflags nlohmann_json::nlohmann_json)

if(CERES_GAIT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CERES_GAIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(CERES_GAIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# ---- install and export -----------------------------------------------------
# Every public header is included as "ceres_gait/<layer>/<file>.h", in the
# project and by consumers alike; the command line (apps/) is not a header.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS ceres_gait EXPORT ceres_gaitTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ceres_gait_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ceres_gait/ DESTINATION include/ceres_gait
  FILES_MATCHING PATTERN "*.h")
install(EXPORT ceres_gaitTargets NAMESPACE ceres_gait::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ceres_gait)
configure_package_config_file(cmake/ceres_gaitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ceres_gaitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ceres_gait)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ceres_gaitConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ceres_gaitConfig.cmake
  ${PROJECT_BINARY_DIR}/ceres_gaitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ceres_gait)
