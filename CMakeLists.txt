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

# Script test: batch run -> tools/run2bag.py -> rosbag python API (test/bag_roundtrip.sh), under catkin's
# environment (rosbag, the generated amigo_msgs module); amigo_sim from this workspace's build.
if(CATKIN_ENABLE_TESTING)
  add_test(NAME amigo_bag_roundtrip
           COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh bash ${CMAKE_CURRENT_SOURCE_DIR}/test/bag_roundtrip.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(amigo_bag_roundtrip PROPERTIES TIMEOUT 120)
endif()

# Script tests of bag playback (test/bag_fixture.sh: a bennu_single_hop batch run -> run2bag.py -> run.bag,
# a private roscore on a free port): the live listener's report = report.py --from-bag = the batch summary;
# rviz (rviz/amigo.rviz) under Xvfb connected to the player, screenshot; rostopic echo/hz = docs/ros_api.md.
if(CATKIN_ENABLE_TESTING)
  foreach(_t bag_listener rviz_playback bag_topics)
    add_test(NAME amigo_${_t}
             COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh bash ${CMAKE_CURRENT_SOURCE_DIR}/test/${_t}.sh ${CMAKE_BINARY_DIR})
    set_tests_properties(amigo_${_t} PROPERTIES TIMEOUT 180)
  endforeach()
  # The README's first command on the ROS graph, end to end (test/run_graph_check.sh): `./amigo run
  # scenarios/bennu_single_hop.yaml --ros` at 50x -> summary.json (every site reached), run.bag, report.
  add_test(NAME amigo_run_graph
           COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh bash ${CMAKE_CURRENT_SOURCE_DIR}/test/run_graph_check.sh)
  set_tests_properties(amigo_run_graph PROPERTIES TIMEOUT 420 ENVIRONMENT "AMIGO_RUN_RTF=50")
endif()
