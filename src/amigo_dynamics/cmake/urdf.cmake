# URDF mass-properties adapter (include/amigo_dynamics/urdf_model.h, src/urdf/urdf_model.cpp): its own
# small C++17 library `amigo_urdf` over urdfdom (Debian liburdfdom-dev), so that the C core
# amigo_dynamics_core keeps no urdfdom dependency. Included from this package's CMakeLists.txt, both
# standalone and under catkin; consumers link amigo_urdf explicitly (the dynamics node does).
include_guard(GLOBAL)
get_filename_component(_amigo_urdf_pkg "${CMAKE_CURRENT_LIST_DIR}/.." REALPATH)
# repo root (the catkin_ws/src symlinks resolve to the real tree): urdf/amigo.urdf lives there
get_filename_component(AMIGO_REPO_ROOT "${_amigo_urdf_pkg}/../.." REALPATH)

find_package(PkgConfig REQUIRED)
pkg_check_modules(AMIGO_URDFDOM REQUIRED IMPORTED_TARGET GLOBAL urdfdom)

add_library(amigo_urdf STATIC "${_amigo_urdf_pkg}/src/urdf/urdf_model.cpp")
set_target_properties(amigo_urdf PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                            POSITION_INDEPENDENT_CODE ON)
target_compile_options(amigo_urdf PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)
target_include_directories(amigo_urdf PUBLIC "${_amigo_urdf_pkg}/include")
# amigo_dynamics_core provides amigo_status_str / amigo_errbuf_set (status.c)
target_link_libraries(amigo_urdf PUBLIC amigo_dynamics_core PRIVATE PkgConfig::AMIGO_URDFDOM)

# Its Check test (test/unit/test_urdf_model.c) is excluded from the core's test GLOB (amigo_common.cmake:
# test_urdf_*.c need amigo_urdf) and registered here.
set(_amigo_urdf_test "${_amigo_urdf_pkg}/test/unit/test_urdf_model.c")
if(EXISTS "${_amigo_urdf_test}")
  add_executable(amigo_dynamics_test_urdf_model "${_amigo_urdf_test}")
  amigo_core_options(amigo_dynamics_test_urdf_model)
  target_link_libraries(amigo_dynamics_test_urdf_model PRIVATE amigo_urdf PkgConfig::AMIGO_CHECK)
  target_include_directories(amigo_dynamics_test_urdf_model PRIVATE "${AMIGO_TEST_SUPPORT_DIR}")
  target_compile_definitions(amigo_dynamics_test_urdf_model PRIVATE
    AMIGO_URDF_FILE="${AMIGO_REPO_ROOT}/urdf/amigo.urdf"
    AMIGO_URDF_GEN="${AMIGO_REPO_ROOT}/urdf/gen_urdf.py")
  add_test(NAME amigo_dynamics_test_urdf_model COMMAND amigo_dynamics_test_urdf_model)
  set_tests_properties(amigo_dynamics_test_urdf_model PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=300" LABELS core)
endif()
