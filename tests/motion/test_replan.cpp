// plan_with_robot(): the arrangement learns of failed motions (vetoes) and of unreachable
// targets (the reachability map as its placement filter).
#include "fixtures.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/replan.hpp"

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;
using testing::make_item;
using testing::quick_arrangement;

Order four_items() {
  Order order;
  order.name = "four";
  order.container.size = Vec3(0.32, 0.27, 0.36);
  order.items = {make_item("a", {0.12, 0.10, 0.10}), make_item("b", {0.10, 0.10, 0.12}),
                 make_item("c", {0.14, 0.10, 0.08}), make_item("d", {0.10, 0.08, 0.10})};
  return order;
}

// The default cell with a bar hanging 5–8 cm above the container's rim over its x- part
// (container x < `reach_x`): an item placed under it cannot be lowered in.
RobotCell cell_with_bar(double reach_x) {
  RobotCell cell = default_cell();
  const Vec3 lo = cell.cell.X_world_container * Vec3(-0.05, -0.05, 0.36 + 0.05);
  const Vec3 hi = cell.cell.X_world_container * Vec3(reach_x, 0.32, 0.36 + 0.08);
  BoxObstacle bar;
  bar.name = "bar";
  bar.X_world_box = Pose(Eigen::Translation3d(0.5 * (lo + hi)));
  bar.size = hi - lo;
  cell.cell.obstacles.push_back(bar);
  return cell;
}

TEST(Replan, FailedMotionMovesTheItemAway) {
  const RobotCell cell = cell_with_bar(0.10);
  const Order order = four_items();
  MotionOptions mo;
  mo.seed = 2;
  ReplanOptions ro;
  ro.max_rounds = 4;
  int calls = 0;
  const RobotPlan r = plan_with_robot(order, quick_arrangement(4), cell, mo, nullptr, ro, [&](const ReplanRound& log) {
    ++calls;
    EXPECT_EQ(log.round, calls);
  });
  ASSERT_GE(r.rounds.size(), 2U) << "the first arrangement must put an item under the bar for this test to mean anything";
  EXPECT_EQ(calls, static_cast<int>(r.rounds.size()));
  EXPECT_LT(r.rounds[0].succeeded, r.rounds[0].attempted);
  ASSERT_FALSE(r.rounds[0].new_vetoes.empty());
  for (const Veto& v : r.rounds[0].new_vetoes) {
    EXPECT_NE(v.reason.find("bar"), std::string::npos) << v.reason;
    EXPECT_EQ(v.round, 1);
  }
  // The last round: every item packed with a valid motion, no item in a box it was forbidden.
  EXPECT_EQ(r.chosen_round, static_cast<int>(r.rounds.size()));
  EXPECT_TRUE(r.rounds.back().new_vetoes.empty());
  EXPECT_EQ(r.plan.packed_count(), 4);
  EXPECT_EQ(r.motion.succeeded, 4);
  for (const Veto& v : r.vetoes) EXPECT_EQ(intersection_volume(v.box, r.plan.box(order, v.item)), 0.0);
  EXPECT_EQ(validate_motions(cell, order, r.plan, r.motion, mo), "");
}

// A bar over the whole box: no item can be lowered in wherever it is put. After the rounds,
// one more leaves the items whose motion failed unpacked with the reason, and is kept (as
// many valid motions, none failed); with leave_out_failed off they stay packed and failing.
TEST(Replan, ItemsWhoseMotionFailsEverywhereAreLeftOut) {
  const RobotCell cell = cell_with_bar(0.40);
  const Order order = four_items();
  MotionOptions mo;
  mo.item_collision_checks = 200000;
  ReplanOptions ro;
  ro.max_rounds = 1;
  const RobotPlan r = plan_with_robot(order, quick_arrangement(2), cell, mo, nullptr, ro);
  ASSERT_EQ(r.rounds.size(), 2U);
  EXPECT_EQ(r.rounds[0].succeeded, 0);
  EXPECT_EQ(r.rounds[0].attempted, 4);
  EXPECT_EQ(r.rounds[1].left_out.size(), 4U);
  EXPECT_TRUE(r.rounds[1].new_vetoes.empty());
  EXPECT_EQ(r.chosen_round, 2);
  EXPECT_EQ(r.plan.packed_count(), 0);
  EXPECT_EQ(r.motion.attempted, 0);
  for (const Placement& p : r.plan.placements) {
    EXPECT_EQ(p.reason.rfind("left out: the robot's motion failed wherever the arrangement put it", 0), 0U) << p.reason;
    EXPECT_NE(p.reason.find("bar"), std::string::npos) << p.reason;
  }
  ro.leave_out_failed = false;
  const RobotPlan kept = plan_with_robot(order, quick_arrangement(2), cell, mo, nullptr, ro);
  ASSERT_EQ(kept.rounds.size(), 1U);
  EXPECT_EQ(kept.plan.packed_count(), 4);
}

