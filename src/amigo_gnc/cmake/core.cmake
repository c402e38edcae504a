# The ROS-free C11 core of amigo_gnc: library, unit tests (Check, via ctest) and CLI tools.
include_guard(GLOBAL)
get_filename_component(AMIGO_GNC_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
# Dependencies point one way (GUIDE.md 1): this core builds on the amigo_dynamics core.
include("${AMIGO_GNC_DIR}/../amigo_dynamics/cmake/core.cmake")

file(GLOB AMIGO_GNC_CORE_SRC CONFIGURE_DEPENDS "${AMIGO_GNC_DIR}/src/core/*.c")
if(AMIGO_GNC_CORE_SRC)
  add_library(amigo_gnc_core STATIC ${AMIGO_GNC_CORE_SRC})
  amigo_core_options(amigo_gnc_core)
  target_include_directories(amigo_gnc_core PUBLIC "${AMIGO_GNC_DIR}/include")
  set(_amigo_gnc_link PUBLIC)
else() # no modules yet
  add_library(amigo_gnc_core INTERFACE)
  target_include_directories(amigo_gnc_core INTERFACE "${AMIGO_GNC_DIR}/include")
  set(_amigo_gnc_link INTERFACE)
endif()
# libyaml (Debian libyaml-dev) for asmc_yaml.c, found as amigo_swarm's core.cmake does (find_package(PkgConfig)
# again: its variables are directory-scoped, and under catkin_make this is not amigo_common.cmake's directory)
find_package(PkgConfig REQUIRED)
pkg_check_modules(AMIGO_YAML REQUIRED IMPORTED_TARGET GLOBAL yaml-0.1)
target_link_libraries(amigo_gnc_core ${_amigo_gnc_link} amigo_dynamics_core PkgConfig::AMIGO_YAML)

amigo_add_unit_tests(amigo_gnc amigo_gnc_core "${AMIGO_GNC_DIR}/test/unit")
amigo_add_tools(amigo_gnc amigo_gnc_core "${AMIGO_GNC_DIR}/src/tools")

# Script-level check (issue 5): plan with amigo_hop, re-fly each burn-end state with
# amigo_propagate --stop-on-impact, landing within 0.25 m of the target.
add_test(NAME amigo_gnc_hop_propagate_check
         COMMAND bash "${AMIGO_GNC_DIR}/test/scripts/hop_propagate_check.sh" "${CMAKE_BINARY_DIR}/bin")
set_tests_properties(amigo_gnc_hop_propagate_check PROPERTIES LABELS core TIMEOUT 600)

# Command-line checks of amigo_hop (issue 5 item 5: JSON keys, refusals exit 1, bad input exit 2).
add_test(NAME amigo_gnc_hop_cli_check
         COMMAND bash "${AMIGO_GNC_DIR}/test/scripts/hop_cli_check.sh" "${CMAKE_BINARY_DIR}/bin")
set_tests_properties(amigo_gnc_hop_cli_check PROPERTIES LABELS core TIMEOUT 300)

# amigo_attitude reads the robot's inertia and nozzle arms, amigo_hop its default mass, from
# urdf/amigo.urdf through amigo_urdf (urdfdom adapter of amigo_dynamics, kept outside the C cores).
include("${AMIGO_GNC_DIR}/../amigo_dynamics/cmake/urdf.cmake")
# resolve the package directory first: in catkin_ws/src it is a symlink, and REALPATH of ".../amigo_gnc/../.."
# collapses the ".." before following the link (it named catkin_ws/, not the repository)
get_filename_component(_amigo_gnc_dir_real "${AMIGO_GNC_DIR}" REALPATH)
get_filename_component(_amigo_gnc_repo "${_amigo_gnc_dir_real}/../.." ABSOLUTE)
foreach(_t amigo_attitude amigo_hop)
  target_link_libraries(${_t} PRIVATE amigo_urdf)
  target_compile_definitions(${_t} PRIVATE AMIGO_URDF_FILE="${_amigo_gnc_repo}/urdf/amigo.urdf")
endforeach()

# test_asmc_yaml reads the repository's config/asmc.yaml (the gains file the programs use)
if(TARGET amigo_gnc_test_asmc_yaml)
  target_compile_definitions(amigo_gnc_test_asmc_yaml PRIVATE AMIGO_CONFIG_DIR="${_amigo_gnc_repo}/config")
endif()
