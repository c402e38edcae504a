# The swarm's Cyclone DDS link (its own library, so that amigo_swarm_core stays libc/libm only):
# IDL types compiled by idlc at build time, the link library, its tools and tests.
include_guard(GLOBAL)
find_package(CycloneDDS QUIET CONFIG)
if(NOT CycloneDDS_FOUND)
  message(STATUS "amigo_swarm: Cyclone DDS not found (Debian cyclonedds-dev, cyclonedds-tools): the DDS link is not built")
  return()
endif()

set(AMIGO_SWARM_IDL_DIR "${CMAKE_CURRENT_BINARY_DIR}/amigo_swarm_idl")
file(MAKE_DIRECTORY "${AMIGO_SWARM_IDL_DIR}")
find_program(AMIGO_IDLC idlc REQUIRED)
add_custom_command(
  OUTPUT "${AMIGO_SWARM_IDL_DIR}/AmigoLink.c" "${AMIGO_SWARM_IDL_DIR}/AmigoLink.h"
  COMMAND ${CMAKE_COMMAND} -DIDLC=${AMIGO_IDLC} -DOUT=${AMIGO_SWARM_IDL_DIR}
          -DIDL=${AMIGO_SWARM_DIR}/idl/AmigoLink.idl -P "${AMIGO_SWARM_DIR}/cmake/idlc_strict.cmake"
  DEPENDS "${AMIGO_SWARM_DIR}/idl/AmigoLink.idl" "${AMIGO_SWARM_DIR}/cmake/idlc_strict.cmake"
  COMMENT "idlc AmigoLink.idl (every type's extensibility explicit)")

file(GLOB AMIGO_SWARM_DDS_SRC CONFIGURE_DEPENDS "${AMIGO_SWARM_DIR}/src/dds/*.c")
add_library(amigo_swarm_dds STATIC ${AMIGO_SWARM_DDS_SRC} "${AMIGO_SWARM_IDL_DIR}/AmigoLink.c")
amigo_core_options(amigo_swarm_dds)
# idlc's generated code is not ours: compile it without -Werror
set_source_files_properties("${AMIGO_SWARM_IDL_DIR}/AmigoLink.c" PROPERTIES COMPILE_OPTIONS "-Wno-error;-Wno-pedantic")
target_include_directories(amigo_swarm_dds PRIVATE "${AMIGO_SWARM_IDL_DIR}")
target_link_libraries(amigo_swarm_dds PUBLIC amigo_swarm_core CycloneDDS::ddsc)

# tools on the link: amigo_<stem> per src/dds/tools/<stem>.c
file(GLOB _amigo_dds_tools CONFIGURE_DEPENDS "${AMIGO_SWARM_DIR}/src/dds/tools/*.c")
foreach(_t ${_amigo_dds_tools})
  get_filename_component(_name "${_t}" NAME_WE)
  add_executable(amigo_${_name} "${_t}")
  amigo_core_options(amigo_${_name})
  target_link_libraries(amigo_${_name} PRIVATE amigo_swarm_dds)
  set_target_properties(amigo_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endforeach()

# Check tests of the link (test/dds/test_*.c) and the script tests (test/dds/test_*.sh, given the
# link node tool); the multi-host test needs root (it skips, exit 77, otherwise).
amigo_add_unit_tests(amigo_swarm_dds amigo_swarm_dds "${AMIGO_SWARM_DIR}/test/dds")
file(GLOB _amigo_dds_scripts CONFIGURE_DEPENDS "${AMIGO_SWARM_DIR}/test/dds/test_*.sh")
foreach(_s ${_amigo_dds_scripts})
  get_filename_component(_name "${_s}" NAME_WE)
  add_test(NAME amigo_swarm_dds_${_name} COMMAND bash "${_s}" "$<TARGET_FILE:amigo_link_node>")
  set_tests_properties(amigo_swarm_dds_${_name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS dds)
endforeach()
