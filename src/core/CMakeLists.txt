robopack_add_module(core
  SOURCES geometry.cpp orientation.cpp item.cpp rule.cpp order.cpp status.cpp
  DEPS Eigen3::Eigen)
