#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/motion/collision.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace robopack::motion {
namespace {

using testing::default_cell;
constexpr double kDeg = std::numbers::pi / 180;

TEST(Collision, HomeIsFreeAndSwingingIntoTheContainerCollides) {
  CollisionWorld world(default_cell());
  const int fixed = world.box_count();
  EXPECT_EQ(fixed, 5);  // pedestal, two tables, tool rack, floor
  world.add_container({0.32, 0.27, 0.36}, 0.005);
  EXPECT_EQ(world.box_count(), fixed + 5);
  std::string what;
  EXPECT_FALSE(world.in_collision(default_cell().cell.home, &what)) << what;
  // The cup pushed into the middle of the container's x+ wall, pointing down.
  const RobotCell& cell = default_cell();
  Pose X_tcp = Pose::Identity();
  X_tcp.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix();
  X_tcp.translation() = cell.cell.X_world_container * Vec3(0.3225, 0.135, 0.2);
  VecX q(7);
  ASSERT_TRUE(robot::srs_ik(cell.kin, cell.cell.X_world_base.inverse() * X_tcp, cell.cell.home, q));
  EXPECT_TRUE(world.in_collision(q, &what));
  EXPECT_NE(what.find("container wall x+"), std::string::npos) << what;
  // The straight arm swung down towards −x meets nothing.
  VecX q_back = VecX::Zero(7);
  q_back(0) = 170 * kDeg;
  q_back(1) = 120 * kDeg;
  EXPECT_FALSE(world.in_collision(q_back, &what)) << what;
  // Without the container the cup is in the air.
  world.truncate_boxes(fixed);
  EXPECT_EQ(world.box_count(), fixed);
  EXPECT_FALSE(world.in_collision(q, &what)) << what;
}

TEST(Collision, HeldItemCollidesWithTheArm) {
  CollisionWorld world(default_cell());
  std::string what;
  // A 1 m long item along the tool reaches back past the wrist to link 5.
  world.set_held_item(HeldItem{Pose(Eigen::Translation3d(0, 0, -0.3)), {0.2, 0.2, 1.0}, "pole"});
  EXPECT_TRUE(world.in_collision(default_cell().cell.home, &what));
  EXPECT_NE(what.find("pole"), std::string::npos) << what;
  world.set_held_item(HeldItem{Pose(Eigen::Translation3d(0, 0, 0.05)), {0.1, 0.1, 0.1}, "small"});
  EXPECT_FALSE(world.in_collision(default_cell().cell.home, &what)) << what;
  world.set_held_item(std::nullopt);
  EXPECT_FALSE(world.in_collision(default_cell().cell.home, &what)) << what;
}

TEST(Collision, ToolMarginIsHonoured) {
  const RobotCell& cell = default_cell();
  robot::Data d = robot::make_data(cell.model);
  const Pose X_tcp = cell.cell.X_world_base * robot::forward_kinematics(cell.model, d, cell.cell.home);
  // A 10 cm cube 7 mm beyond the cup's lip, along the cup axis.
  BoxObstacle box{"probe", X_tcp * Eigen::Translation3d(0, 0, 0.007 + 0.05), {0.1, 0.1, 0.1}};
  for (const double margin : {0.005, 0.01}) {
    CollisionOptions o;
    o.tool_margin = margin;
    CollisionWorld world(cell, o);
    world.add_box(box);
    std::string what;
    EXPECT_EQ(world.in_collision(cell.cell.home, &what), margin > 0.007) << margin << " " << what;
  }
  CollisionOptions bad;
  bad.link_margin = -1;
  EXPECT_THROW(CollisionWorld(cell, bad), Error);
}

// The broad phase must never hide a collision: over random configurations (some of them
// touching the container, the tables, placed boxes or the arm itself) the culled answer equals
// the exhaustive one that sends every checked pair to the narrow phase (about 3 % collide).
TEST(Collision, BroadPhaseAgreesWithTheExhaustiveCheck) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  world.add_container({0.32, 0.27, 0.36}, 0.005);
  world.add_box({"placed", cell.cell.X_world_container * Eigen::Translation3d(0.1, 0.1, 0.05), {0.1, 0.12, 0.1}});
  std::mt19937_64 gen(5);
  int collisions = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k == 1000) world.set_held_item(HeldItem{Pose(Eigen::Translation3d(0, 0, 0.08)), {0.12, 0.1, 0.16}, "item"});
    if (k == 2000) world.set_held_item(HeldItem{Pose(Eigen::Translation3d(0, 0, 0.08)), {0.12, 0.1, 0.16}, "item"}, true);
    VecX q(7);
    for (int j = 0; j < 7; ++j) {
      q(j) = std::uniform_real_distribution<double>(cell.model.joints[j].lower, cell.model.joints[j].upper)(gen);
    }
    const bool fast = world.in_collision(q);
    EXPECT_EQ(fast, world.in_collision_exhaustive(q)) << "configuration " << k;
    collisions += fast ? 1 : 0;
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(collisions, 50);
  EXPECT_LT(collisions, 2950);
}

TEST(Collision, TravelBoundCoversTheTool) {
  CollisionWorld world(default_cell());
  const VecX r = world.travel_bound(0.0);
  // Joint 1 sits 0.1575 m above the base; everything beyond reaches at most 1.696 − 0.1575 m.
  EXPECT_NEAR(r(0), 1.696 - 0.1575, 1e-9);
  EXPECT_NEAR(r(6), 0.045 + 0.39, 1e-9);
}

}  // namespace
// The tool's cup cylinder takes the diameter of the cup the next motions use (a tool rack):
// a box 25 mm from the cup's axis, beside its lip, is clear of the 40 mm cup and meets the
// 60 mm one.
TEST(Collision, TheCupCylinderTakesTheCupsDiameter) {
  const RobotCell& cell = default_cell();
  CollisionOptions exact;
  exact.tool_margin = 0;
  exact.link_margin = 0;
  CollisionWorld world(cell, exact);
  Pose X_tcp = Pose::Identity();
  X_tcp.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix();  // pointing down
  X_tcp.translation() = cell.cell.X_world_container * Vec3(0.16, 0.135, 0.2);
  VecX q(7);
  ASSERT_TRUE(robot::srs_ik(cell.kin, cell.cell.X_world_base.inverse() * X_tcp, cell.cell.home, q));
  BoxObstacle beside;
  beside.name = "beside the cup";
  beside.X_world_box = Eigen::Translation3d(X_tcp.translation() + Vec3(0.025 + 0.0375, 0, 0.015)) * Pose::Identity();
  beside.size = Vec3(0.075, 0.1, 0.02);
  world.add_box(beside);
  std::string what;
  EXPECT_FALSE(world.in_collision(q, &what)) << what;
  EXPECT_NEAR(world.set_cup_diameter(0.060), 0.040, 1e-12);
  EXPECT_TRUE(world.in_collision(q, &what));
  EXPECT_NE(what.find("cup"), std::string::npos) << what;
  EXPECT_NEAR(world.set_cup_diameter(0.040), 0.060, 1e-12);
  EXPECT_FALSE(world.in_collision(q, &what)) << what;
  EXPECT_THROW(world.set_cup_diameter(0.0), Error);
}

}  // namespace robopack::motion
