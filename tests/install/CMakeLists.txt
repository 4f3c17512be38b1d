# The installed package, used as a user would (docs/build.md): `cmake --install` into a fresh
# prefix outside the build and source trees, the prefix moved, examples/api/ configured and built
# against it as a separate CMake project and run on the paper order, and the installed CLI run
# from the moved prefix with its own data. consumer_test.cmake says what is checked.
get_property(_modules GLOBAL PROPERTY ROBOPACK_MODULES)
string(REPLACE ";" "," _modules "${_modules}")
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
          -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX=${CMAKE_CXX_COMPILER}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -DMODULES=${_modules}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 ${ROBOPACK_TEST_PROPERTIES})
