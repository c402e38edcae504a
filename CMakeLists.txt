cmake_minimum_required(VERSION 3.16)
project(amigo)
# The bringup package (repo root): launch/, urdf/, config/, scenarios/, rviz/, test/ (rostests).
find_package(catkin REQUIRED COMPONENTS roscpp)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB _amigo_rostests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test/*.test")
  foreach(_t ${_amigo_rostests})
    add_rostest(${_t})
  endforeach()
endif()
