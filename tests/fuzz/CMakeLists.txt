# libFuzzer harnesses of the parsers (CERES_GAIT_BUILD_FUZZERS, clang only).
# scripts/fuzz.sh configures the build (the library instrumented with
# -fsanitize=fuzzer-no-link,address,undefined), builds these and runs each
# for a bounded time on the seed corpus in tests/fuzz/corpus/<harness>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "CERES_GAIT_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

# ceres_gait_add_fuzzer(NAME SOURCE...): a libFuzzer executable.
function(ceres_gait_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${CERES_GAIT_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ceres_gait::ceres_gait)
endfunction()

ceres_gait_add_fuzzer(problem_spec_fuzzer problem_spec_fuzzer.cc)
ceres_gait_add_fuzzer(result_reader_fuzzer result_reader_fuzzer.cc)
ceres_gait_add_fuzzer(sweep_file_fuzzer sweep_file_fuzzer.cc)
ceres_gait_add_fuzzer(contact_sequence_fuzzer contact_sequence_fuzzer.cc)
ceres_gait_add_fuzzer(flags_fuzzer flags_fuzzer.cc
                      ${PROJECT_SOURCE_DIR}/apps/ceres_gait/flags.cc
                      ${PROJECT_SOURCE_DIR}/apps/ceres_gait/commands.cc)
target_link_libraries(flags_fuzzer PRIVATE gflags nlohmann_json::nlohmann_json)

add_custom_target(ceres_gait_fuzzers DEPENDS
  problem_spec_fuzzer result_reader_fuzzer sweep_file_fuzzer
  contact_sequence_fuzzer flags_fuzzer)
