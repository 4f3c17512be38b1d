# The pytest suite of the Python package, one CTest test per file (so `ctest -j2` runs them side
# by side). Included by python/CMakeLists.txt when pytest is there.
#
# In the sanitizer build the module carries ASan: Python itself does not, so ASan's runtime must
# be loaded first (LD_PRELOAD), and libstdc++ with it (else ASan's __cxa_throw interceptor finds
# no real __cxa_throw: python3 does not link libstdc++, and the first C++ exception aborts).
# The interpreter's own allocations at exit are not leaks of ours: detect_leaks=0. Dask's
# worker processes and the CLI the tests run inherit the environment.

set(_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "ROBOPACK_CLI=$<TARGET_FILE:robopack>"
  "ROBOPACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "LP_NUM_THREADS=0" "MESA_SHADER_CACHE_DISABLE=true")
if(ROBOPACK_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE _libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND _env "LD_PRELOAD=${_libasan} ${_libstdcxx}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

file(GLOB _pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
foreach(f ${_pytest_files})
  get_filename_component(_name ${f} NAME_WE)
  string(REPLACE "test_" "python_" _test ${_name})
  add_test(NAME ${_test}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${_test} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 900)
endforeach()
