# Module 'pack': the whole job as named stages (pack::run), its options with the product's
# defaults, and the run folder. Sits above sim and report, below the front ends.
robopack_add_module(pack
  SOURCES options.cpp plan.cpp setup.cpp arrange_stage.cpp stages.cpp run.cpp run_folder.cpp boxes.cpp boxes_report.cpp
  DEPS robopack::core robopack::arrange robopack::io robopack::io_motion robopack::motion robopack::sim
       robopack::report nlohmann_json::nlohmann_json)
# robopack::robopack (every module, for robopack/robopack.hpp) is cmake/RobopackInstall.cmake's.
