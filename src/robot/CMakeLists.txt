# Module 'robot': serial-chain models from URDF, kinematics, inverse kinematics (issue 5).
find_package(urdfdom REQUIRED)
robopack_add_module(robot
  SOURCES model.cpp kinematics.cpp srs_ik.cpp dls_ik.cpp
  DEPS robopack::core Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model)
