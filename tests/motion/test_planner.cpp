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
  try {
    plan_motions(testing::default_cell(), order, plan, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("planning_time"), std::string::npos);
  }
}

}  // namespace
}  // namespace robopack::motion
