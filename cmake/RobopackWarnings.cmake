# robopack_set_warnings(<target>): the project's warning set, applied per target.
include(${CMAKE_CURRENT_LIST_DIR}/RobopackBuildSpeed.cmake)
add_library(robopack_options INTERFACE)
add_library(robopack::options ALIAS robopack_options)
target_compile_options(robopack_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
  # GCC 12 reports impossible memcpy overlaps inside libstdc++'s std::string at -O2/-O3
  # (GCC bugs 105329 and 105651, false positives); the warning stays on for other compilers.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  $<$<BOOL:${ROBOPACK_WARNINGS_AS_ERRORS}>:-Werror>)
if(ROBOPACK_SANITIZE)
  target_compile_options(robopack_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(ROBOPACK_SANITIZE_OPT)
    target_compile_options(robopack_options INTERFACE "$<$<NOT:$<CONFIG:Debug>>:${ROBOPACK_SANITIZE_OPT}>")
  endif()
  target_link_options(robopack_options INTERFACE -fsanitize=address,undefined)
endif()

# robopack_add_module(<name> SOURCES ... DEPS ...): a static library robopack_<name>,
# aliased robopack::<name>, with the public include folder and the warning set. Every module is
# installed and exported as robopack::<name> and linked by the umbrella robopack::robopack
# (cmake/RobopackInstall.cmake, which reads the list ROBOPACK_MODULES).
function(robopack_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(robopack_${name} STATIC ${ARG_SOURCES})
  add_library(robopack::${name} ALIAS robopack_${name})
  target_include_directories(robopack_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(robopack_${name} PUBLIC ${ARG_DEPS} PRIVATE robopack::options ${ARG_PRIVATE_DEPS})
  set_target_properties(robopack_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY ROBOPACK_MODULES ${name})
  robopack_pch_group(lib PIC HEADERS <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
                     LINK Eigen3::Eigen nlohmann_json::nlohmann_json)
  robopack_use_pch(robopack_${name} lib)
endfunction()

# The environment of every test: Mesa's llvmpipe renders in the calling thread and keeps no
# shader cache, so a test process that rendered has no threads of Mesa's left at exit. With them
# LeakSanitizer's exit check stops a process whose driver threads are being torn down, and its
# tracer now and then crashes ("Tracer caught signal 11", google/sanitizers#1353): a failed test
# that passed. One variable each in ENVIRONMENT and ENVIRONMENT_MODIFICATION: a list does not
# survive gtest_discover_tests' PROPERTIES.
set(ROBOPACK_TEST_PROPERTIES ENVIRONMENT LP_NUM_THREADS=0 ENVIRONMENT_MODIFICATION MESA_SHADER_CACHE_DISABLE=set:true)

# robopack_add_test(<name> SOURCES ... DEPS ...): a GoogleTest executable registered with CTest.
function(robopack_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  robopack_pch_group(test HEADERS <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>
                     LINK GTest::gtest Eigen3::Eigen nlohmann_json::nlohmann_json
                     DEFINITIONS ROBOPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                 ROBOPACK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  robopack_use_pch(${name} test)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main robopack::options)
  target_compile_definitions(${name} PRIVATE
    ROBOPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROBOPACK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ${ROBOPACK_TEST_PROPERTIES})
endfunction()
