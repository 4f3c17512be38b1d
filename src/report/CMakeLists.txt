# Module 'report': the self-contained HTML report (include/robopack/io/report.hpp,
# src/io/report.cpp; the arm: report_robot.hpp/.cpp) with the viewer of viewer/ embedded at build time.
#
# With ROBOPACK_BUILD_VIEWER (default ON when npm is found):
#   1. `npm ci` in viewer/, only when viewer/node_modules is missing or older than the
#      lock file (its stamp is npm's own node_modules/.package-lock.json);
#   2. `npm run build` (Vite, library/IIFE mode) -> <build>/viewer/viewer.js, one script
#      with three.js and the CSS inlined;
#   3. embed_viewer.cmake turns it into viewer_bundle.cpp (one raw string literal).
# Without it the library has an empty viewer and `robopack report` refuses clearly.

find_program(ROBOPACK_NPM npm)
find_program(ROBOPACK_NODE node)
if(ROBOPACK_NPM AND ROBOPACK_NODE)
  set(_viewer_default ON)
else()
  set(_viewer_default OFF)
endif()
option(ROBOPACK_BUILD_VIEWER "Build the report's 3D viewer (needs Node.js and npm)" ${_viewer_default})

set(ROBOPACK_VIEWER_DIR ${PROJECT_SOURCE_DIR}/viewer)
set(_bundle_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp)

if(ROBOPACK_BUILD_VIEWER)
  if(NOT ROBOPACK_NPM OR NOT ROBOPACK_NODE)
    message(FATAL_ERROR "ROBOPACK_BUILD_VIEWER is ON but node/npm were not found "
                        "(install Debian's nodejs and npm, or pass -DROBOPACK_BUILD_VIEWER=OFF)")
  endif()
  set(_stamp ${ROBOPACK_VIEWER_DIR}/node_modules/.package-lock.json)
  add_custom_command(
    OUTPUT ${_stamp}
    COMMAND ${ROBOPACK_NPM} ci --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
    DEPENDS ${ROBOPACK_VIEWER_DIR}/package-lock.json ${ROBOPACK_VIEWER_DIR}/package.json
    WORKING_DIRECTORY ${ROBOPACK_VIEWER_DIR}
    COMMENT "viewer: npm ci"
    VERBATIM)

  set(ROBOPACK_VIEWER_JS ${CMAKE_BINARY_DIR}/viewer/viewer.js)
  set(ROBOPACK_VIEWER_JS ${ROBOPACK_VIEWER_JS} PARENT_SCOPE)
  file(GLOB _viewer_src CONFIGURE_DEPENDS ${ROBOPACK_VIEWER_DIR}/src/*)
  add_custom_command(
    OUTPUT ${ROBOPACK_VIEWER_JS}
    COMMAND ${CMAKE_COMMAND} -E env ROBOPACK_VIEWER_OUT=${CMAKE_BINARY_DIR}/viewer
            ${ROBOPACK_NPM} run --silent build
    DEPENDS ${_stamp} ${_viewer_src} ${ROBOPACK_VIEWER_DIR}/vite.config.js
    WORKING_DIRECTORY ${ROBOPACK_VIEWER_DIR}
    COMMENT "viewer: vite build -> ${ROBOPACK_VIEWER_JS}"
    VERBATIM)
  add_custom_target(robopack_viewer DEPENDS ${ROBOPACK_VIEWER_JS})
  set(_embed_in ${ROBOPACK_VIEWER_JS})
else()
  set(_embed_in "")
endif()

add_custom_command(
  OUTPUT ${_bundle_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${_embed_in} -DOUT=${_bundle_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_viewer.cmake
  DEPENDS ${_embed_in} ${CMAKE_CURRENT_SOURCE_DIR}/embed_viewer.cmake
  COMMENT "viewer: embedding the bundle"
  VERBATIM)
# One string literal longer than the 64 KiB ISO C++ asks compilers to support (GCC and
# Clang take it).
set_source_files_properties(${_bundle_cpp} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

robopack_add_module(report
  SOURCES ${PROJECT_SOURCE_DIR}/src/io/report.cpp ${PROJECT_SOURCE_DIR}/src/io/report_robot.cpp ${_bundle_cpp}
  DEPS robopack::core robopack::arrange robopack::io robopack::robot robopack::motion nlohmann_json::nlohmann_json)
target_compile_definitions(robopack_report PUBLIC
  ROBOPACK_HAS_VIEWER=$<BOOL:${ROBOPACK_BUILD_VIEWER}>)
