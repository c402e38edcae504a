# roscpp shims of amigo_swarm (only inside the catkin workspace).
find_package(catkin REQUIRED COMPONENTS roscpp amigo_msgs)
catkin_package(INCLUDE_DIRS include LIBRARIES amigo_swarm_core CATKIN_DEPENDS roscpp amigo_msgs)
