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
find_package(yaml-cpp REQUIRED)

set(CERES_GAIT_WARNINGS -Wall -Wextra -Wpedantic)

# ---- the version and the commit, recorded in every file written ------------
# (ceres_gait/io/provenance.h). The commit is the one checked out at
# configure time; a commit or a checkout re-runs the configuration.
set(CERES_GAIT_GIT_COMMIT unknown)
find_package(Git QUIET)
# Re-configures when the git file `ref` (HEAD, refs/heads/main, ...) changes.
function(ceres_gait_watch_git_file ref)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path ${ref}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  get_filename_component(path "${path}" ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
  if(EXISTS "${path}" AND NOT IS_DIRECTORY "${path}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
  endif()
endfunction()
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    RESULT_VARIABLE CERES_GAIT_GIT_RESULT
    OUTPUT_VARIABLE CERES_GAIT_GIT_HEAD
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(CERES_GAIT_GIT_RESULT EQUAL 0)
    set(CERES_GAIT_GIT_COMMIT ${CERES_GAIT_GIT_HEAD})
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --symbolic-full-name HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      OUTPUT_VARIABLE CERES_GAIT_GIT_BRANCH
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(ref HEAD packed-refs ${CERES_GAIT_GIT_BRANCH})
      ceres_gait_watch_git_file(${ref})
    endforeach()
  endif()
endif()

# ---- built-in problem files, compiled into the library -----------------------
set(CERES_GAIT_PROBLEM_FILES
  ${PROJECT_SOURCE_DIR}/problems/biped.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_hop.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_passive.json
  ${PROJECT_SOURCE_DIR}/problems/hopper_stand.json
  ${PROJECT_SOURCE_DIR}/problems/quadruped.json
  ${PROJECT_SOURCE_DIR}/problems/quadruped_symmetric.json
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
  # numerics/
  ceres_gait/numerics/supernodal_ldlt.cc
  # models/
  ceres_gait/models/model_catalog.cc
  # residuals/
  ceres_gait/residuals/augmented_lagrangian_cost_function.cc
  # solvers/
  ceres_gait/solvers/homotopy_options.cc
  ceres_gait/solvers/constraint_set.cc
  ceres_gait/solvers/newton_minimizer.cc
  ceres_gait/solvers/kkt_system.cc
  ceres_gait/solvers/interior_point.cc
  ceres_gait/solvers/interior_point_line_search.cc
  # transcription/
  ceres_gait/transcription/scheme.cc
  ceres_gait/transcription/trajectory.cc
  ceres_gait/transcription/problem_document.cc
  ceres_gait/transcription/problem_spec.cc
  ceres_gait/transcription/builtin_problems.cc
  ceres_gait/transcription/loss_functions.cc
  ceres_gait/transcription/gait_problem.cc
  ceres_gait/transcription/metrics.cc
  ceres_gait/transcription/gait_nlp.cc
  ceres_gait/transcription/gait_nlp_hessian.cc
  ${CERES_GAIT_BUILTIN_SOURCE}
  # shooting/
  ceres_gait/shooting/multiple_shooting.cc
  ceres_gait/shooting/node_spacing.cc
  ceres_gait/shooting/resimulation.cc
  ceres_gait/shooting/shooting_interior_point.cc
  ceres_gait/shooting/shooting_outer_loop.cc
  ceres_gait/shooting/shooting_start.cc
  ceres_gait/shooting/solution_shape.cc
  # analysis/
  ceres_gait/analysis/gait_analysis.cc
  ceres_gait/analysis/quadruped_gait_label.cc
  ceres_gait/analysis/passive_hopper_analytic.cc
  ceres_gait/analysis/gait_transitions.cc
  # homotopy/
  ceres_gait/homotopy/homotopy_solver.cc
  ceres_gait/homotopy/homotopy_stage_record.cc
  ceres_gait/homotopy/interior_point_grid.cc
  ceres_gait/homotopy/relaxation_stages.cc
  ceres_gait/homotopy/multi_start.cc
  ceres_gait/homotopy/interior_point_homotopy.cc
  # io/
  ceres_gait/io/atomic_file.cc
  ceres_gait/io/provenance.cc
  ceres_gait/io/result_writer.cc
  ceres_gait/io/result_reader.cc
  ceres_gait/io/shooting_result_reader.cc
  ceres_gait/io/input_limits.cc
  ceres_gait/io/part_files.cc
  # studies/
  ceres_gait/studies/passive_comparison.cc
  ceres_gait/studies/apex_sweep.cc
  ceres_gait/studies/speed_sweep.cc
  ceres_gait/studies/speed_sweep_file.cc
  ceres_gait/studies/speed_sweep_reference.cc
  ceres_gait/studies/gait_atlas.cc
  ceres_gait/studies/gait_atlas_file.cc
  ceres_gait/studies/run_in_parallel.cc
  ceres_gait/studies/grid_extrapolation.cc
  ceres_gait/studies/refine.cc
  ceres_gait/studies/refinement_file.cc
)
add_library(ceres_gait::ceres_gait ALIAS ceres_gait)
target_compile_features(ceres_gait PUBLIC cxx_std_17)
target_compile_options(ceres_gait PRIVATE ${CERES_GAIT_WARNINGS})
target_include_directories(ceres_gait PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(ceres_gait
  PUBLIC Ceres::ceres Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
set_property(SOURCE ceres_gait/io/provenance.cc APPEND PROPERTY
  COMPILE_DEFINITIONS
    CERES_GAIT_VERSION="${PROJECT_VERSION}"
    CERES_GAIT_GIT_COMMIT="${CERES_GAIT_GIT_COMMIT}")

# ---- the command-line tool --------------------------------------------------
add_executable(ceres_gait_cli
  apps/ceres_gait/main.cc
  apps/ceres_gait/commands.cc
  apps/ceres_gait/flags.cc
  apps/ceres_gait/interrupt.cc
  apps/ceres_gait/plot_command.cc
  apps/ceres_gait/report_command.cc
  apps/ceres_gait/progress.cc
  apps/ceres_gait/last_resort.cc
)
# The plotting and report scripts: installed under share/ceres_gait/scripts,
# found there relative to the installed binary, else in the source tree
# (apps/ceres_gait/plot_command.h).
include(GNUInstallDirs)
set(CERES_GAIT_INSTALL_SCRIPTS_DIR ${CMAKE_INSTALL_DATADIR}/ceres_gait/scripts)
file(RELATIVE_PATH CERES_GAIT_INSTALLED_SCRIPTS_RELATIVE
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${CERES_GAIT_INSTALL_SCRIPTS_DIR})
target_compile_definitions(ceres_gait_cli PRIVATE
  CERES_GAIT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  CERES_GAIT_INSTALLED_SCRIPTS_DIR="${CERES_GAIT_INSTALLED_SCRIPTS_RELATIVE}")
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
install(DIRECTORY ceres_gait/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ceres_gait
  FILES_MATCHING PATTERN "*.h")
# What `ceres_gait plot` and `ceres_gait report` run, and the cluster sweep
# scripts; the built-in problem files as examples of the format.
install(PROGRAMS
  scripts/compare_sweeps.py
  scripts/gait_table.py
  scripts/parallel_sweep.sh
  scripts/plot_active_hopper.py
  scripts/plot_atlas.py
  scripts/plot_biped.py
  scripts/plot_quadruped.py
  scripts/plot_passive_hopper.py
  scripts/plot_sweep.py
  scripts/report.py
  scripts/slurm_sweep.sh
  DESTINATION ${CERES_GAIT_INSTALL_SCRIPTS_DIR})
install(FILES scripts/result_files.py scripts/sweep_arguments.sh
  DESTINATION ${CERES_GAIT_INSTALL_SCRIPTS_DIR})
install(FILES ${CERES_GAIT_PROBLEM_FILES}
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ceres_gait/problems)
# pkg-config: `pkg-config --cflags --libs ceres_gait`. Debian's Ceres has no
# .pc file: it is linked by name, its headers are in the default path.
file(RELATIVE_PATH CERES_GAIT_PC_TO_PREFIX
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" CERES_GAIT_PC_TO_PREFIX "${CERES_GAIT_PC_TO_PREFIX}")
configure_file(cmake/ceres_gait.pc.in ${PROJECT_BINARY_DIR}/ceres_gait.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ceres_gait.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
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

# ---- the Debian package -----------------------------------------------------
# `cpack -G DEB` in the build tree: ceres-gait_<version>_<arch>.deb with the
# tool, its scripts, the library, its headers and its CMake and pkg-config
# files under /usr (tests/install/run_deb_test.sh installs and runs it).
set(CPACK_PACKAGE_NAME ceres-gait)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The ceres_gait authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Contact-implicit trajectory optimisation of legged robots on Ceres")
set(CPACK_PACKAGE_DESCRIPTION
  "Optimal gaits and motions without a prescribed contact sequence: the ceres_gait command line (solve, sweep, refine, plot, report) and its C++ library.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "The ceres_gait authors")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The binary links Ceres statically (Debian's CMake package names libceres.a);
# its shared libraries (glog, gflags, SuiteSparse, BLAS/LAPACK) are found by
# dpkg-shlibdeps. plot and report run Debian's Python with matplotlib.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy")
# The library's consumers compile against Ceres, Eigen, nlohmann-json and
# yaml-cpp.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "libceres-dev, libeigen3-dev, nlohmann-json3-dev, libyaml-cpp-dev")
set(CPACK_GENERATOR DEB)
include(CPack)
