// ik_path(): the continuous joint path through a sequence of tool poses, searched over the arm
// angle and the global configurations, that the upright transfer is built on.

#include "fixtures.hpp"

#include "robopack/motion/collision.hpp"
#include "robopack/motion/transfer.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;
using testing::ik;
using testing::top_down;

// The straight way up from A by `rise`, a pose every 5 mm, turning by `yaw`.
std::vector<Pose> way_up(const Pose& A, double rise, double yaw, int n) {
  std::vector<Pose> poses;
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    Pose X = A;
    X.linear() = Eigen::AngleAxisd(f * yaw, Vec3::UnitZ()).toRotationMatrix() * A.linear();
    X.translation().z() += f * rise;
    poses.push_back(X);
  }
  return poses;
}

// The solution at pose X on arm angle psi nearest `near`.
VecX at_arm_angle(const Pose& X, double psi, const VecX& near) {
  std::array<std::array<double, 7>, 8> sol{};
  std::array<bool, 8> valid{};
  robot::srs_ik_at_arm_angle(default_cell().kin, default_cell().cell.X_world_base.inverse() * X, psi, sol, valid);
  VecX best(7), q(7);
  double d = 1e300;
  for (int b = 0; b < 8; ++b) {
    if (!valid[static_cast<std::size_t>(b)]) continue;
    for (int k = 0; k < 7; ++k) q(k) = sol[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
    if ((q - near).norm() < d) {
      d = (q - near).norm();
      best = q;
    }
  }
  EXPECT_LT(d, 1e300) << "no solution at arm angle " << psi;
  return best;
}

void expect_follows(const std::vector<VecX>& path, const std::vector<Pose>& poses, double jump) {
  const RobotCell& cell = default_cell();
  robot::Data data = robot::make_data(cell.model);
  ASSERT_EQ(path.size(), poses.size() + 1);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_LE((path[i] - path[i - 1]).cwiseAbs().maxCoeff(), jump + 1e-12) << "step " << i;
    EXPECT_TRUE(cell.model.within_limits(path[i], 1e-9)) << "step " << i;
    const Pose X = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, path[i]);
    EXPECT_LT((X.translation() - poses[i - 1].translation()).norm(), 1e-9) << "step " << i;
    EXPECT_LT((X.linear() - poses[i - 1].linear()).norm(), 1e-9) << "step " << i;
  }
}

TEST(IkPath, ReachesAGoalOnAnotherArmAngle) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  const Pose A = top_down(Vec3(0.55, 0.05, 0.0), 0.3);
  const std::vector<Pose> poses = way_up(A, 0.3, 1.0, 60);
  const VecX q_from = ik(A);
  const double psi_from = robot::arm_angle(cell.kin, q_from);
  const VecX q_to = at_arm_angle(poses.back(), psi_from + 0.8, ik(poses.back()));
  // The seeded straight move keeps its own arm angle and ends far from the goal's.
  std::vector<VecX> straight;
  std::string why;
  ASSERT_TRUE(straight_tool_move(cell, world, A, poses.back().translation(), 1.0, q_from, StraightMoveOptions{}, straight,
                                 why))
      << why;
  EXPECT_GT(std::abs(std::remainder(robot::arm_angle(cell.kin, straight.back()) - robot::arm_angle(cell.kin, q_to),
                                    2 * std::numbers::pi)),
            0.5);
  std::vector<VecX> path;
  ASSERT_EQ(ik_path(cell, world, poses, q_from, &q_to, IkPathOptions{}, path, why), IkPathResult::AtGoal) << why;
  expect_follows(path, poses, 0.1);
  EXPECT_EQ((path.front() - q_from).norm(), 0.0);
  EXPECT_EQ((path.back() - q_to).norm(), 0.0);
  for (const VecX& q : path) EXPECT_FALSE(world.in_collision(q));
}

TEST(IkPath, EndsElsewhereWhenTheGoalsArmAngleIsTooFarForTheWay) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  const Pose A = top_down(Vec3(0.55, 0.05, 0.0), 0.3);
  const std::vector<Pose> poses = way_up(A, 0.02, 0.0, 4);  // 4 poses: at most 4 grid steps of 2.5°
  const VecX q_from = ik(A);
  const VecX q_to = at_arm_angle(poses.back(), robot::arm_angle(cell.kin, q_from) + 0.8, q_from);
  std::vector<VecX> path;
  std::string why;
  ASSERT_EQ(ik_path(cell, world, poses, q_from, &q_to, IkPathOptions{}, path, why), IkPathResult::Elsewhere) << why;
  expect_follows(path, poses, 0.1);
  EXPECT_GT((path.back() - q_to).cwiseAbs().maxCoeff(), 0.1);
}

TEST(IkPath, NoneWhenAPoseIsOutOfReach) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  const Pose A = top_down(Vec3(0.55, 0.05, 0.0), 0.3);
  std::vector<Pose> poses = way_up(A, 0.02, 0.0, 4);
  poses.push_back(top_down(Vec3(2.0, 0.0, 0.0), 0.3));
  std::vector<VecX> path;
  std::string why;
  EXPECT_EQ(ik_path(cell, world, poses, ik(A), nullptr, IkPathOptions{}, path, why), IkPathResult::None);
  EXPECT_NE(why.find("step 5 of 5"), std::string::npos) << why;
}

}  // namespace
}  // namespace robopack::motion
