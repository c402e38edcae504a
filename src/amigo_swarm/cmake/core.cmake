# The ROS-free C11 core of amigo_swarm: library, unit tests (Check, via ctest) and CLI tools.
include_guard(GLOBAL)
get_filename_component(AMIGO_SWARM_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
# Dependencies point one way (GUIDE.md 1): this core builds on the amigo_gnc core.
include("${AMIGO_SWARM_DIR}/../amigo_gnc/cmake/core.cmake")

file(GLOB AMIGO_SWARM_CORE_SRC CONFIGURE_DEPENDS "${AMIGO_SWARM_DIR}/src/core/*.c")
# MISSION engineer: scenarios + batch mission runner (src/mission), on libyaml (Debian libyaml-dev).
file(GLOB AMIGO_SWARM_MISSION_SRC CONFIGURE_DEPENDS "${AMIGO_SWARM_DIR}/src/mission/*.c")
list(APPEND AMIGO_SWARM_CORE_SRC ${AMIGO_SWARM_MISSION_SRC})
# (ROS engineer) find_package(PkgConfig) again here: its variables are directory-scoped, and under
# catkin_make this directory is not the one amigo_common.cmake ran in (PKG_CONFIG_VERSION unset there)
find_package(PkgConfig REQUIRED)
pkg_check_modules(AMIGO_YAML REQUIRED IMPORTED_TARGET GLOBAL yaml-0.1)
if(AMIGO_SWARM_CORE_SRC)
  add_library(amigo_swarm_core STATIC ${AMIGO_SWARM_CORE_SRC})
  amigo_core_options(amigo_swarm_core)
  target_include_directories(amigo_swarm_core PUBLIC "${AMIGO_SWARM_DIR}/include")
  set(_amigo_swarm_link PUBLIC)
else() # no modules yet
  add_library(amigo_swarm_core INTERFACE)
  target_include_directories(amigo_swarm_core INTERFACE "${AMIGO_SWARM_DIR}/include")
  set(_amigo_swarm_link INTERFACE)
endif()
target_link_libraries(amigo_swarm_core ${_amigo_swarm_link} amigo_gnc_core PkgConfig::AMIGO_YAML)

amigo_add_unit_tests(amigo_swarm amigo_swarm_core "${AMIGO_SWARM_DIR}/test/unit")
amigo_add_tools(amigo_swarm amigo_swarm_core "${AMIGO_SWARM_DIR}/src/tools")

# amigo_sim and amigo_bench_mission read the robot's mass properties and geometry from urdf/amigo.urdf
# through amigo_urdf (urdfdom adapter of amigo_dynamics, kept outside the C cores; issue 2 item 5), as
# amigo_attitude does in amigo_gnc's core.cmake (which includes urdf.cmake).
# resolve the package directory first: in catkin_ws/src it is a symlink, and REALPATH of ".../amigo_swarm/../.."
# collapses the ".." before following the link (it named catkin_ws/, not the repository)
get_filename_component(_amigo_swarm_dir_real "${AMIGO_SWARM_DIR}" REALPATH)
get_filename_component(_amigo_swarm_repo "${_amigo_swarm_dir_real}/../.." ABSOLUTE)
foreach(_t amigo_sim amigo_bench_mission)
  if(TARGET ${_t})
    target_link_libraries(${_t} PRIVATE amigo_urdf)
    target_compile_definitions(${_t} PRIVATE AMIGO_URDF_FILE="${_amigo_swarm_repo}/urdf/amigo.urdf")
  endif()
endforeach()
