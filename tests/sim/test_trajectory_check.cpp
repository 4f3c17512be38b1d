// Trajectories are checked against the robot's limits before they are executed.
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/sim/options.hpp"
#include "robopack/sim/trajectory_check.hpp"

#include <gtest/gtest.h>

#include <string>

namespace robopack::sim {
namespace {

const std::filesystem::path kSource = ROBOPACK_SOURCE_DIR;

Order one_item() {
  return io::parse_order(nlohmann::json::parse(
      R"({"units": "mm", "mass_units": "kg", "container": {"size": [300, 200, 100]}, "items": [{"id": "can", "size": [70, 70, 90], "mass": 0.3}]})"));
}

Plan packed(const Order& o) {
  Plan p;
  p.placements.resize(o.items.size());
  for (Placement& pl : p.placements) pl.packed = true;
  return p;
}

/// Joint 1 from 0 to 1 rad in 2 s along a smooth profile (peak velocity 0.75 rad/s, peak
/// acceleration 1.5 rad/s^2: within the iiwa's 1.48 rad/s and 2.97 rad/s^2).
ItemTrajectory smooth() {
  ItemTrajectory tr;
  tr.item = 0;
  const int n = 201;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * k / (n - 1), s = t / 2.0;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7), qd = Eigen::VectorXd::Zero(7);
    q(0) = 3 * s * s - 2 * s * s * s;
    qd(0) = (6 * s - 6 * s * s) / 2.0;
    tr.t.push_back(t);
    tr.q.push_back(q);
    tr.qd.push_back(qd);
  }
  tr.t_grasp = 0.5, tr.t_release = 1.5;
  return tr;
}

std::string error_of(const ItemTrajectory& tr) {
  const Order o = one_item();
  try {
    check_trajectories(o, packed(o), {tr}, arm_joint_limits(kSource / "data/robots/iiwa14.urdf"));
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TrajectoryCheck, AMotionWithinTheLimitsPasses) { EXPECT_EQ(error_of(smooth()), "(no error)"); }

TEST(TrajectoryCheck, TooFastAJumpOrPastALimitIsRefusedNamingItemJointAndTime) {
  ItemTrajectory fast = smooth();
  for (double& t : fast.t) t /= 20;  // the same path 20x faster, velocities left as they were
  EXPECT_NE(error_of(fast).find("trajectory of item 'can' (item 1): joint iiwa_joint_1 at t = "), std::string::npos)
      << error_of(fast);
  EXPECT_NE(error_of(fast).find("over its velocity limit of 1.48353 rad/s"), std::string::npos) << error_of(fast);

  ItemTrajectory jump = smooth();
  jump.q[100](3) = 0.5;
  EXPECT_NE(error_of(jump).find("joint iiwa_joint_4 at t = 1 s: moves 0.5 rad in 0.01 s"), std::string::npos)
      << error_of(jump);

  ItemTrajectory beyond = smooth();
  for (Eigen::VectorXd& q : beyond.q) q(1) = 2.2;
  EXPECT_NE(error_of(beyond).find("joint iiwa_joint_2 at t = 0 s: position 2.2 rad is outside its limits"), std::string::npos)
      << error_of(beyond);

  ItemTrajectory jerky = smooth();
  for (std::size_t k = 100; k < jerky.qd.size(); ++k) jerky.qd[k](0) = 0.0;  // stops dead from 0.75 rad/s
  EXPECT_NE(error_of(jerky).find("accelerates at"), std::string::npos) << error_of(jerky);

  ItemTrajectory slow = smooth();
  for (double& t : slow.t) t *= 1e6;  // 10^6 times slower
  for (Eigen::VectorXd& v : slow.qd) v /= 1e6;
  EXPECT_NE(error_of(slow).find("lasts 2e+06 s, more than the 300 s"), std::string::npos) << error_of(slow);
}

TEST(TrajectoryCheck, TheWorkOfAnExecutionIsBounded) {
  ExecuteOptions o;
  const std::vector<ItemTrajectory> trs = {smooth()};
  EXPECT_LT(execution_steps(trs, o), 10000.0);
  o.speed_override = 1e-6;
  EXPECT_THROW(execution_steps(trs, o), Error);
  VerifyOptions v;
  EXPECT_LT(verify_steps(20, v), 20000.0);
  v.timestep = 1e-7;
  EXPECT_THROW(verify_steps(20, v), Error);
}

}  // namespace
}  // namespace robopack::sim
