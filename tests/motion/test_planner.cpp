#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/collision.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace robopack::motion {
namespace {

using testing::build;
using testing::default_cell;

MotionOptions fast_options() {
  MotionOptions o;
  o.rrt_iterations = 12500;
  o.seed = 7;
  return o;
}

// Three items side by side on the paper box's floor.
void three_items(Order& order, Plan& plan) {
  build({{"a", {0.10, 0.10, 0.15}, {0.06, 0.06, 0.075}},
         {"b", {0.15, 0.08, 0.20}, {0.20, 0.05, 0.10}},
         {"c", {0.20, 0.12, 0.05}, {0.16, 0.20, 0.025}}},
        order, plan);
}

TEST(Planner, ThreeItemsSucceedAndValidate) {
  Order order;
  Plan plan;
  three_items(order, plan);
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

// A cup other than the one on the tool: the motion starts with the way to the cell's tool rack,
// rests there while the cup is swapped, and approaches from there; the next item with the same
// cup goes straight to the pick; the cup's diameter holds each item in the motion.
TEST(Planner, ACupChangeGoesToTheRackFirst) {
  const RobotCell& cell = default_cell();
  ASSERT_FALSE(cell.cell.rack.cups.empty());
  Order order;
  Plan plan;
  three_items(order, plan);
  plan.placements[0].cup = 0.060;  // a change from the tool's 40 mm cup
  plan.placements[1].cup = 0.060;  // the same cup: no change
  plan.placements[2].cup = 0.040;  // back to the 40 mm one
  const MotionResult r = plan_motions(cell, order, plan, fast_options());
  ASSERT_EQ(r.succeeded, 3);
  const std::vector<bool> change{true, false, true};
  for (std::size_t k = 0; k < r.items.size(); ++k) {
    const ItemMotion& m = r.items[k];
    EXPECT_DOUBLE_EQ(m.cup_diameter, plan.placements[static_cast<std::size_t>(m.item)].cup) << m.item_id;
    ASSERT_FALSE(m.segments.empty());
    EXPECT_EQ(m.segments.front().name == "tool-change", change[k]) << m.item_id;
    EXPECT_DOUBLE_EQ(m.tool_change_time, change[k] ? cell.cell.rack.change_time : 0.0) << m.item_id;
    if (!change[k]) continue;
    const Segment& to_rack = m.segments.front();
    EXPECT_TRUE(to_rack.path.front().isApprox(m.waypoints.front().q)) << m.item_id;
    EXPECT_TRUE(to_rack.path.back().isApprox(cell.cell.rack.q)) << m.item_id;
    EXPECT_FALSE(to_rack.with_item);
    // The arm rests at the rack for the change: the samples there span change_s.
    double first = -1, last = -1;
    for (const TrajectoryPoint& p : m.trajectory)
      if ((p.q - cell.cell.rack.q).cwiseAbs().maxCoeff() < 1e-9) {
        if (first < 0) first = p.t;
        last = p.t;
        EXPECT_LT(p.qd.cwiseAbs().maxCoeff(), 1e-9);
      }
    EXPECT_GE(last - first, cell.cell.rack.change_time - 1e-9) << m.item_id;
  }
  EXPECT_EQ(validate_motions(cell, order, plan, r, fast_options()), "");
  const auto j = io::motion_to_json(order, cell, r);
  EXPECT_DOUBLE_EQ(j["items"][0]["cup_m"].get<double>(), 0.060);
  EXPECT_DOUBLE_EQ(j["items"][0]["tool_change_s"].get<double>(), cell.cell.rack.change_time);
  EXPECT_DOUBLE_EQ(j["items"][1]["tool_change_s"].get<double>(), 0.0);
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
  o.planning_time = -1;  // 0 is "no cap"
  testing::expect_error_naming([&] { plan_motions(testing::default_cell(), order, plan, o); }, "planning_time");
  o = MotionOptions{};
  o.rrt_iterations = 0;
  testing::expect_error_naming([&] { plan_motions(testing::default_cell(), order, plan, o); }, "rrt_iterations");
  o = MotionOptions{};
  o.tilt_rrt_iterations = 0;
  testing::expect_error_naming([&] { plan_motions(testing::default_cell(), order, plan, o); }, "tilt_rrt_iterations");
  o = MotionOptions{};
  o.item_collision_checks = 0;
  testing::expect_error_naming([&] { plan_motions(testing::default_cell(), order, plan, o); }, "item_collision_checks");
}


}  // namespace
}  // namespace robopack::motion

