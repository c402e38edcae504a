# roscpp shims of amigo_dynamics (only inside the catkin workspace): the dynamics (world simulator) node
# and its msg <-> struct converters (gtest, no master). Owned by the ROS engineer.
find_package(catkin REQUIRED COMPONENTS roscpp amigo_msgs geometry_msgs nav_msgs sensor_msgs rosgraph_msgs visualization_msgs
                                        diagnostic_msgs tf2_ros)
catkin_package(INCLUDE_DIRS include LIBRARIES amigo_dynamics_core amigo_urdf
               CATKIN_DEPENDS roscpp amigo_msgs geometry_msgs nav_msgs sensor_msgs rosgraph_msgs visualization_msgs diagnostic_msgs tf2_ros)

# shared shim helpers (header-only shim_util.h), also used by amigo_gnc's shims
set(AMIGO_ROS_SHIM_INCLUDE "${AMIGO_DYNAMICS_DIR}/src/ros" CACHE INTERNAL "AMIGO shim helper headers")

function(amigo_ros_target t)
  set_target_properties(${t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror)
  target_include_directories(${t} PRIVATE "${AMIGO_ROS_SHIM_INCLUDE}")
  target_include_directories(${t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(${t} ${catkin_EXPORTED_TARGETS} amigo_msgs_generate_messages_cpp)
endfunction()

add_library(amigo_dynamics_ros_convert STATIC "${AMIGO_DYNAMICS_DIR}/src/ros/dynamics_convert.cpp")
amigo_ros_target(amigo_dynamics_ros_convert)
target_link_libraries(amigo_dynamics_ros_convert PUBLIC ${catkin_LIBRARIES})

add_executable(dynamics_node "${AMIGO_DYNAMICS_DIR}/src/ros/dynamics_node.cpp")
amigo_ros_target(dynamics_node)
target_link_libraries(dynamics_node PRIVATE amigo_dynamics_ros_convert amigo_urdf amigo_dynamics_core ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(amigo_dynamics_test_ros_convert "${AMIGO_DYNAMICS_DIR}/test/ros/test_convert.cpp")
  if(TARGET amigo_dynamics_test_ros_convert)
    amigo_ros_target(amigo_dynamics_test_ros_convert)
    target_link_libraries(amigo_dynamics_test_ros_convert amigo_dynamics_ros_convert ${catkin_LIBRARIES})
  endif()
  # the terrain patch is a core module now (terrain_patch.h, Check test test/unit/test_terrain_patch.c)
endif()
