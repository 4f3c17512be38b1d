// Tests of the planner's tipping check (PlannerOptions::tip_acceleration): an item too narrow
// for the transport acceleration is kept against what holds it, and the option is validated.
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace robopack::arrange {
namespace {

/// A 5 cm thin, 30 cm tall item that must stand (half base over COM height 0.17, below
/// 3 m/s² / g = 0.31) and a 20 cm cube, in a box 26 cm wide: side by side they leave 7 mm.
Order thin_and_cube() {
  Order o;
  o.container.size = Vec3(0.26, 0.3, 0.35);
  Item thin;
  thin.id = "thin";
  thin.size = Vec3(0.05, 0.2, 0.3);
  thin.mass = 1.0;
  thin.orientations = OrientationSet::none();
  thin.orientations.insert(Orientation::WDH);
  Item cube;
  cube.id = "cube";
  cube.size = Vec3(0.2, 0.2, 0.2);
  cube.mass = 1.0;
  o.items = {thin, cube};
  return o;
}

TEST(Tipping, ThinItemIsHeldOnItsNarrowSide) {
  const Order order = thin_and_cube();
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