TEST(Replan, SameSeedsSameRounds) {
  const RobotCell cell = cell_with_bar(0.10);
  const Order order = four_items();
  MotionOptions mo;
  mo.seed = 2;
  const RobotPlan a = plan_with_robot(order, quick_arrangement(4), cell, mo);
  const RobotPlan b = plan_with_robot(order, quick_arrangement(4), cell, mo);
  ASSERT_EQ(a.rounds.size(), b.rounds.size());
  ASSERT_EQ(a.vetoes.size(), b.vetoes.size());
  for (std::size_t k = 0; k < a.vetoes.size(); ++k) {
    EXPECT_EQ(a.vetoes[k].item, b.vetoes[k].item);
    EXPECT_TRUE(a.vetoes[k].box.min.isApprox(b.vetoes[k].box.min));
  }
  for (std::size_t i = 0; i < order.items.size(); ++i) {
    EXPECT_TRUE(a.plan.placements[i].position.isApprox(b.plan.placements[i].position));
  }
  ASSERT_EQ(a.motion.items.size(), b.motion.items.size());
  for (std::size_t i = 0; i < a.motion.items.size(); ++i) {
    EXPECT_EQ(a.motion.items[i].status, b.motion.items[i].status);
    ASSERT_EQ(a.motion.items[i].trajectory.size(), b.motion.items[i].trajectory.size());
  }
}

// A container pushed out to the edge of the arm's reach: the map as placement filter keeps
// the arrangement where the arm can place.
TEST(Replan, ReachabilityFilterKeepsTargetsReachable) {
  RobotCell cell = default_cell();
  cell.cell.X_world_container.translation().x() += 0.12;
  const Order order = four_items();
  ReachabilityGrid g = default_reachability_grid(cell.cell, order.container.size);
  g.resolution = 0.04;
  const ReachabilityMap map = ReachabilityMap::compute(cell, g);
  // Some of the box is out of reach, some not.
  const Aabb near{{0.0, 0.1, 0.0}, {0.1, 0.2, 0.1}};
  const Aabb far{{0.22, 0.1, 0.0}, {0.32, 0.2, 0.1}};
  MotionOptions mo;
  EXPECT_TRUE(top_grasp_reachable(cell, order, map, near, mo));
  EXPECT_FALSE(top_grasp_reachable(cell, order, map, far, mo));
  ReplanOptions ro;
  ro.max_rounds = 1;
  const RobotPlan r = plan_with_robot(order, quick_arrangement(4), cell, mo, &map, ro);
  ASSERT_EQ(r.rounds.size(), 1U);
  EXPECT_GT(r.rounds[0].filtered, 0);
  for (int i = 0; i < 4; ++i) {
    if (r.plan.placements[static_cast<std::size_t>(i)].packed) {
      EXPECT_TRUE(top_grasp_reachable(cell, order, map, r.plan.box(order, i), mo)) << i;
    }
  }
  for (const ItemMotion& m : r.motion.items) EXPECT_NE(m.status, MotionStatus::Unreachable) << m.item_id;
}

