// The arm's joint limits from its URDF, for check_trajectories() (its own file: the trajectory
// reader and its checks build without the robot module, for the fuzz targets).
#include "robopack/robot/model.hpp"
#include "robopack/sim/trajectory_check.hpp"

namespace robopack::sim {

JointLimits arm_joint_limits(const std::filesystem::path& robot_urdf, double ratio) {
  const robot::Model arm = robot::load_urdf(robot_urdf);
  JointLimits l;
  const auto n = static_cast<Eigen::Index>(arm.joints.size());
  l.lower.resize(n), l.upper.resize(n), l.velocity.resize(n), l.acceleration.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const robot::Joint& jt = arm.joints[static_cast<std::size_t>(j)];
    l.names.push_back(jt.name);
    l.lower(j) = jt.lower, l.upper(j) = jt.upper;
    l.velocity(j) = jt.velocity > 0 ? jt.velocity : 1e3;  // a URDF without a limit: none checked
    l.acceleration(j) = l.velocity(j) * ratio;
  }
  return l;
}

}  // namespace robopack::sim
