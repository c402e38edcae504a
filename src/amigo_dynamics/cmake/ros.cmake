# roscpp shims of amigo_dynamics (only inside the catkin workspace).
find_package(catkin REQUIRED COMPONENTS roscpp amigo_msgs)
catkin_package(INCLUDE_DIRS include LIBRARIES amigo_dynamics_core CATKIN_DEPENDS roscpp amigo_msgs)
