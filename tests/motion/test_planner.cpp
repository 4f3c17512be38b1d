#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/planner.hpp"

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::build;
using testing::default_cell;

MotionOptions fast_options() {
  MotionOptions o;
  o.planning_time = 0.5;
  o.seed = 7;
  return o;
}

TEST(Planner, ThreeItemsSucceedAndValidate) {
  Order order;
  Plan plan;
  build({{"a", {0.10, 0.10, 0.15}, {0.06, 0.06, 0.075}},
         {"b", {0.15, 0.08, 0.20}, {0.20, 0.05, 0.10}},
         {"c", {0.20, 0.12, 0.05}, {0.16, 0.20, 0.025}}},
        order, plan);
  const MotionResult r = plan_motions(default_cell(), order, plan, fast_options());
  ASSERT_EQ(r.items.size(), 3U);
  for (const ItemMotion& m : r.items) {
    EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
    EXPECT_EQ(m.segments.size(), 6U);
    EXPECT_FALSE(m.trajectory.empty());
  }
  EXPECT_EQ(r.succeeded, 3);
  EXPECT_EQ(validate_motions(default_cell(), order, plan, r, fast_options()), "");
  const auto j = io::motion_to_json(order, default_cell(), r);
  EXPECT_EQ(j["items"].size(), 3U);
  EXPECT_EQ(j["items"][0]["status"], "success");
}

}  // namespace
}  // namespace robopack::motion

namespace robopack::motion {
namespace {

TEST(Planner, SameSeedSameMotion) {
  Order order;
  Plan plan;
  testing::build({{"a", {0.10, 0.10, 0.15}, {0.26, 0.21, 0.075}}, {"b", {0.12, 0.08, 0.10}, {0.07, 0.05, 0.05}}},
                 order, plan);
  MotionOptions o;
  o.seed = 11;
  const MotionResult r1 = plan_motions(testing::default_cell(), order, plan, o);
  const MotionResult r2 = plan_motions(testing::default_cell(), order, plan, o);
  ASSERT_EQ(r1.items.size(), r2.items.size());
  for (std::size_t i = 0; i < r1.items.size(); ++i) {
    ASSERT_EQ(r1.items[i].status, MotionStatus::Success);
    EXPECT_EQ(r1.items[i].theta_z, r2.items[i].theta_z);
    ASSERT_EQ(r1.items[i].trajectory.size(), r2.items[i].trajectory.size());
    EXPECT_TRUE(r1.items[i].trajectory.back().q.isApprox(r2.items[i].trajectory.back().q));
  }
}

TEST(Planner, UnreachableContainerIsReportedNotThrown) {
  RobotCell cell = testing::default_cell();
  cell.cell.X_world_container.translation() = Vec3(1.6, -0.135, -0.2);  // beyond reach
  Order order;
  Plan plan;
  testing::build({{"a", {0.10, 0.10, 0.15}, {0.16, 0.13, 0.075}}}, order, plan);
  plan.placements.push_back(Placement{});  // an unpacked item
  order.items.push_back(testing::make_item("left-out", {0.1, 0.1, 0.1}));
  int calls = 0;
  const MotionResult r = plan_motions(cell, order, plan, {}, nullptr, [&](const ItemMotion&) { ++calls; });
  ASSERT_EQ(r.items.size(), 2U);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(r.items[0].status, MotionStatus::NoIk) << r.items[0].message;
  EXPECT_NE(r.items[0].message.find("IK"), std::string::npos);
  EXPECT_EQ(r.items[1].status, MotionStatus::NotPacked);
  EXPECT_EQ(r.succeeded, 0);
  // With a map the target is rejected before planning.
  ReachabilityGrid g = default_reachability_grid(cell.cell, order.container.size);
  g.resolution = 0.05;
  const ReachabilityMap map = ReachabilityMap::compute(cell, g);
  const MotionResult r2 = plan_motions(cell, order, plan, {}, &map);
  EXPECT_EQ(r2.items[0].status, MotionStatus::Unreachable) << r2.items[0].message;
}

TEST(Planner, BadOptionsThrowNamingTheField) {
  Order order;
  Plan plan;
  testing::build({{"a", {0.10, 0.10, 0.15}, {0.16, 0.13, 0.075}}}, order, plan);
  MotionOptions o;
  o.planning_time = 0;
  testing::expect_error_naming([&] { plan_motions(testing::default_cell(), order, plan, o); }, "planning_time");
}

}  // namespace
}  // namespace robopack::motion

