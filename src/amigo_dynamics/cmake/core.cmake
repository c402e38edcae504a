# The ROS-free C11 core of amigo_dynamics: library, unit tests (Check, via ctest) and CLI tools.
# Included by this package's CMakeLists.txt, and by the cores that depend on it
# (amigo_gnc, amigo_swarm), so that each of them builds standalone with plain CMake.
include_guard(GLOBAL)
get_filename_component(AMIGO_DYNAMICS_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
include("${CMAKE_CURRENT_LIST_DIR}/amigo_common.cmake")

# SUNDIALS 6.4 (Debian libsundials-dev): plain find_library, the exported config references
# static archives Debian may not ship.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
foreach(_lib cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixband sunlinsolband)
  find_library(SUNDIALS_${_lib}_LIBRARY NAMES sundials_${_lib} REQUIRED)
  list(APPEND AMIGO_SUNDIALS_LIBRARIES ${SUNDIALS_${_lib}_LIBRARY})
endforeach()

file(GLOB AMIGO_DYNAMICS_CORE_SRC CONFIGURE_DEPENDS "${AMIGO_DYNAMICS_DIR}/src/core/*.c")
add_library(amigo_dynamics_core STATIC ${AMIGO_DYNAMICS_CORE_SRC})
amigo_core_options(amigo_dynamics_core)
target_include_directories(amigo_dynamics_core PUBLIC "${AMIGO_DYNAMICS_DIR}/include" ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(amigo_dynamics_core PUBLIC ${AMIGO_SUNDIALS_LIBRARIES} Threads::Threads m)
target_compile_definitions(amigo_dynamics_core PUBLIC AMIGO_DATA_DIR="${AMIGO_DYNAMICS_DIR}/data")

# GRAV: the polyhedron-gravity AVX2+FMA kernel (runtime-dispatched, scalar fallback): only this
# one file gets -mavx2 -mfma.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties("${AMIGO_DYNAMICS_DIR}/src/core/polygrav_avx2.c" PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
endif()

# Command-line support shared by the tools of every package (amigo_tool.h; prints, so not in the core).
file(GLOB AMIGO_DYNAMICS_TOOLSUPPORT_SRC CONFIGURE_DEPENDS "${AMIGO_DYNAMICS_DIR}/src/tools/support/*.c")
add_library(amigo_dynamics_toolsupport STATIC ${AMIGO_DYNAMICS_TOOLSUPPORT_SRC})
amigo_core_options(amigo_dynamics_toolsupport)
target_include_directories(amigo_dynamics_toolsupport PUBLIC "${AMIGO_DYNAMICS_DIR}/src/tools/support")
target_link_libraries(amigo_dynamics_toolsupport PUBLIC amigo_dynamics_core)

amigo_add_unit_tests(amigo_dynamics amigo_dynamics_core "${AMIGO_DYNAMICS_DIR}/test/unit")
amigo_add_tools(amigo_dynamics amigo_dynamics_core "${AMIGO_DYNAMICS_DIR}/src/tools")

# Script-level check of the CLI tools (issues 3 and 4: --help, bad inputs, CSV formats, --stop-on-impact
# ending on the mesh).
add_test(NAME amigo_dynamics_tools_cli_check
         COMMAND bash "${AMIGO_DYNAMICS_DIR}/test/scripts/tools_cli_check.sh" "${CMAKE_BINARY_DIR}/bin")
set_tests_properties(amigo_dynamics_tools_cli_check PROPERTIES LABELS core TIMEOUT 300)
