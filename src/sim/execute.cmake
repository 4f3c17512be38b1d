# The execution of a whole plan by the simulated robot (issue 7): part of robopack::sim.
# The arm's MJCF is written from its URDF with urdfdom; the tests build trajectories with
# the robot module's IK, so robopack::robot is a public dependency; the cup's capacity model
# and its lookup in the tool are the motion planner's (robopack::motion, public: execute.hpp).
find_package(urdfdom REQUIRED)
find_package(ZLIB REQUIRED)  # the animated PNG (execute_animation.cpp)
target_sources(robopack_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/execute.cpp
  ${CMAKE_CURRENT_LIST_DIR}/execute_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trajectory_limits.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pick_correction.cpp
  ${CMAKE_CURRENT_LIST_DIR}/held_retiming.cpp
  ${CMAKE_CURRENT_LIST_DIR}/place_correction.cpp
  ${CMAKE_CURRENT_LIST_DIR}/guarded_descent.cpp
  ${CMAKE_CURRENT_LIST_DIR}/execute_animation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot_mjcf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/result_json.cpp)
# The cell file is read with the motion planner's reader (robopack::io_motion).
# result_json.hpp hands out nlohmann::json: a public dependency.
target_link_libraries(robopack_sim PUBLIC robopack::robot robopack::motion nlohmann_json::nlohmann_json PRIVATE robopack::io_motion ZLIB::ZLIB urdfdom::urdfdom_model)
