cmake_minimum_required(VERSION 3.16)
project(amigo_dynamics C CXX)
# Standalone (plain CMake, no ROS):  cmake -S src/amigo_dynamics -B build && cmake --build build && ctest --test-dir build
# Inside the catkin workspace (catkin_make defines CATKIN_DEVEL_PREFIX) the roscpp shims are added.
enable_testing()
include(cmake/core.cmake)
include(cmake/urdf.cmake)   # amigo_urdf: URDF mass properties (urdfdom), outside the C core

if(DEFINED CATKIN_DEVEL_PREFIX)
  include(cmake/ros.cmake)
endif()
