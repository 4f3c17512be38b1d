# Module 'motion': collision world, reachability map, per-item motion planning (issue 5).
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
# OMPL_LIBRARIES also names Boost's unversioned .so files, which exist only with the Boost -dev
# packages OMPL does not pull in; libompl.so already depends on the versioned ones.
find_library(ROBOPACK_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
robopack_add_module(motion
  SOURCES cell.cpp collision.cpp timing.cpp suction.cpp transfer.cpp reachability.cpp planner.cpp replan.cpp
  DEPS robopack::robot robopack::arrange robopack::core
  PRIVATE_DEPS fcl ${ROBOPACK_OMPL_LIBRARY})
# OMPL has no target: its headers privately (they are not part of the public headers).
target_include_directories(robopack_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# JSON I/O of cells and trajectories: its own library so robopack::io stays free of motion deps.
robopack_add_module(io_motion
  SOURCES ${PROJECT_SOURCE_DIR}/src/io/cell_json.cpp ${PROJECT_SOURCE_DIR}/src/io/trajectory_json.cpp
  DEPS robopack::motion robopack::io nlohmann_json::nlohmann_json)
target_compile_definitions(robopack_io_motion PRIVATE ROBOPACK_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
