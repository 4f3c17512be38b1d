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

// The check must make a difference: over seeded generated orders (many tall, narrow retail
// items), the plans with it leave at most two thirds of the narrow sides free that the plans
// without it leave (measured: 33 against 63), and stay valid. Removing the check (or making it
// a no-op) fails this test.
TEST(Tipping, CheckLeavesFewerNarrowSidesFree) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    GeneratorOptions g;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    g.seed = seed;
    const Order order = generate_order(g);
    PlannerOptions o = quick(1, 12, 4, 20);
    o.clearance = 0.001;
    const double hold = o.clearance + 0.003;
    o.tip_acceleration = 3.0;
    const Plan on = plan_robopack(order, o);
    expect_valid(order, on, o.min_support, "tipping on, seed " + std::to_string(seed));
    with += free_tipping_sides(order, on, 3.0, hold);
    o.tip_acceleration = 0;
    without += free_tipping_sides(order, plan_robopack(order, o), 3.0, hold);
  }
  EXPECT_GT(without, 0) << "the orders should need the check";
  EXPECT_LE(3 * with, 2 * without) << "with the check " << with << " free narrow sides, without " << without;
}

// The column check (PlannerOptions::tip_columns) must make a difference: over seeded generated
// orders, the plans with it leave fewer loaded items whose column (the item with what rests on
// it) could tip on a side nothing holds than the plans that judge each item alone (measured
// on 40 orders: 16 against 33; at the smaller budget of CheckLeavesFewerNarrowSidesFree the
// search has no room to act on it: 8 against 7), and stay valid.
TEST(Tipping, ColumnCheckLeavesFewerColumnsFree) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    GeneratorOptions g;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    g.seed = seed;
    const Order order = generate_order(g);
    PlannerOptions o = quick(1, 24, 30, 150);
    o.clearance = 0.002;
    const double hold = o.clearance + 0.003;
    o.tip_acceleration = 3.0;
    const Plan on = plan_robopack(order, o);
    expect_valid(order, on, o.min_support, "columns on, seed " + std::to_string(seed));
    with += free_column_sides(order, on, 3.0, hold);
    o.tip_columns = false;
    const Plan off = plan_robopack(order, o);
    expect_valid(order, off, o.min_support, "columns off, seed " + std::to_string(seed));
    without += free_column_sides(order, off, 3.0, hold);
  }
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
