find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  robopack_add_test(serve_${_name} SOURCES ${_src} DEPS robopack::serve robopack::io PkgConfig::HTTPLIB)
  target_compile_options(serve_${_name} PRIVATE ${ROBOPACK_HTTPLIB_WARNING_FIX})  # src/serve/CMakeLists.txt
endforeach()

# The running `robopack serve` process: every route's responses against schemas/openapi.json,
# kill -9 during a running job and a restart that reports every accepted job, SIGTERM's exit 0.
find_program(ROBOPACK_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ROBOPACK_SYSTEM_PYTHON)
  foreach(_check openapi kill9)
    add_test(NAME serve_${_check}
      COMMAND ${ROBOPACK_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_service.py ${_check}
              ${PROJECT_SOURCE_DIR} $<TARGET_FILE:robopack> ${CMAKE_CURRENT_BINARY_DIR}/work_${_check})
    set_tests_properties(serve_${_check} PROPERTIES TIMEOUT 300 ${ROBOPACK_TEST_PROPERTIES})
  endforeach()
endif()
