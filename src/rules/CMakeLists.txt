robopack_add_module(rules SOURCES engine.cpp DEPS robopack::core)
