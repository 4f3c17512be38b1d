// Physics check: hand-built orders and plans whose outcome is known from statics.
#include "robopack/core/error.hpp"
#include "robopack/sim/verify.hpp"

#include <gtest/gtest.h>

#include <random>

namespace robopack::sim {
namespace {

Item box_item(const std::string& id, const Vec3& size, double mass, HandlingType type = HandlingType::Other) {
  Item it;
  it.id = id;
  it.name = id;
  it.size = size;
  it.mass = mass;
  it.types = TypeSet::of(type);
  return it;
}

Order make_order(std::vector<Item> items, const Vec3& container = Vec3(0.3, 0.3, 0.3)) {
  Order o;
  o.name = "test";
  o.container.size = container;
  o.items = std::move(items);
  return o;
}

Placement at(const Vec3& p, Orientation o = Orientation::WDH) {
  Placement pl;
  pl.packed = true;
  pl.position = p;
  pl.orientation = o;
  return pl;
}

/// Short runs: the tests must be fast under sanitizers too.
VerifyOptions quick() {
  VerifyOptions o;
  o.settle_max_time = 0.6;
  o.transport = {{Vec2(2.0, 0.0), 0.2}, {Vec2(-2.0, 0.0), 0.2}, {Vec2(0.0, 2.0), 0.2}, {Vec2(0.0, -2.0), 0.2}};
  o.final_settle_time = 0.3;
  return o;
}

TEST(Verify, CountItemTotalsSumsTheItemsAndReplacesOldTotals) {
  VerifyResult r;
  r.items.resize(3);
  r.items[0].within_tolerance = r.items[0].settled_within_tolerance = r.items[0].at_rest = true;
  r.items[0].position_error = 0.001;
  r.items[1].toppled = true;  // not within tolerance, not at rest
  r.items[1].position_error = 0.03;
  r.items[1].tilt = 0.8;
  r.items[2].within_tolerance = r.items[2].at_rest = true;  // moved in the transport, back within tolerance
  r.items[2].position_error = 0.004;
  r.items[2].tilt = 0.01;
  r.items_within_tolerance = 99;  // stale totals are replaced, not added to
  r.max_displacement = 1.0;
  count_item_totals(r);
  EXPECT_EQ(r.items_within_tolerance, 2);
  EXPECT_EQ(r.items_settled_within_tolerance, 1);
  EXPECT_EQ(r.toppled_items, 1);
  EXPECT_EQ(r.items_not_at_rest, 1);
  EXPECT_DOUBLE_EQ(r.max_displacement, 0.03);
  EXPECT_DOUBLE_EQ(r.max_tilt, 0.8);
}

TEST(Verify, StableStackPasses) {
  // Two boxes centred one on the other on the floor: nothing should move.
  const Order order = make_order({box_item("base", {0.2, 0.2, 0.1}, 1.0), box_item("top", {0.1, 0.1, 0.1}, 0.5)});
  Plan plan;
  plan.placements = {at({0.15, 0.15, 0.05}), at({0.15, 0.15, 0.15})};
  plan.sequence = {0, 1};
  int progress_calls = 0;
  const VerifyResult r = verify(order, plan, quick(), nullptr, [&](std::string_view, int, int) { ++progress_calls; });
  EXPECT_TRUE(r.simulation_ok);
  EXPECT_TRUE(r.stable) << r.message;
  EXPECT_EQ(r.items_checked, 2);
  EXPECT_EQ(r.items_within_tolerance, 2);
  EXPECT_EQ(r.toppled_items, 0);
  EXPECT_LT(r.max_displacement, 0.003);  // the 2 mm release gap, contact softness
  EXPECT_LT(r.max_tilt, 0.01);
  ASSERT_EQ(r.items.size(), 2U);
  EXPECT_EQ(r.items[1].id, "top");
  EXPECT_TRUE(r.items[0].at_rest);
  EXPECT_NEAR(r.items[1].final_position.z(), 0.15, 0.003);
  EXPECT_EQ(progress_calls, 2 + 4);  // 2 placements, 4 transport phases
  EXPECT_GT(r.steps, 0);
}

TEST(Verify, OverhangingItemTipsAndIsFlagged) {
  // A plank on a narrow post, its centre of mass 45 mm beyond the post's edge.
  const Order order = make_order({box_item("post", {0.04, 0.1, 0.1}, 1.0), box_item("plank", {0.2, 0.1, 0.02}, 0.4)},
                                 Vec3(0.4, 0.3, 0.3));
  Plan plan;
  plan.placements = {at({0.12, 0.15, 0.05}), at({0.12 + 0.02 + 0.045, 0.15, 0.11})};
  plan.sequence = {0, 1};
  const VerifyResult r = verify(order, plan, quick());
  EXPECT_TRUE(r.simulation_ok);
  EXPECT_FALSE(r.stable);
  ASSERT_EQ(r.items.size(), 2U);
  EXPECT_TRUE(r.items[1].toppled) << "tilt " << r.items[1].tilt;
  EXPECT_FALSE(r.items[1].within_tolerance);
  EXPECT_FALSE(r.items[1].settled_within_tolerance);  // it tips while settling, not in transport
  EXPECT_GE(r.toppled_items, 1);
  EXPECT_GT(r.max_tilt, VerifyOptions{}.topple_tilt);
}

TEST(Verify, SupportedOverhangStays) {
  // The same plank with its centre of mass 10 mm inside the post's edge stays put.
  const Order order = make_order({box_item("post", {0.04, 0.1, 0.1}, 1.0), box_item("plank", {0.2, 0.1, 0.02}, 0.4)},
                                 Vec3(0.4, 0.3, 0.3));
  Plan plan;
  plan.placements = {at({0.12, 0.15, 0.05}), at({0.12 + 0.02 - 0.01, 0.15, 0.11})};
  plan.sequence = {0, 1};
  const VerifyResult r = verify(order, plan, quick());
  EXPECT_FALSE(r.items[1].toppled);
  EXPECT_TRUE(r.items[1].settled_within_tolerance);
}

TEST(Verify, HoveringItemFallsAndIsFlagged) {
  // Planned 60 mm above the floor with nothing under it: it falls 60 mm.
  const Order order = make_order({box_item("floater", {0.1, 0.1, 0.05}, 0.3)});
  Plan plan;
  plan.placements = {at({0.15, 0.15, 0.025 + 0.06})};
  plan.sequence = {0};
  const VerifyResult r = verify(order, plan, quick());
  EXPECT_FALSE(r.stable);
  EXPECT_EQ(r.items_within_tolerance, 0);
  EXPECT_NEAR(r.items[0].position_error, 0.06, 0.003);
  EXPECT_NEAR(r.items[0].final_position.z(), 0.025, 0.002);
  EXPECT_FALSE(r.items[0].toppled);
}

TEST(Verify, TallItemTopplesUnderStrongTransport) {
  // Statics: a block of width w and height h tips at a > g w / h; 0.04 / 0.2 * 9.81 = 1.96
  // m/s^2. With 6 m/s^2 (friction 0.8 so it does not slide instead) it falls over.
  const Order order = make_order({box_item("tall", {0.04, 0.04, 0.2}, 0.3)}, Vec3(0.4, 0.4, 0.3));
  Plan plan;
  plan.placements = {at({0.2, 0.2, 0.1})};
  plan.sequence = {0};
  VerifyOptions gentle = quick();
  gentle.friction = 0.8;
  gentle.transport = {{Vec2(1.0, 0.0), 0.2}, {Vec2(-1.0, 0.0), 0.2}};
  EXPECT_TRUE(verify(order, plan, gentle).stable);
  VerifyOptions rough = gentle;
  rough.transport = {{Vec2(6.0, 0.0), 0.3}, {Vec2(-6.0, 0.0), 0.3}};
  rough.final_settle_time = 0.8;
  const VerifyResult r = verify(order, plan, rough);
  EXPECT_TRUE(r.items[0].toppled) << "tilt " << r.items[0].tilt;
  EXPECT_TRUE(r.items[0].settled_within_tolerance);
  EXPECT_FALSE(r.stable);
}

TEST(Verify, RandomFloorLayoutsStayPut) {
  // Seeded random items, one per cell of a 2 x 2 grid on the floor, any orientation: flat
  // items resting on the floor with room around them stay within tolerance.
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> side(0.03, 0.12), mass(0.05, 1.0);
  std::uniform_int_distribution<int> orient(0, 5);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<Item> items;
    Plan plan;
    for (int c = 0; c < 4; ++c) {
      items.push_back(box_item("i" + std::to_string(c), {side(rng), side(rng), side(rng)}, mass(rng)));
      const Orientation o = kAllOrientations[orient(rng)];
      const Vec3 s = oriented_size(items.back().size, o);
      const Vec3 centre((c % 2 == 0 ? 0.075 : 0.225), (c / 2 == 0 ? 0.075 : 0.225), 0.5 * s.z());
      plan.placements.push_back(at(centre, o));
      plan.sequence.push_back(3 - c);
    }
    const Order order = make_order(items);
    VerifyOptions o = quick();
    o.transport = {{Vec2(1.5, 0.0), 0.2}, {Vec2(-1.5, 0.0), 0.2}};  // below tipping of the tallest
    const VerifyResult r = verify(order, plan, o);
    EXPECT_EQ(r.items_within_tolerance, 4) << "trial " << trial << ": " << r.message;
    EXPECT_EQ(r.items[0].id, "i3");
  }
}

/// Boxes that statics says must not move in the default transport (+-3 m/s^2 along x, then
/// y; friction 0.5, so mu g = 4.9 m/s^2 and none tips), all in one 600 x 500 mm container,
/// far apart: a lone 20 g eraser, a lone 681 g can, an eraser 1 mm from two walls, and a
/// 373 g box lying flat on a 20 g eraser (the light base must carry the heavy top).
struct RestingBoxes {
  Order order;
  Plan plan;
  RestingBoxes() {
    order = make_order({box_item("eraser", {0.135, 0.055, 0.035}, 0.020), box_item("can", {0.077, 0.077, 0.196}, 0.681),
                        box_item("eraser-at-walls", {0.135, 0.055, 0.035}, 0.020),
                        box_item("base-eraser", {0.135, 0.055, 0.035}, 0.020),
                        box_item("top-box", {0.230, 0.115, 0.065}, 0.373)},
                       Vec3(0.6, 0.5, 0.3));
    plan.placements = {at({0.45, 0.40, 0.0175}), at({0.45, 0.15, 0.098}), at({0.001 + 0.0675, 0.001 + 0.0275, 0.0175}),
                       at({0.20, 0.30, 0.0175}), at({0.20, 0.30, 0.035 + 0.0325})};
    plan.sequence = {0, 1, 2, 3, 4};
  }
};

/// The default transport with shorter settling (fast under sanitizers too).
VerifyOptions default_transport_quick() {
  VerifyOptions o;
  o.settle_max_time = 0.6;
  o.final_settle_time = 0.3;
  return o;
}

// Why the planner braces against the transport's last push (PlannerOptions::tip_last_push):
// a slender item (80 x 200 x 300 mm, 1.7 kg: half base over COM height 0.27 < 3 / 9.81) held
// by a wall 1 mm away on one side only, with 24 cm free on the other, in the default transport
// (+x, back to rest, +y, back). Held on -x, the braking phase throws it into the free space and
// it topples (measured 161.6 mm, 1.57 rad); held on +x (the side the last push throws it to),
// it rocks off its wall in the first phase and back against it in the second (0.3 mm).
TEST(Verify, SlenderItemStandsIfHeldOnTheSideOfTheLastPush) {
  EXPECT_EQ(last_push(default_transport()), Vec2(1.0, 1.0));
  EXPECT_EQ(last_push({{Vec2(-2.0, 0.0), 0.2}, {Vec2(2.0, 0.0), 0.2}}), Vec2(-1.0, 0.0));
  const Order order = make_order({box_item("slender", {0.08, 0.2, 0.3}, 1.7)}, Vec3(0.32, 0.27, 0.36));
  const auto run = [&](double x) {
    Plan plan;
    plan.placements = {at({x, 0.135, 0.15})};
    plan.sequence = {0};
    return verify(order, plan, default_transport_quick());
  };
  const VerifyResult minus = run(0.041), plus = run(0.32 - 0.041);
  ASSERT_TRUE(minus.simulation_ok && plus.simulation_ok) << minus.message << plus.message;
  EXPECT_TRUE(minus.items[0].toppled) << "held on -x: tilt " << minus.items[0].tilt;
  EXPECT_FALSE(plus.items[0].toppled) << "held on +x: tilt " << plus.items[0].tilt;
  EXPECT_TRUE(plus.items[0].within_tolerance) << "held on +x: " << plus.items[0].position_error << " m";
}

TEST(Verify, BoxesBelowTheFrictionLimitDoNotCreepInTheTransport) {
  // Measured at 5c8ba73 + this option: every box within 0.1 mm of where it settled. With
  // MuJoCo's default impratio 1 the top box crept 4.0 mm and its base 2.7 mm (soft friction).
  const RestingBoxes s;
  const VerifyResult r = verify(s.order, s.plan, default_transport_quick());
  ASSERT_TRUE(r.simulation_ok) << r.message;
  ASSERT_EQ(r.items.size(), 5U);
  for (const ItemCheck& c : r.items) {
    EXPECT_LT(c.position_error - c.settled_position_error, 0.0005) << c.id;
    EXPECT_LT(c.position_error, 0.001) << c.id;  // the 2 mm release gap is gone after settling
    EXPECT_LT(c.tilt, 0.01) << c.id;
  }
  EXPECT_EQ(r.items_within_tolerance, 5);
}

TEST(Verify, SoftFrictionCreepsAtMujocosDefaultImpratio) {
  // The same stack with impratio 1: the top box creeps millimetres (shows that the option
  // reaches the model and what it is for).
  const RestingBoxes s;
  VerifyOptions o = default_transport_quick();
  o.impratio = 1.0;
  const VerifyResult r = verify(s.order, s.plan, o);
  ASSERT_EQ(r.items.size(), 5U);
  EXPECT_GT(r.items[4].position_error, 0.002) << r.items[4].id;
}

TEST(Verify, BoxesBeyondTheFrictionLimitStillSlide) {
  // 6 m/s^2 > mu g = 4.9 m/s^2 (impratio does not raise the friction limit): a lone eraser
  // slips back (6 - 4.9) / 2 * 0.3^2 = 50 mm relative to the container, and 8 mm more while
  // the container slows at 1.5 m/s^2 (below the limit: it sticks again).
  const Order order = make_order({box_item("eraser", {0.135, 0.055, 0.035}, 0.020)}, Vec3(0.6, 0.3, 0.2));
  Plan plan;
  plan.placements = {at({0.45, 0.15, 0.0175})};
  plan.sequence = {0};
  VerifyOptions o = default_transport_quick();
  o.transport = {{Vec2(6.0, 0.0), 0.3}, {Vec2(-1.5, 0.0), 1.2}};
  const VerifyResult r = verify(order, plan, o);
  ASSERT_EQ(r.items.size(), 1U);
  EXPECT_NEAR(r.items[0].final_position.x() - 0.45, -0.058, 0.01);
}

TEST(Verify, UnpackedItemsAreSkipped) {
  const Order order = make_order({box_item("in", {0.1, 0.1, 0.1}, 0.5), box_item("out", {0.1, 0.1, 0.1}, 0.5)});
  Plan plan;
  plan.placements = {at({0.1, 0.1, 0.05}), Placement{}};
  plan.sequence = {0};
  const VerifyResult r = verify(order, plan, quick());
  EXPECT_EQ(r.items_checked, 1);
  EXPECT_EQ(r.items[0].id, "in");
}

TEST(Verify, BadInputThrowsNamingTheField) {
  const Order order = make_order({box_item("a", {0.1, 0.1, 0.1}, 0.5)});
  Plan plan;
  plan.placements = {at({0.1, 0.1, 0.05})};
  plan.sequence = {3};
  try {
    verify(order, plan, quick());
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plan.sequence[0]"), std::string::npos) << e.what();
  }
  plan.sequence = {0};
  VerifyOptions o = quick();
  o.impratio = 0.5;
  EXPECT_THROW(verify(order, plan, o), Error);
  o = quick();
  o.timestep = -1;
  try {
    verify(order, plan, o);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("timestep = -1"), std::string::npos) << e.what();
  }
  o = quick();
  o.transport = {{Vec2(3.0, 0.0), 0.3}};
  EXPECT_THROW(o.validate(), Error);  // does not come back to rest
  plan.placements.push_back(at({0.2, 0.2, 0.05}));
  EXPECT_THROW(verify(order, plan, quick()), Error);  // more placements than items
}