namespace robopack::motion {
namespace {

// An item not graspable from above, on the floor of the paper's box in the default cell: the
// cup turns sideways at the lower end of the vertical tube (cup_pitch_joint), pushes onto the
// centre of a vertical face, lifts, carries the item upright and lowers it with the tube in the
// free column beside that face, releases, backs off and goes up. The next (top-grasp) item
// turns the cup back along the tube at its start.
TEST(Planner, SideGraspOfAnItemNotGraspableFromAbove) {
  const RobotCell& cell = testing::default_cell();
  ASSERT_GE(cell.cup_pitch, 0);
  Order order;
  Plan plan;
  testing::build({{"tall", {0.08, 0.08, 0.15}, {0.16, 0.135, 0.075}}, {"flat", {0.10, 0.08, 0.05}, {0.06, 0.05, 0.025}}},
                 order, plan);
  order.items[0].graspable_from_top = false;
  MotionOptions o;
  o.seed = 5;
  const MotionResult r = plan_motions(cell, order, plan, o);
  ASSERT_EQ(r.items.size(), 2U);
  const ItemMotion& m = r.items[0];
  ASSERT_EQ(m.status, MotionStatus::Success) << m.message;
  ASSERT_NE(m.grasp_face, "top");
  // The cup pitched sideways for the whole motion, turned at its start while the arm rests.
  ASSERT_EQ(m.tool_q.size(), 2);
  EXPECT_NEAR(m.tool_q(cell.cup_pitch), std::numbers::pi / 2, 1e-9);
  EXPECT_GT(m.tool_turn_time, 0.0);
  ASSERT_GE(m.trajectory.size(), 2U);
  EXPECT_TRUE(m.trajectory.front().q.isApprox(m.trajectory[1].q));
  EXPECT_NEAR(m.trajectory[1].t, m.tool_turn_time, 1e-9);
  // Cup axis horizontal, into the face, at the face centre.
  const Vec3 n = cell.cell.X_world_container.linear() *
                 (m.grasp_face == "+x" ? Vec3(1, 0, 0) : m.grasp_face == "-x" ? Vec3(-1, 0, 0)
                  : m.grasp_face == "+y" ? Vec3(0, 1, 0) : Vec3(0, -1, 0));
  EXPECT_TRUE(m.X_world_tip_place.linear().col(2).isApprox(-n, 1e-6));
  const Vec3 centre = cell.cell.X_world_container * Vec3(0.16, 0.135, 0.075 + o.release_gap);
  EXPECT_LT((m.X_world_tip_place.translation() - (centre + 0.04 * n)).norm(), 1e-6);
  // The tube stays vertical: with the cup pitched, the tip's y axis points down the tube.
  for (const Pose* X : {&m.X_world_tip_pick, &m.X_world_tip_preplace, &m.X_world_tip_place})
    EXPECT_TRUE(X->linear().col(1).isApprox(-Vec3::UnitZ(), 1e-6)) << X->linear();
  // The retreat backs off the face, then goes up above the rim.
  const RobotCell side = with_tool_joints(cell, m.tool_q);
  robot::Data d = robot::make_data(side.model);
  const Vec3 p_end =
      cell.cell.X_world_base * robot::forward_kinematics(side.model, d, m.waypoints.back().q).translation();
  const double rim = (cell.cell.X_world_container * Vec3(0, 0, 0.36)).z();
  EXPECT_GT(p_end.z(), rim);
  EXPECT_GT((p_end - m.X_world_tip_place.translation()).dot(n), o.side_standoff - 1e-6);
  // The top-grasp item after it turns the cup back.
  const ItemMotion& t = r.items[1];
  ASSERT_EQ(t.status, MotionStatus::Success) << t.message;
  EXPECT_EQ(t.grasp_face, "top");
  EXPECT_NEAR(t.tool_q.norm(), 0.0, 1e-12);
  EXPECT_GT(t.tool_turn_time, 0.0);
  EXPECT_EQ(validate_motions(cell, order, plan, r, o), "");
  const auto j = io::motion_to_json(order, cell, r);
  EXPECT_EQ(j["items"][0]["grasp_face"], m.grasp_face);
  EXPECT_EQ(j["tool_joints"][1], "cup_pitch_joint");
  EXPECT_NEAR(j["items"][0]["tool_q"][1].get<double>(), std::numbers::pi / 2, 1e-6);
  EXPECT_EQ(j["items"][1]["grasp_face"], "top");
  // The validator refuses a top grasp of an item not graspable from above.
  Order top = order;
  top.items[1].graspable_from_top = false;
  EXPECT_NE(validate_motions(cell, top, plan, r, o).find("not graspable from above"), std::string::npos);
}

}  // namespace
}  // namespace robopack::motion

