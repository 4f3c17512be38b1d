# The fuzz targets of robopack's readers (docs/validation.md, "Fuzzing"): a small build of its
# own with clang and libFuzzer (Debian's clang-15, libfuzzer-15-dev), the code under test
# compiled with clang too, under AddressSanitizer + UndefinedBehaviorSanitizer. It builds only
# what the readers need (core, rules, two files of arrange, the io readers, the trajectory
# reader and its checks, the options' checks and the service's request reader): no MuJoCo,
# OMPL, FCL or HTTP server. Driven by scripts/fuzz [SECONDS].
cmake_minimum_required(VERSION 3.20)
project(robopack_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (scripts/fuzz configures clang++-15)")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(robopack_readers STATIC
  ${ROOT}/src/core/geometry.cpp ${ROOT}/src/core/item.cpp ${ROOT}/src/core/order.cpp
  ${ROOT}/src/core/orientation.cpp ${ROOT}/src/core/rule.cpp ${ROOT}/src/core/status.cpp ${ROOT}/src/rules/engine.cpp
  ${ROOT}/src/arrange/sequence.cpp ${ROOT}/src/arrange/metrics.cpp
  ${ROOT}/src/io/order_json.cpp ${ROOT}/src/io/plan_json.cpp ${ROOT}/src/io/cell_json.cpp ${ROOT}/src/io/data_dir.cpp
  ${ROOT}/src/sim/execute_io.cpp ${ROOT}/src/sim/trajectory_check.cpp ${ROOT}/src/sim/options.cpp
  ${ROOT}/src/robot/ik_solver.cpp ${ROOT}/src/pack/options.cpp ${ROOT}/src/serve/requests.cpp)
target_include_directories(robopack_readers PUBLIC ${ROOT}/include)
target_compile_options(robopack_readers PUBLIC -O1 -g ${SANITIZE} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(robopack_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

foreach(target order plan cell trajectory batch request)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE ROBOPACK_SOURCE_DIR="${ROOT}")
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${SANITIZE})
  target_link_libraries(fuzz_${target} PRIVATE robopack_readers)
endforeach()
