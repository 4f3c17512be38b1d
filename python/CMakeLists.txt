# The Python package `robopack` (docs/python.md): the native module robopack._robopack
# (pybind11, over the library) and the pure-Python parts (robopack/*.py, stubs), laid out as
# an importable package in <build>/python/robopack and installed by `cmake --install` into
# <prefix>/${ROBOPACK_PYTHON_INSTALL_DIR}/robopack.
#
# Debian's python3 (/usr/bin/python3) is the default interpreter: Dask and pytest come from
# Debian's packages and are only there (a pyenv python3 on PATH would lack them).

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the robopack module")
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(_python_default ON)
else()
  set(_python_default OFF)
endif()
option(ROBOPACK_BUILD_PYTHON "Build the Python module (needs pybind11 and Python's headers)" ${_python_default})
if(NOT ROBOPACK_BUILD_PYTHON)
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ROBOPACK_BUILD_PYTHON is ON but Python 3's headers or pybind11 were not found "
                      "(install Debian's python3-dev pybind11-dev python3-pybind11, or pass -DROBOPACK_BUILD_PYTHON=OFF)")
endif()

set(ROBOPACK_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the package robopack/, relative to the prefix")

set(_pkg ${PROJECT_BINARY_DIR}/python/robopack)
# Over the library's public API only (robopack/robopack.hpp: robopack::pack and the modules below it; not serve).
pybind11_add_module(robopack_python MODULE
  src/module.cpp src/objects.cpp src/functions.cpp src/pack.cpp src/json_py.cpp)
target_link_libraries(robopack_python PRIVATE robopack::pack nlohmann_json::nlohmann_json robopack::options)
set_target_properties(robopack_python PROPERTIES
  OUTPUT_NAME _robopack
  LIBRARY_OUTPUT_DIRECTORY ${_pkg}
  CXX_VISIBILITY_PRESET hidden)

# The pure-Python files beside the native module, so that PYTHONPATH=<build>/python imports it.
set(ROBOPACK_PYTHON_FILES __init__.py __init__.pyi distributed.py distributed.pyi py.typed)
foreach(f ${ROBOPACK_PYTHON_FILES})
  configure_file(robopack/${f} ${_pkg}/${f} COPYONLY)
endforeach()

install(TARGETS robopack_python LIBRARY DESTINATION ${ROBOPACK_PYTHON_INSTALL_DIR}/robopack COMPONENT python)
list(TRANSFORM ROBOPACK_PYTHON_FILES PREPEND robopack/ OUTPUT_VARIABLE _py_sources)
install(FILES ${_py_sources} DESTINATION ${ROBOPACK_PYTHON_INSTALL_DIR}/robopack COMPONENT python)

# The pytest suite (python/tests) as CTest tests, when Debian's pytest is there.
if(ROBOPACK_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest EQUAL 0)
    include(${CMAKE_CURRENT_SOURCE_DIR}/tests/pytest.cmake)
  else()
    message(STATUS "robopack: no pytest for ${Python3_EXECUTABLE}; the Python tests are not registered")
  endif()
endif()