namespace robopack::motion {
namespace {

// An item not graspable from above, standing taller than the (shallow) box: the cup holds the
// centre of a vertical face, above the rim, with its axis along the face normal. With the
// 0.39 m tool the wrist sits 0.56 m out from the face at the face's height, so the default
// cell (box 0.45 m below the shoulder's base, pick station to the robot's left) cannot reach
// any side face; this cell raises the box by 0.30 m and puts the pick station in front-right.
// The straight moves with a horizontal cup need arm-angle steps of up to 0.17 rad on joint 3
// between 5 mm steps (the analytical IK's arm-angle search), hence the larger jump bound; the
// dense re-validation checks the motion in between.
TEST(Planner, SideGraspOfAnItemNotGraspableFromAbove) {
  RobotCell cell = testing::default_cell();
  cell.cell.X_world_pick.translation() = Vec3(0.5, -0.5, -0.25);
  for (BoxObstacle& b : cell.cell.obstacles)
    if (b.name == "pick table") b.X_world_box.translation() = Vec3(0.5, -0.5, -0.50);
  cell.cell.X_world_container.translation().z() = -0.15;
  Order order;
  Plan plan;
  testing::build({{"tall", {0.08, 0.08, 0.30}, {0.05, 0.05, 0.15}}, {"flat", {0.12, 0.10, 0.05}, {0.24, 0.20, 0.025}}},
                 order, plan);
  order.container.size = Vec3(0.32, 0.27, 0.10);
  order.items[0].graspable_from_top = false;
  MotionOptions o;
  o.seed = 5;
  o.max_joint_jump = 0.25;
  const MotionResult r = plan_motions(cell, order, plan, o);
  ASSERT_EQ(r.items.size(), 2U);
  const ItemMotion& m = r.items[0];
  ASSERT_EQ(m.status, MotionStatus::Success) << m.message;
  // Faces by room in front: +x (0.23 m), +y (0.18 m), ...; +x is out of reach, +y works.
  EXPECT_EQ(m.grasp_face, "+y");
  const Vec3 axis = m.X_world_tip_place.linear().col(2);
  EXPECT_TRUE(axis.isApprox(-(cell.cell.X_world_container.linear() * Vec3::UnitY()), 1e-6)) << axis.transpose();
  const Vec3 face_centre = cell.cell.X_world_container * Vec3(0.05, 0.09, 0.15 + o.release_gap);
  EXPECT_LT((m.X_world_tip_place.translation() - face_centre).norm(), 1e-6);
  EXPECT_EQ(r.items[1].status, MotionStatus::Success) << r.items[1].message;
  EXPECT_EQ(r.items[1].grasp_face, "top");
  EXPECT_EQ(validate_motions(cell, order, plan, r, o), "");
  const auto j = io::motion_to_json(order, cell, r);
  EXPECT_EQ(j["items"][0]["grasp_face"], "+y");
  EXPECT_EQ(j["items"][1]["grasp_face"], "top");
  // The validator refuses a top grasp of an item not graspable from above.
  Order top = order;
  top.items[1].graspable_from_top = false;
  EXPECT_NE(validate_motions(cell, top, plan, r, o).find("not graspable from above"), std::string::npos);
}

// In the deep paper box a horizontal tool cannot reach a vertical face of an item on the floor.
TEST(Planner, NoFreeSideFaceIsSaidSo) {
  Order order;
  Plan plan;
  testing::build({{"low", {0.10, 0.10, 0.10}, {0.16, 0.13, 0.05}}}, order, plan);
  order.items[0].graspable_from_top = false;
  MotionOptions o;
  o.item_time_limit = 1.0;
  const MotionResult r = plan_motions(testing::default_cell(), order, plan, o);
  ASSERT_EQ(r.items.size(), 1U);
  EXPECT_NE(r.items[0].status, MotionStatus::Success);
  EXPECT_NE(r.items[0].message.find("not graspable from above and no free side face"), std::string::npos)
      << r.items[0].message;
  for (const char* face : {"+x: ", "-x: ", "+y: ", "-y: "}) {
    EXPECT_NE(r.items[0].message.find(face), std::string::npos) << r.items[0].message;
  }
}

}  // namespace
}  // namespace robopack::motion
