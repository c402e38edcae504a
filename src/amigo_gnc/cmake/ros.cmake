# roscpp shims of amigo_gnc (only inside the catkin workspace): hop planner, attitude controller,
# actuator bridge and hop sequencer nodes, and their msg <-> struct converters (gtest, no master). Owned by the ROS engineer.
# Helper functions and shim_util.h come from amigo_dynamics/cmake/ros.cmake (configured first: package
# dependency order).
find_package(catkin REQUIRED COMPONENTS roscpp amigo_msgs amigo_dynamics std_msgs geometry_msgs nav_msgs diagnostic_msgs)
catkin_package(INCLUDE_DIRS include LIBRARIES amigo_gnc_core
               CATKIN_DEPENDS roscpp amigo_msgs amigo_dynamics std_msgs geometry_msgs nav_msgs diagnostic_msgs)
if(NOT COMMAND amigo_ros_target)
  message(FATAL_ERROR "amigo_gnc/cmake/ros.cmake needs amigo_dynamics/cmake/ros.cmake configured first")
endif()

add_executable(hop_planner_node "${AMIGO_GNC_DIR}/src/ros/hop_planner_node.cpp")
amigo_ros_target(hop_planner_node)
target_link_libraries(hop_planner_node PRIVATE amigo_urdf amigo_gnc_core ${catkin_LIBRARIES})

# The attitude controller and the actuator bridge need the CONTROL cores (asmc.h, actuators.h).
if(EXISTS "${AMIGO_GNC_DIR}/src/core/asmc.c" AND EXISTS "${AMIGO_GNC_DIR}/src/core/actuators.c")
  add_library(amigo_gnc_ros_convert STATIC "${AMIGO_GNC_DIR}/src/ros/gnc_convert.cpp")
  target_include_directories(amigo_gnc_ros_convert PUBLIC "${AMIGO_GNC_DIR}/src/ros")
  amigo_ros_target(amigo_gnc_ros_convert)
  target_link_libraries(amigo_gnc_ros_convert PUBLIC amigo_gnc_core ${catkin_LIBRARIES})
  foreach(_n attitude_controller actuator_bridge sequencer)
    add_executable(${_n}_node "${AMIGO_GNC_DIR}/src/ros/${_n}_node.cpp")
    amigo_ros_target(${_n}_node)
    target_link_libraries(${_n}_node PRIVATE amigo_gnc_ros_convert amigo_gnc_core ${catkin_LIBRARIES})
  endforeach()
  # the sequencer's executive (hopexec.h) takes the rest height and the burn acceleration from the URDF
  target_link_libraries(sequencer_node PRIVATE amigo_urdf)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(amigo_gnc_test_ros_convert "${AMIGO_GNC_DIR}/test/ros/test_gnc_convert.cpp")
    if(TARGET amigo_gnc_test_ros_convert)
      amigo_ros_target(amigo_gnc_test_ros_convert)
      target_link_libraries(amigo_gnc_test_ros_convert amigo_gnc_ros_convert ${catkin_LIBRARIES})
    endif()
  endif()
else()
  message(STATUS "amigo_gnc: asmc/actuators cores absent: attitude_controller_node and actuator_bridge_node not built")
endif()
