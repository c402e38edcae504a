# Shared CMake helpers for the AMIGO C cores (included through amigo_dynamics/cmake/core.cmake).
include_guard(GLOBAL)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# GLOBAL: catkin_make builds every package in one CMake tree; the imported target must be visible in
# the amigo_gnc / amigo_swarm directories too (include_guard stops a second pkg_check_modules)
pkg_check_modules(AMIGO_CHECK REQUIRED IMPORTED_TARGET GLOBAL check)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Strict C11, no -ffast-math (GUIDE.md section 2).
function(amigo_core_options target)
  set_target_properties(${target} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                             POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic -Wshadow -Werror>)
  target_compile_definitions(${target} PRIVATE _XOPEN_SOURCE=700)
endfunction()

# One Check test program per test/unit/test_<module>.c, registered with ctest. Test helpers are headers in
# test/unit/support/ (the GLOB is not recursive and takes only test_*.c, so they are never test programs); each
# test program has its package's support/ and amigo_dynamics' (amigo_check.h, shared by every package) on its
# include path.
set(AMIGO_TEST_SUPPORT_DIR "${CMAKE_CURRENT_LIST_DIR}/../test/unit/support" CACHE INTERNAL
    "amigo_dynamics/test/unit/support: test helpers shared by the unit tests of every package")
function(amigo_add_unit_tests pkg core dir)
  file(GLOB _tests CONFIGURE_DEPENDS "${dir}/test_*.c")
  # test_urdf_*.c link the urdfdom adapter amigo_urdf: registered by amigo_dynamics/cmake/urdf.cmake
  list(FILTER _tests EXCLUDE REGEX "/test_urdf_[^/]*\\.c$")
  foreach(_t ${_tests})
    get_filename_component(_name "${_t}" NAME_WE)
    add_executable(${pkg}_${_name} "${_t}")
    amigo_core_options(${pkg}_${_name})
    target_link_libraries(${pkg}_${_name} PRIVATE ${core} PkgConfig::AMIGO_CHECK)
    target_include_directories(${pkg}_${_name} PRIVATE "${dir}/support" "${AMIGO_TEST_SUPPORT_DIR}")
    add_test(NAME ${pkg}_${_name} COMMAND ${pkg}_${_name})
    set_tests_properties(${pkg}_${_name} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=300" LABELS core)
  endforeach()
endfunction()

# One command-line program amigo_<stem> per src/tools/<stem>.c. Stems beginning with '_' are shared
# helpers of the package's tools: compiled into every tool of that package, never a tool themselves.
# Every tool also links amigo_dynamics_toolsupport (src/amigo_dynamics/src/tools/support: the
# command-line support all packages' tools share, amigo_tool.h), defined in amigo_dynamics/cmake/core.cmake.
function(amigo_add_tools pkg core dir)
  file(GLOB _tools CONFIGURE_DEPENDS "${dir}/*.c")
  file(GLOB _helpers CONFIGURE_DEPENDS "${dir}/_*.c")
  if(_helpers)
    list(REMOVE_ITEM _tools ${_helpers})
  endif()
  foreach(_t ${_tools})
    get_filename_component(_name "${_t}" NAME_WE)
    add_executable(amigo_${_name} "${_t}" ${_helpers})
    amigo_core_options(amigo_${_name})
    target_link_libraries(amigo_${_name} PRIVATE ${core})
    if(TARGET amigo_dynamics_toolsupport)
      target_link_libraries(amigo_${_name} PRIVATE amigo_dynamics_toolsupport)
    endif()
    set_target_properties(amigo_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  endforeach()
endfunction()
