# Build time (docs/build.md): precompiled headers for the heavy third-party headers, and the
# optimisation / debug-info level of the sanitizer build. Included by cmake/RobopackWarnings.cmake.

# All three are off by default (a build is as before); scripts/test, i.e. CI, turns them on:
# PCH and -O1 -g1 in the sanitizer build, unity batches in both. Pass the same options to a
# build of your own to get CI's. Release does not use the PCH: GCC 12 then reports libstdc++'s
# std::string -Wstringop-overflow false positive at -O3 in units that take the standard headers
# from a PCH (their system-header status is lost).
option(ROBOPACK_PCH "Precompile the heavy third-party headers (Eigen, nlohmann/json, CLI11, GoogleTest)" OFF)
option(ROBOPACK_UNITY "Compile the CLI's subcommands (apps/robopack) as unity batches" OFF)

# The sanitizer build's optimisation and debug flags, after the build type's (not in Debug);
# CI uses "-O1;-g1": ASan's recommended level, line tables for file:line in every stack trace,
# about a third less compile time than RelWithDebInfo's -O2 -g, whose variable-location
# tracking is much of the difference. Empty: the build type's flags.
set(ROBOPACK_SANITIZE_OPT "" CACHE STRING
    "Optimisation and debug flags of the sanitizer build, e.g. -O1;-g1 (empty: the build type's)")

# Standard headers used by most units; cheap to load from a PCH, a few seconds to parse each time.
set(ROBOPACK_PCH_STD
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <numbers> <optional> <random> <set> <sstream> <stdexcept> <string>
  <string_view> <utility> <vector>)

# robopack_pch_group(<group> <headers>... LINK <libs>...): an object library robopack_pch_<group>
# holding one precompiled header that targets of the same kind reuse (robopack_use_pch). Its
# flags match theirs (the warning set, the sanitizers, PIC for the libraries); GCC refuses a PCH
# built with other flags, and -Winvalid-pch with -Werror makes that an error, not a slow build.
function(robopack_pch_group group)
  cmake_parse_arguments(ARG "PIC" "" "HEADERS;LINK;DEFINITIONS" ${ARGN})
  if(NOT ROBOPACK_PCH OR TARGET robopack_pch_${group})
    return()
  endif()
  add_library(robopack_pch_${group} OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch_anchor.cpp)
  target_link_libraries(robopack_pch_${group} PRIVATE ${ARG_LINK} robopack::options)
  target_compile_definitions(robopack_pch_${group} PRIVATE ${ARG_DEFINITIONS})
  target_precompile_headers(robopack_pch_${group} PRIVATE ${ROBOPACK_PCH_STD} ${ARG_HEADERS})
  if(ARG_PIC)
    set_target_properties(robopack_pch_${group} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()

# robopack_use_pch(<target> <group>)
function(robopack_use_pch target group)
  if(ROBOPACK_PCH)
    target_precompile_headers(${target} REUSE_FROM robopack_pch_${group})
  endif()
endfunction()
