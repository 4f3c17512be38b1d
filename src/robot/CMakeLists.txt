# Module 'robot': serial-chain models from URDF, kinematics, inverse kinematics (issue 5).
find_package(urdfdom REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(Qhull CONFIG REQUIRED)
robopack_add_module(robot
  SOURCES model.cpp mesh.cpp kinematics.cpp srs_ik.cpp dls_ik.cpp ur_ik.cpp numeric_ik.cpp arm_ik.cpp ik_solver.cpp convex_hull.cpp
  DEPS robopack::core Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model assimp::assimp Qhull::qhull_r)
# The installed package's consumers link the static library's private dependencies too.
robopack_package_dependency("find_dependency(assimp CONFIG)" "find_dependency(Qhull CONFIG)")
