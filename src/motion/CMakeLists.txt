# Module 'motion': collision world, reachability map, per-item motion planning (issue 5).
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/RobopackOmpl.cmake)  # the target robopack_ompl
robopack_add_module(motion
  SOURCES cell.cpp cell_check.cpp collision.cpp timing.cpp suction.cpp transfer.cpp reachability.cpp planner.cpp replan.cpp result.cpp
  DEPS robopack::robot robopack::arrange robopack::core
  PRIVATE_DEPS fcl robopack_ompl)  # OMPL privately: not part of the public headers

# JSON I/O of cells and trajectories: its own library so robopack::io stays free of motion deps.
robopack_add_module(io_motion
  SOURCES ${PROJECT_SOURCE_DIR}/src/io/cell_json.cpp ${PROJECT_SOURCE_DIR}/src/io/trajectory_json.cpp
  DEPS robopack::motion robopack::io nlohmann_json::nlohmann_json)
