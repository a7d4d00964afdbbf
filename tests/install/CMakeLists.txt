# A consumer of the installed ceres_gait package: find_package must provide
# ceres_gait::ceres_gait with its Ceres and Eigen dependencies.
cmake_minimum_required(VERSION 3.16)
project(ceres_gait_consumer LANGUAGES CXX)
find_package(ceres_gait CONFIG REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE ceres_gait::ceres_gait)
