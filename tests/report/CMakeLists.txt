# The report (robopack::report) and `robopack report`: GoogleTest files test_*.cpp, plus the
# browser test of the viewer (viewer/tests/browser.test.mjs: headless Debian Chromium via
# playwright-core, network off) when the viewer is built.
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  robopack_add_test(report_${_name} SOURCES ${_src} DEPS robopack::report robopack_cli robopack::io robopack::io_motion robopack::motion)
endforeach()

if(ROBOPACK_BUILD_VIEWER)
  add_test(NAME report_browser
    COMMAND ${ROBOPACK_NODE} ${PROJECT_SOURCE_DIR}/viewer/tests/browser.test.mjs
            --robopack $<TARGET_FILE:robopack> --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(report_browser PROPERTIES TIMEOUT 240 LABELS browser ${ROBOPACK_TEST_PROPERTIES})
endif()