namespace robopack::motion {
namespace {

// The order of the one item `item` (of `mass` when > 0, else the fixture's), not graspable from
// above, and its motion planned alone in the default cell with `o`.
MotionResult plan_one_side_grasp(const testing::Placed& item, double mass, const MotionOptions& o, Order& order,
                                 Plan& plan) {
  testing::build({item}, order, plan);
  order.items[0].graspable_from_top = false;
  if (mass > 0) order.items[0].mass = mass;
  return plan_motions(testing::default_cell(), order, plan, o);
}

// A slab standing 7 cm from the +y wall, its -y face against a placed item and its x faces
// narrower than the cup: only +y is left, and the column beside it (5.5 cm) is free, but
// backing the cup 5 cm off the face would put the tube into the wall. The retreat then backs
// off 1 cm only (MotionOptions::side_backoff) and goes up in the free column; with
// side_backoff = side_standoff (before) the item had no motion.
TEST(Planner, SideGraspRetreatBacksOffLessBesideAWall) {
  const RobotCell& cell = testing::default_cell();
  Order order;
  Plan plan;
  testing::build({{"block", {0.10, 0.05, 0.12}, {0.16, 0.145, 0.06}}, {"slab", {0.10, 0.03, 0.12}, {0.16, 0.185, 0.06}}},
                 order, plan);
  order.items[1].graspable_from_top = false;
  MotionOptions o;
  o.item_collision_checks = 400000;
  const MotionResult r = plan_motions(cell, order, plan, o);
  ASSERT_EQ(r.items.size(), 2U);
  const ItemMotion& m = r.items[1];
  ASSERT_EQ(m.status, MotionStatus::Success) << m.message;
  EXPECT_EQ(m.grasp_face, "+y");
  // The retreat's first move: 1 cm straight out of the face (+y).
  const RobotCell side = with_tool_joints(cell, m.tool_q);
  robot::Data d = robot::make_data(side.model);
  const Segment& retreat = m.segments.back();
  ASSERT_EQ(retreat.name, "retreat");
  const auto tcp = [&](const VecX& q) {
    return Vec3(cell.cell.X_world_base * robot::forward_kinematics(side.model, d, q).translation());
  };
  const Vec3 n = cell.cell.X_world_container.linear() * Vec3::UnitY();
  double out = 0;
  for (const VecX& q : retreat.path) out = std::max(out, (tcp(q) - tcp(retreat.path.front())).dot(n));
  EXPECT_NEAR(out, o.side_backoff, 1e-3);
  EXPECT_EQ(validate_motions(cell, order, plan, r, o), "");
  o.side_backoff = o.side_standoff;
  const MotionResult before = plan_motions(cell, order, plan, o);
  EXPECT_NE(before.items[1].status, MotionStatus::Success);
  EXPECT_NE(before.items[1].message.find("+y: face +y, θz 90°: retreat from the face"), std::string::npos)
      << before.items[1].message;
  o.side_backoff = 0;
  testing::expect_error_naming([&] { plan_motions(cell, order, plan, o); }, "side_backoff");
}

// Walled in on every side (the box leaves less than the cup and tube beside each face): no side
// grasp, and the message names every face.
TEST(Planner, NoFreeSideFaceIsSaidSo) {
  Order order;
  Plan plan;
  MotionOptions o;
  o.item_collision_checks = 200000;
  const MotionResult r = plan_one_side_grasp({"boxed", {0.30, 0.25, 0.10}, {0.16, 0.135, 0.05}}, 0, o, order, plan);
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

namespace robopack::motion {
namespace {

// Every held segment of m loads the cup at most the planner's load limit (suction.max_load).
void expect_held_within_load_limit(const ItemMotion& m, const MotionOptions& o) {
  for (const Segment& s : m.segments) {
    if (s.with_item) {
      EXPECT_LE(s.peak_suction_load, o.suction.load_limit()) << s.name;
    }
  }
}

// Whether the approach (a planned move, without the item) keeps the robot off the item waiting
// at the pick station, the world's shapes at their true sizes, every 0.005 rad.
std::string approach_hits_item_at_pick(const RobotCell& cell, const ItemMotion& m, const Vec3& size) {
  const RobotCell rc = with_tool_joints(cell, m.tool_q);
  CollisionOptions exact;
  exact.link_margin = 0;
  exact.tool_margin = 0;
  CollisionWorld w(rc, exact);
  w.add_box(BoxObstacle{"item at the pick", rc.cell.X_world_pick * Eigen::Translation3d(Vec3(0, 0, size.z() / 2)), size});
  const std::vector<VecX>& path = m.segments.at(0).path;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int n = std::max(1, static_cast<int>(std::ceil((path[k + 1] - path[k]).cwiseAbs().maxCoeff() / 0.005)));
    for (int s = 0; s <= n; ++s) {
      std::string why;
      if (w.in_collision(path[k] + (static_cast<double>(s) / n) * (path[k + 1] - path[k]), &why)) return why;
    }
  }
  return "";
}

// A side grasp on the face with the most room, -x here: the way to it at the pick station goes
// round the item standing there (it used to cross it and knock the item off the station before
// the grasp: "the cup did not seal", docs/execute.md).
TEST(Planner, TheApproachGoesRoundTheItemAtThePickStation) {
  Order order;
  Plan plan;
  MotionOptions o;
  o.seed = 3;
  const MotionResult r = plan_one_side_grasp({"long", {0.20, 0.08, 0.20}, {0.21, 0.135, 0.10}}, 0, o, order, plan);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemMotion& m = r.items[0];
  ASSERT_EQ(m.status, MotionStatus::Success) << m.message;
  EXPECT_EQ(m.grasp_face, "-x");
  EXPECT_EQ(m.segments.at(0).name, "approach");
  EXPECT_EQ(approach_hits_item_at_pick(testing::default_cell(), m, plan.placed_size(order, 0)), "");
}

// The same item, 1.5 kg: on an x face its weight alone, 100 mm behind the face, would peel the
// 40 mm cup off (about 2 × its holding force); on a y face (40 mm behind) the cup holds it.
TEST(Planner, SideGraspOnAFaceTheCupHolds) {
  Order order;
  Plan plan;
  MotionOptions o;
  o.seed = 3;
  const MotionResult r = plan_one_side_grasp({"long", {0.20, 0.08, 0.20}, {0.21, 0.135, 0.10}}, 1.5, o, order, plan);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemMotion& m = r.items[0];
  ASSERT_EQ(m.status, MotionStatus::Success) << m.message;
  EXPECT_TRUE(m.grasp_face == "+y" || m.grasp_face == "-y") << m.grasp_face;
  expect_held_within_load_limit(m, o);
}

// 1.75 kg, 80 x 80 mm: on every face its weight alone, 40 mm behind it, loads the horizontal
// 40 mm cup 4 m g / 75.4 N = 0.91 × its holding force: within it, but over suction.max_load
// (0.85, the margin for the dynamics the motion model leaves out): refused, the reason naming
// the limit; without the margin (max_load 1) it gets a motion, within the holding force.
TEST(Planner, ASideFaceOverTheLoadLimitIsNotUsed) {
  Order order;
  Plan plan;
  MotionOptions o;
  o.item_collision_checks = 400000;
  const testing::Placed heavy{"heavy", {0.08, 0.08, 0.15}, {0.16, 0.135, 0.075}};
  const MotionResult r = plan_one_side_grasp(heavy, 1.75, o, order, plan);
  ASSERT_EQ(r.items.size(), 1U);
  EXPECT_EQ(r.items[0].status, MotionStatus::Overloaded) << r.items[0].message;
  EXPECT_NE(r.items[0].message.find("0.91 × its holding force"), std::string::npos) << r.items[0].message;
  EXPECT_NE(r.items[0].message.find("suction.max_load"), std::string::npos) << r.items[0].message;
  o.suction.max_load = 1.0;
  const MotionResult r1 = plan_one_side_grasp(heavy, 1.75, o, order, plan);
  ASSERT_EQ(r1.items.size(), 1U);
  EXPECT_EQ(r1.items[0].status, MotionStatus::Success) << r1.items[0].message;
  expect_held_within_load_limit(r1.items[0], o);
}

// 6 kg on a 40 mm cup: no face holds it (its weight alone is 1.6 × the cup's friction): no
// motion, and the reason says so.
TEST(Planner, AnItemTheCupCannotHoldOnAnyFaceIsRefused) {
  Order order;
  Plan plan;
  MotionOptions o;
  o.item_collision_checks = 400000;
  const MotionResult r = plan_one_side_grasp({"heavy", {0.08, 0.08, 0.15}, {0.16, 0.135, 0.075}}, 6.0, o, order, plan);
  ASSERT_EQ(r.items.size(), 1U);
  EXPECT_EQ(r.items[0].status, MotionStatus::Overloaded) << r.items[0].message;
  EXPECT_EQ(to_string(r.items[0].status), "overloaded");
  for (const char* face : {"+x: ", "-x: ", "+y: ", "-y: "})
    EXPECT_NE(r.items[0].message.find(std::string(face) + "face"), std::string::npos) << r.items[0].message;
  EXPECT_NE(r.items[0].message.find("the cup cannot hold the item"), std::string::npos) << r.items[0].message;
}

}  // namespace
}  // namespace robopack::motion

namespace robopack::motion {
namespace {

// A top face 43 mm wide between the container's wall y- and a taller neighbour, 1 mm from
// each (as plans put them): the cup (40 mm) fits, but grown by the 5 mm tool margin it is
// 50 mm wide and collides on the straight descent. The descent inside the box is checked with
// the smaller descent margin (0.5 mm): a motion, valid with the true shapes.
void narrow_between_wall_and_neighbour(Order& order, Plan& plan) {
  testing::build({{"tall", {0.10, 0.10, 0.20}, {0.16, 0.095, 0.10}},
                  {"narrow", {0.14, 0.043, 0.04}, {0.16, 0.0225, 0.02}}},
                 order, plan);
}

TEST(Planner, ANarrowTopFaceBesideAWallGetsATopGraspMotion) {
  Order order;
  Plan plan;
  narrow_between_wall_and_neighbour(order, plan);
  const MotionOptions o = fast_options();
  const MotionResult r = plan_motions(default_cell(), order, plan, o);
  ASSERT_EQ(r.items.size(), 2U);
  for (const ItemMotion& m : r.items) EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
  EXPECT_EQ(r.items[1].grasp_face, "top");
  // The true shapes (no margins) are free along every segment.
  EXPECT_EQ(validate_motions(default_cell(), order, plan, r, o), "");
}

TEST(Planner, WithTheFullMarginTheFailureNamesEveryRotation) {
  Order order;
  Plan plan;
  narrow_between_wall_and_neighbour(order, plan);
  MotionOptions o = fast_options();
  o.descent_tool_margin = o.collision.tool_margin;
  const MotionResult r = plan_motions(default_cell(), order, plan, o);
  ASSERT_EQ(r.items.size(), 2U);
  const ItemMotion& m = r.items[1];
  EXPECT_EQ(m.status, MotionStatus::CollisionInDescent) << m.message;
  EXPECT_NE(m.message.find("descent to the place: collision"), std::string::npos) << m.message;
  EXPECT_NE(m.message.find("cup vs"), std::string::npos) << m.message;
  // Every rotation is named with its reason (those with the same reason together), not only
  // the last one tried.
  EXPECT_EQ(m.theta_tried, 8);
  for (int deg = 0; deg < 360; deg += 45) {
    const std::string d = std::to_string(deg) + "°";
    EXPECT_TRUE(m.message.find(" " + d + ",") != std::string::npos || m.message.find(" " + d + ":") != std::string::npos)
        << d << ": " << m.message;
  }
  o.descent_tool_margin = o.collision.tool_margin + 0.001;
  testing::expect_error_naming([&] { plan_motions(default_cell(), order, plan, o); }, "descent_tool_margin");
}

// The budgets are work, not wall time: an item walled in on every side, whose every cup rotation
// fails, stops after its first rotation when its budget is one collision check, however generous
// the wall-time caps, and two runs do exactly the same work (collision checks counted).
TEST(Planner, BudgetsAreCountedInWorkNotWallTime) {
  MotionOptions o;
  o.item_collision_checks = 1;
  o.planning_time = 1000;
  o.item_time_limit = 1000;
  Order order;
  Plan plan;
  const MotionResult r1 = plan_one_side_grasp({"boxed", {0.30, 0.25, 0.10}, {0.16, 0.135, 0.05}}, 0, o, order, plan);
  ASSERT_EQ(r1.items.size(), 1U);
  EXPECT_EQ(r1.items[0].status, MotionStatus::PlanningTimeout) << r1.items[0].message;
  EXPECT_NE(r1.items[0].message.find("item budget"), std::string::npos) << r1.items[0].message;
  EXPECT_LE(r1.items[0].theta_tried, 1);
  Order order2;
  Plan plan2;
  const MotionResult r2 = plan_one_side_grasp({"boxed", {0.30, 0.25, 0.10}, {0.16, 0.135, 0.05}}, 0, o, order2, plan2);
  EXPECT_EQ(r1.collision_checks, r2.collision_checks);
  EXPECT_EQ(r1.items[0].message, r2.items[0].message);
  // Without the item budget the same item tries more (and says so in every face's reason).
  Order order3;
  Plan plan3;
  const MotionResult r3 = plan_one_side_grasp({"boxed", {0.30, 0.25, 0.10}, {0.16, 0.135, 0.05}}, 0, {}, order3, plan3);
  EXPECT_GT(r3.collision_checks, r1.collision_checks);
  // No wall-time cap unless one is set; one that is set ends the item and says so.
  EXPECT_EQ(MotionOptions{}.item_time_limit, 0.0);
  MotionOptions capped;
  capped.item_time_limit = 1e-9;
  Order order4;
  Plan plan4;
  const MotionResult r4 = plan_one_side_grasp({"boxed", {0.30, 0.25, 0.10}, {0.16, 0.135, 0.05}}, 0, capped, order4, plan4);
  ASSERT_EQ(r4.items.size(), 1U);
  EXPECT_EQ(r4.items[0].status, MotionStatus::PlanningTimeout) << r4.items[0].message;
  EXPECT_NE(r4.items[0].message.find("item wall-time cap"), std::string::npos) << r4.items[0].message;
}

}  // namespace
}  // namespace robopack::motion
