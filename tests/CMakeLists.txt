# One test executable per tests/<module>/test_*.cpp, linked with that module's libraries.
foreach(module core rules arrange io cli robot motion sim report pack serve)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The JSON Schemas kept honest against the bundled orders and robopack's own output.
find_program(ROBOPACK_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ROBOPACK_SYSTEM_PYTHON)
  add_test(NAME schema_check
    COMMAND ${ROBOPACK_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schemas.py
            ${PROJECT_SOURCE_DIR} $<TARGET_FILE:robopack> ${CMAKE_CURRENT_BINARY_DIR}/schema_work)
  set_tests_properties(schema_check PROPERTIES TIMEOUT 300 ${ROBOPACK_TEST_PROPERTIES})
endif()

# The installed package and a consumer project built against it (examples/api/).
add_subdirectory(install)
