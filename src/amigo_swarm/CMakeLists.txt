cmake_minimum_required(VERSION 3.16)
project(amigo_swarm C CXX)
# Standalone (plain CMake, no ROS):  cmake -S src/amigo_swarm -B build && cmake --build build && ctest --test-dir build
# Inside the catkin workspace (catkin_make defines CATKIN_DEVEL_PREFIX) the roscpp shims are added.
enable_testing()
include(cmake/core.cmake)
include(cmake/dds.cmake)

if(DEFINED CATKIN_DEVEL_PREFIX)
  include(cmake/ros.cmake)
endif()
