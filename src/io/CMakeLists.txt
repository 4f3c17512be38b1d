robopack_add_module(io
  SOURCES order_json.cpp plan_json.cpp metrics_text.cpp data_dir.cpp external_order.cpp
  DEPS robopack::core robopack::rules robopack::arrange nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${CMAKE_DL_LIBS})  # dladdr: data_dir.cpp