TEST(Scene, DescribesContainerAndItems) {
  Order order = make_order({box_item("a", {0.1, 0.2, 0.05}, 0.5, HandlingType::Breakable)});
  order.container.wall_thickness = 0.004;
  Plan plan;
  plan.placements = {at({0.1, 0.1, 0.05}, Orientation::HDW)};
  plan.sequence = {0};
  const Scene s = build_scene(order, plan, VerifyOptions{});
  ASSERT_EQ(s.items.size(), 1U);
  EXPECT_EQ(s.items[0].body, "item_0");
  EXPECT_EQ(s.items[0].size, Vec3(0.05, 0.2, 0.1));  // H, D, W along x, y, z
  EXPECT_DOUBLE_EQ(s.wall_thickness, 0.004);
  EXPECT_NE(s.mjcf.find("name=\"container_x\""), std::string::npos);
  EXPECT_NE(s.mjcf.find("name=\"wall_y1\""), std::string::npos);
  EXPECT_NE(s.mjcf.find("size=\"0.025 0.1 0.05\""), std::string::npos);
  EXPECT_NE(s.mjcf.find("angle=\"radian\""), std::string::npos);
  EXPECT_NE(s.mjcf.find("impratio=\"10\""), std::string::npos);
  EXPECT_EQ(s.items[0].rgba, handling_colour(TypeSet::of(HandlingType::Breakable)));
  EXPECT_NE(handling_colour(TypeSet::of(HandlingType::Rigid)), handling_colour(TypeSet::of(HandlingType::Other)));
}

}  // namespace
}  // namespace robopack::sim
