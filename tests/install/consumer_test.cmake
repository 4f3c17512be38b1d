# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DGENERATOR=... -DCXX=... -DBUILD_TYPE=... -DMODULES=a,b,...
#       [-DLAUNCHER=...] -P consumer_test.cmake
# 1. `cmake --install BUILD_DIR --prefix P` into a fresh folder under the temporary folder (out
#    of reach of the build and source trees), then P is moved: the package must be relocatable.
# 2. The layout: libraries, headers, config + version file, bin/robopack, the data.
# 3. No source path built in: bin/robopack does not contain "<SOURCE_DIR>/data".
# 4. examples/api/ configured with find_package(robopack) against the moved prefix, built, and
#    run on a copy of examples/paper/order.json: it must pack the 11 items.
# 5. The installed CLI plans that order and plans its motions, which reads the bundled cell
#    and robots: they can only come from the moved prefix (ROBOPACK_DATA_DIR unset, run from
#    the work folder).
# The work folder is removed when every check passed and kept (its path printed) otherwise.
cmake_minimum_required(VERSION 3.25)
foreach(v BUILD_DIR SOURCE_DIR GENERATOR CXX)
  if(NOT ${v})
    message(FATAL_ERROR "consumer_test.cmake: -D${v}=... is missing")
  endif()
endforeach()

set(tmp "$ENV{TMPDIR}")
if(NOT tmp)
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 10 ALPHABET abcdefghijklmnopqrstuvwxyz0123456789 tag)
set(work "${tmp}/robopack-install-test-${tag}")
file(MAKE_DIRECTORY "${work}")
set(prefix "${work}/prefix")

function(fail what)
  message(FATAL_ERROR "install_consumer: ${what}\n(work folder kept: ${work})")
endfunction()

# run(<name> <command>...): runs it in the work folder without ROBOPACK_DATA_DIR; stdout in
# ${name}_out; fails with the output on a non-zero exit.
function(run name)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=ROBOPACK_DATA_DIR ${ARGN}
                  WORKING_DIRECTORY "${work}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    fail("${name} failed (exit ${rc}): ${cmd}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(${name}_out "${out}" PARENT_SCOPE)
endfunction()

# 1. Install, then move the prefix.
run(install ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${work}/installed")
file(RENAME "${work}/installed" "${prefix}")

# 2. The layout.
file(GLOB libs "${prefix}/lib*/librobopack_*.a" "${prefix}/lib*/*/librobopack_*.a")
file(GLOB configs "${prefix}/lib*/cmake/robopack/robopackConfig.cmake"
     "${prefix}/lib*/*/cmake/robopack/robopackConfig.cmake")
string(REPLACE "," ";" modules "${MODULES}")
if(NOT modules)
  fail("-DMODULES=... (the modules, comma-separated) is missing")
endif()
foreach(module IN LISTS modules)
  if(NOT libs MATCHES "librobopack_${module}\\.a")
    fail("no librobopack_${module}.a under ${prefix}")
  endif()
endforeach()
foreach(f bin/robopack include/robopack/core/order.hpp include/robopack/io/data_dir.hpp
          share/robopack/data/cells/default.json share/robopack/data/robots/iiwa14.urdf
          share/doc/robopack/LICENSE)
  if(NOT EXISTS "${prefix}/${f}")
    fail("${prefix}/${f} was not installed")
  endif()
endforeach()
list(LENGTH configs n)
if(NOT n EQUAL 1)
  fail("expected one robopackConfig.cmake under ${prefix}, found: ${configs}")
endif()
get_filename_component(config_dir "${configs}" DIRECTORY)
if(NOT EXISTS "${config_dir}/robopackConfigVersion.cmake")
  fail("no robopackConfigVersion.cmake beside ${configs}")
endif()

# 3. No source path built in.
execute_process(COMMAND grep -c -a -F "${SOURCE_DIR}/data" "${prefix}/bin/robopack"
                OUTPUT_VARIABLE hits OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(rc EQUAL 0)
  fail("${prefix}/bin/robopack contains the source path ${SOURCE_DIR}/data (${hits} lines)")
endif()

# 4. The consumer project against the moved prefix.
file(COPY "${SOURCE_DIR}/examples/paper/order.json" DESTINATION "${work}")
set(cfg -S "${SOURCE_DIR}/examples/api" -B "${work}/consumer" -G "${GENERATOR}"
        "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_PREFIX_PATH=${prefix}")
if(BUILD_TYPE)
  list(APPEND cfg "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(LAUNCHER)
  list(APPEND cfg "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(configure ${CMAKE_COMMAND} ${cfg})
file(STRINGS "${work}/consumer/CMakeCache.txt" found REGEX "^robopack_DIR:")
if(NOT found MATCHES "${prefix}")
  fail("the consumer found robopack elsewhere than ${prefix}: ${found}")
endif()
run(build ${CMAKE_COMMAND} --build "${work}/consumer")
run(example "${work}/consumer/robopack_api_example" order.json)
message(STATUS "robopack_api_example:\n${example_out}")
if(NOT example_out MATCHES ": ok, packed 11 of 11 items" OR NOT example_out MATCHES "canned-food")
  fail("unexpected output of robopack_api_example:\n${example_out}")
endif()

# 5. The installed CLI with its own data.
run(plan "${prefix}/bin/robopack" plan order.json -o plan.json)
run(motion "${prefix}/bin/robopack" motion order.json plan.json -o motion.json
    --reach-cache "${work}/reachability.bin")
if(NOT EXISTS "${work}/motion.json")
  fail("robopack motion wrote no motion.json:\n${motion_out}")
endif()

file(REMOVE_RECURSE "${work}")
message(STATUS "install_consumer: all checks passed")
