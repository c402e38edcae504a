# roscpp shims of amigo_swarm (only inside the catkin workspace): the mothership tracker node, the
# DDS <-> ROS link bridge, their converters (gtest, no master) and the multi-host test with the bridge
# on the robot host.
find_package(catkin REQUIRED COMPONENTS roscpp amigo_msgs geometry_msgs nav_msgs diagnostic_msgs)
catkin_package(INCLUDE_DIRS include LIBRARIES amigo_swarm_core
               CATKIN_DEPENDS roscpp amigo_msgs geometry_msgs nav_msgs diagnostic_msgs)

function(amigo_swarm_ros_target t)
  set_target_properties(${t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror)
  target_include_directories(${t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(${t} ${catkin_EXPORTED_TARGETS})
    if(TARGET amigo_msgs_generate_messages_cpp)
      add_dependencies(${t} amigo_msgs_generate_messages_cpp)
    endif()
endfunction()

add_library(amigo_swarm_ros_tracker_convert STATIC "${AMIGO_SWARM_DIR}/src/ros/tracker_convert.cpp")
amigo_swarm_ros_target(amigo_swarm_ros_tracker_convert)
target_link_libraries(amigo_swarm_ros_tracker_convert PUBLIC amigo_swarm_core ${catkin_LIBRARIES})
add_executable(mothership_tracker_node "${AMIGO_SWARM_DIR}/src/ros/mothership_tracker_node.cpp")
amigo_swarm_ros_target(mothership_tracker_node)
target_link_libraries(mothership_tracker_node PRIVATE amigo_swarm_ros_tracker_convert amigo_swarm_core ${catkin_LIBRARIES})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(amigo_swarm_test_ros_tracker_convert "${AMIGO_SWARM_DIR}/test/ros/test_tracker_convert.cpp")
  if(TARGET amigo_swarm_test_ros_tracker_convert)
    amigo_swarm_ros_target(amigo_swarm_test_ros_tracker_convert)
    target_link_libraries(amigo_swarm_test_ros_tracker_convert amigo_swarm_ros_tracker_convert ${catkin_LIBRARIES})
  endif()
endif()

if(TARGET amigo_swarm_dds)

  add_library(amigo_swarm_ros_convert STATIC "${AMIGO_SWARM_DIR}/src/ros/link_convert.cpp")
  amigo_swarm_ros_target(amigo_swarm_ros_convert)
  target_link_libraries(amigo_swarm_ros_convert PUBLIC amigo_swarm_dds ${catkin_LIBRARIES})

  add_executable(link_bridge_node "${AMIGO_SWARM_DIR}/src/ros/link_bridge_node.cpp")
  amigo_swarm_ros_target(link_bridge_node)
  target_link_libraries(link_bridge_node PRIVATE amigo_swarm_ros_convert amigo_swarm_dds ${catkin_LIBRARIES})

  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(amigo_swarm_test_ros_link_convert "${AMIGO_SWARM_DIR}/test/ros/test_link_convert.cpp")
    if(TARGET amigo_swarm_test_ros_link_convert)
      amigo_swarm_ros_target(amigo_swarm_test_ros_link_convert)
      target_link_libraries(amigo_swarm_test_ros_link_convert amigo_swarm_ros_convert ${catkin_LIBRARIES})
    endif()
    # the multi-host test again, with the bridge on the robot host (commands checked on its ROS graph)
    add_test(NAME amigo_swarm_dds_test_multihost_bridge
             COMMAND bash "${AMIGO_SWARM_DIR}/test/dds/test_multihost.sh" "$<TARGET_FILE:amigo_link_node>"
                     "$<TARGET_FILE:link_bridge_node>")
    set_tests_properties(amigo_swarm_dds_test_multihost_bridge PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS dds)
  endif()
endif()
