// Tests of the planner's tipping check (PlannerOptions::tip_acceleration): an item too narrow
// for the transport acceleration is kept against what holds it, and the option is validated.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

namespace robopack::arrange {
namespace {

TEST(Tipping, ThinItemIsHeldOnItsNarrowSide) {
  // 26 cm wide: side by side they leave 7 mm.
  const Order order = thin_and_cube(0.26);
  PlannerOptions o = quick(1);
  o.clearance = 0.001;
  o.tip_acceleration = 3.0;
  o.center_cog = false;  // The centring shift would move the pair off the wall (7 mm of room).
  // With the check, the thin item is held along its narrow axis by a wall or the cube (the
  // 7 mm of room leave no place where both hold it: one side at least).
  const Plan plan = plan_robopack(order, o);
  expect_valid(order, plan, o.min_support, "tipping on");
  ASSERT_EQ(plan.packed_count(), 2);
  const Aabb thin = plan.box(order, 0), cube = plan.box(order, 1);
  const double hold = o.clearance + 0.003;
  const bool wall_left = thin.min.x() <= hold, wall_right = order.container.size.x() - thin.max.x() <= hold;
  const bool cube_right = cube.min.x() - thin.max.x() >= 0 && cube.min.x() - thin.max.x() <= hold;
  const bool cube_left = thin.min.x() - cube.max.x() >= 0 && thin.min.x() - cube.max.x() <= hold;
  EXPECT_TRUE(wall_left || wall_right || cube_left || cube_right)
      << "thin x " << thin.min.x() << ".." << thin.max.x() << ", cube x " << cube.min.x() << ".." << cube.max.x();
  // Without it (tip_acceleration 0) the plan is still valid.
  o.tip_acceleration = 0;
  expect_valid(order, plan_robopack(order, o), o.min_support, "tipping off");
}

/// Over generated orders 1..`orders` (5-25 items, as the motion tests use): the sum of
/// `count` over the plans made with `on` and with `off`, each plan checked valid.
template <typename Count>
std::pair<int, int> count_on_and_off(int orders, const PlannerOptions& on, const PlannerOptions& off, Count count) {
  std::pair<int, int> sums{0, 0};
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(orders); ++seed) {
    GeneratorOptions g;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    g.seed = seed;
    const Order order = generate_order(g);
    const Plan a = plan_robopack(order, on), b = plan_robopack(order, off);
    expect_valid(order, a, on.min_support, "on, order " + std::to_string(seed));
    expect_valid(order, b, off.min_support, "off, order " + std::to_string(seed));
    sums.first += count(order, a);
    sums.second += count(order, b);
  }
  return sums;
}

// The check must make a difference: over seeded generated orders (many tall, narrow retail
// items), the plans with it leave at most 70 % of the narrow sides free that the plans without
// it leave (measured: 35 against 52; 33 against 63 before side grasps tried the walls' middles),
// and stay valid. Removing the check (or making it a no-op) fails this test.
TEST(Tipping, CheckLeavesFewerNarrowSidesFree) {
  PlannerOptions on = quick(1, 12, 4, 20);
  on.clearance = 0.001;
  on.tip_acceleration = 3.0;
  PlannerOptions off = on;
  off.tip_acceleration = 0;
  const double hold = on.clearance + 0.003;
  const auto [with, without] = count_on_and_off(
      12, on, off, [&](const Order& order, const Plan& plan) { return free_tipping_sides(order, plan, 3.0, hold); });
  EXPECT_GT(without, 0) << "the orders should need the check";
  EXPECT_LE(10 * with, 7 * without) << "with the check " << with << " free narrow sides, without " << without;
}

// The column check (PlannerOptions::tip_columns) must make a difference: over seeded generated
// orders, the plans with it leave fewer loaded items whose column (the item with what rests on
// it) could tip on a side nothing holds than the plans that judge each item alone (measured
// on 40 orders: 16 against 33; at the smaller budget of CheckLeavesFewerNarrowSidesFree the
// search has no room to act on it: 8 against 7), and stay valid.
TEST(Tipping, ColumnCheckLeavesFewerColumnsFree) {
  PlannerOptions on = quick(1, 24, 30, 150);
  on.clearance = 0.002;
  on.tip_acceleration = 3.0;
  PlannerOptions off = on;
  off.tip_columns = false;
  const double hold = on.clearance + 0.003;
  const auto [with, without] = count_on_and_off(
      40, on, off, [&](const Order& order, const Plan& plan) { return free_column_sides(order, plan, 3.0, hold); });
  EXPECT_GT(without, 0) << "the orders should need the check";
  EXPECT_LE(3 * with, 2 * without) << "with the column check " << with << " free column sides, without " << without;
}

TEST(Tipping, OptionIsValidated) {
  PlannerOptions o;
  o.tip_acceleration = -1;
  try {
    o.validate();
    FAIL() << "a negative tip_acceleration was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tip_acceleration"), std::string::npos) << e.what();
  }
  o.tip_acceleration = 100;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace robopack::arrange
