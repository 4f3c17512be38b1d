robopack_add_module(io
  SOURCES order_json.cpp plan_json.cpp metrics_text.cpp
  DEPS robopack::core robopack::rules robopack::arrange nlohmann_json::nlohmann_json)
