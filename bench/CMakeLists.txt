# bench: timing programs (not tests; run them by hand on an idle machine).

# ceres_gait_bench: solve time vs the number of knots per problem, speed,
# scheme and solver (header of ceres_gait_bench.cc). Run:
#   build/bench/ceres_gait_bench --problem=hopper_hop --knots=40,100
# A call in a child process under a wall-time limit (--time_limit).
add_library(ceres_gait_time_limited_call STATIC time_limited_call.cc)
target_compile_options(ceres_gait_time_limited_call PRIVATE ${CERES_GAIT_WARNINGS})
target_include_directories(ceres_gait_time_limited_call PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(ceres_gait_bench ceres_gait_bench.cc)
target_compile_options(ceres_gait_bench PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(ceres_gait_bench
  PRIVATE ceres_gait::ceres_gait ceres_gait_time_limited_call gflags
          nlohmann_json::nlohmann_json)

# ceres_gait_ipopt_peer: the same NLP solved with IPOPT (ipopt_gait_solver.h),
# for comparisons; built when pkg-config finds IPOPT (Debian:
# coinor-libipopt-dev, MUMPS). The bench then defines CERES_GAIT_HAVE_IPOPT.
find_package(PkgConfig)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
endif()
if(IPOPT_FOUND)
  add_library(ceres_gait_ipopt_peer STATIC ipopt_gait_solver.cc)
  target_compile_options(ceres_gait_ipopt_peer PRIVATE ${CERES_GAIT_WARNINGS})
  target_link_libraries(ceres_gait_ipopt_peer
    PUBLIC ceres_gait::ceres_gait PkgConfig::IPOPT)
  target_compile_definitions(ceres_gait_bench PRIVATE CERES_GAIT_HAVE_IPOPT)
  target_link_libraries(ceres_gait_bench PRIVATE ceres_gait_ipopt_peer)
  message(STATUS "IPOPT ${IPOPT_VERSION} found: building the IPOPT peer")
else()
  message(STATUS "IPOPT not found (pkg-config ipopt): the bench is built "
                 "without the IPOPT peer")
endif()

# ceres_gait_dynamics_bench: microseconds per evaluation of each model's
# dynamics, in double and in the shooting's Jets (header of
# dynamics_bench.cc). Run:
#   build/bench/ceres_gait_dynamics_bench --model=biped
add_executable(ceres_gait_dynamics_bench dynamics_bench.cc)
target_compile_options(ceres_gait_dynamics_bench PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(ceres_gait_dynamics_bench
  PRIVATE ceres_gait::ceres_gait gflags)

# ceres_gait_kkt_factorization_bench: one factorisation of the interior
# point's KKT matrix, supernodal (the library's) against Eigen's simplicial
# LDL^T (header of kkt_factorization_bench.cc). Run:
#   build/bench/ceres_gait_kkt_factorization_bench --problem=biped --knots=40
add_executable(ceres_gait_kkt_factorization_bench kkt_factorization_bench.cc)
target_compile_options(ceres_gait_kkt_factorization_bench PRIVATE ${CERES_GAIT_WARNINGS})
target_link_libraries(ceres_gait_kkt_factorization_bench
  PRIVATE ceres_gait::ceres_gait gflags)
