robopack_add_module(arrange
  SOURCES metrics.cpp pso.cpp planner.cpp complete.cpp problem.cpp placement.cpp improve.cpp blocks.cpp sequence.cpp generate.cpp grasp_access.cpp grasp_filter.cpp
  DEPS robopack::core robopack::rules)