// A cereal box not graspable from above, standing 277 mm tall (from generated order 5 of the
// execution study): on its y faces the cup cannot hold its 1.33 kg, so only the x faces count.
Order cereal_box_order() {
  Order order;
  order.name = "cereal";
  order.container.size = Vec3(0.50, 0.40, 0.40);
  order.items = {make_item("cereal", {0.075, 0.288, 0.277}, 1.33)};
  order.items[0].graspable_from_top = false;
  return order;
}

// The side-grasp filter: the cup pitched sideways reaches the near x face of the box against
// the container's near wall and neither face of it against the far wall (x 0.9 m from the
// robot, its face centre 0.14 m above the floor); plan_motions() agrees (the far one gets no
// motion, the near one does).
TEST(Replan, SideGraspFilterAgreesWithTheMotionPlanner) {
  const RobotCell& cell = default_cell();
  const Order order = cereal_box_order();
  SideGraspReach reach(cell, order);
  const Aabb near{{0.0, 0.056, 0.0}, {0.075, 0.344, 0.277}};
  const Aabb far{{0.425, 0.056, 0.0}, {0.5, 0.344, 0.277}};
  std::string why;
  EXPECT_EQ(reach.faces(0, near, {}), std::vector<int>{0});  // +x
  EXPECT_TRUE(reach.faces(0, far, {}, &why).empty());
  EXPECT_NE(why.find("no IK"), std::string::npos) << why;
  EXPECT_NE(why.find("the cup cannot hold the item on it"), std::string::npos) << why;
  const long checks = reach.checks();
  EXPECT_TRUE(reach.faces(0, far, {}).empty());
  EXPECT_EQ(reach.checks(), checks) << "the second query is answered from the cache";
  // An item placed in the column beside the near box's +x face closes it.
  EXPECT_TRUE(reach.faces(0, near, {arrange::access_column(near, 0, 0.40)[0]}).empty());
  for (const bool is_near : {true, false}) {
    const Aabb& b = is_near ? near : far;
    Plan plan;
    Placement p;
    p.packed = true;
    p.position = b.centre();
    plan.placements = {p};
    plan.sequence = {0};
    MotionOptions mo;
    mo.item_collision_checks = 400000;
    const MotionResult r = plan_motions(cell, order, plan, mo);
    ASSERT_EQ(r.items.size(), 1U);
    EXPECT_EQ(r.items[0].status == MotionStatus::Success, is_near) << r.items[0].message;
  }
}

// In plan_with_robot(), the filter keeps an item not graspable from above where its side grasp
// reaches; without it the first arrangement puts it out of reach.
TEST(Replan, SideGraspFilterKeepsSideGraspsReachable) {
  const RobotCell& cell = default_cell();
  Order order = cereal_box_order();
  for (const Item& it : four_items().items) order.items.push_back(it);
  MotionOptions mo;
  mo.item_collision_checks = 400000;
  mo.suction.cup_diameter = 0.040;  // the tool's own cup for every item (the rack's larger one reaches further)
  ReplanOptions ro;
  ro.max_rounds = 1;
  ro.leave_out_failed = false;
  ro.side_grasp_filter = false;
  const auto side_status = [](const RobotPlan& r) {
    for (const ItemMotion& m : r.motion.items)
      if (m.item == 0) return m.status;
    return MotionStatus::NotPacked;
  };
  const RobotPlan without = plan_with_robot(order, quick_arrangement(4), cell, mo, nullptr, ro);
  ASSERT_TRUE(without.plan.placements[0].packed);
  ASSERT_NE(side_status(without), MotionStatus::Success) << "without the filter the side grasp must fail for this test to mean anything";
  ro.side_grasp_filter = true;
  const RobotPlan with = plan_with_robot(order, quick_arrangement(4), cell, mo, nullptr, ro);
  EXPECT_GT(with.rounds.at(0).side_filtered, 0);
  EXPECT_EQ(side_status(with), MotionStatus::Success);
  EXPECT_EQ(validate_motions(cell, order, with.plan, with.motion, mo), "");
}

TEST(Replan, BadOptionsAreNamed) {
  ReplanOptions ro;
  ro.max_rounds = 0;
  testing::expect_error_naming([&] { ro.validate(); }, "max_rounds");
}

}  // namespace
}  // namespace robopack::motion
