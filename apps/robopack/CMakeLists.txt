# The CLI as a library (so tests can drive it in-process) plus a thin executable.
add_library(robopack_cli STATIC
  cli.cpp planning.cpp cmd_plan.cpp cmd_evaluate.cpp cmd_pack.cpp cmd_table7.cpp
  cmd_generate.cpp cmd_bench.cpp cmd_batch.cpp cmd_verify.cpp cmd_motion.cpp cmd_report.cpp
  cmd_execute.cpp cmd_serve.cpp cmd_cell.cpp cmd_import_order.cpp)
target_include_directories(robopack_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robopack_cli
  PUBLIC CLI11::CLI11 robopack::core
  PRIVATE robopack::core robopack::rules robopack::arrange robopack::io robopack::robot robopack::motion robopack::io_motion robopack::report robopack::sim robopack::pack robopack::serve robopack::options)

add_executable(robopack main.cpp)
target_link_libraries(robopack PRIVATE robopack_cli robopack::options)
set_target_properties(robopack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Precompiled Eigen, nlohmann/json and CLI11 for the subcommands and main.cpp (docs/build.md).
robopack_pch_group(cli HEADERS <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <CLI/CLI.hpp>
                   LINK Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11)
robopack_use_pch(robopack_cli cli)
robopack_use_pch(robopack cli)
# The subcommands compiled as two unity batches: they instantiate the same CLI11 and JSON code,
# which one batch compiles once instead of thirteen times (ROBOPACK_UNITY=OFF: one unit each).
set_target_properties(robopack_cli PROPERTIES UNITY_BUILD ${ROBOPACK_UNITY} UNITY_BUILD_BATCH_SIZE 7)
