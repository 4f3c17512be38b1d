// The camera over the box (ExecuteOptions::box_camera): an item that lands off its plan moves the
// next item's place target away from it; without the camera the target stays as planned.
#include "robopack/sim/execute.hpp"
#include "robopack/sim/execute_io.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/planner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace robopack::sim {
namespace {

/// Two 100 x 100 x 80 mm items of 0.3 kg planned side by side along x on the floor of a
/// 320 x 270 x 360 mm box, 2 mm apart, with the motion planner's motions in the default cell.
struct TwoItems {
  Order order;
  Plan plan;
  std::vector<ItemTrajectory> trajectories;
};

TwoItems two_items() {
  const motion::RobotCell cell = motion::load_robot_cell(io::read_cell_file(io::default_cell_path()));
  TwoItems c;
  c.order.name = "box-camera";
  c.order.container.size = Vec3(0.32, 0.27, 0.36);
  for (const char* id : {"left", "right"}) {
    Item it;
    it.id = it.name = id;
    it.size = Vec3(0.1, 0.1, 0.08);
    it.mass = 0.3;
    c.order.items.push_back(it);
  }
  for (double x : {0.1, 0.202}) {
    Placement pl;
    pl.packed = true;
    pl.position = Vec3(x, 0.135, 0.04);
    c.plan.placements.push_back(pl);
  }
  c.plan.sequence = {0, 1};
  motion::MotionOptions mo;
  mo.seed = 5;
  const motion::MotionResult m = motion::plan_motions(cell, c.order, c.plan, mo);
  c.trajectories = parse_trajectories(io::motion_to_json(c.order, cell, m).dump(), c.order);
  return c;
}

/// Only the pick position noise, picked where the item is expected (no pick camera): the first
/// item lands off by the pick error.
ExecuteOptions off_landing(std::uint64_t seed) {
  ExecuteOptions o;
  o.physics.transport.clear();
  o.physics.final_settle_time = 0.2;
  o.settle_time = 0.2;
  o.suction.cup_diameter = 0.040;
  o.noise.enabled = true;
  o.noise.pick_yaw = o.noise.size = o.noise.joint_offset = o.noise.gain_scale = 0.0;
  o.noise.pick_position = 0.003;
  o.noise.seed = seed;
  o.perception.enabled = false;
  return o;
}

TEST(BoxCamera, AnItemLandedOffMovesTheNextTargetAway) {
  const TwoItems c = two_items();
  ASSERT_EQ(c.trajectories.size(), 2U);
  const ExecutionCell cell = read_execution_cell(default_execution_cell_path());
  // Seed 5 puts the left item 4.2 mm towards +x and picks the right one 0.8 mm off (found by
  // trying seeds 1-80): the left item lands beyond the 2 mm gap the plan leaves to the right one.
  ExecuteOptions o = off_landing(5);
  const ExecutionResult open = execute(c.order, c.plan, cell, c.trajectories, o);
  ASSERT_EQ(open.items.size(), 2U);
  const double off = open.items[0].placed_position.x() - c.plan.placements[0].position.x();
  ASSERT_GT(off, 0.0015) << "the premise: the left item lands towards the right one";
  EXPECT_EQ(open.items[1].place_shift.x(), 0.0);  // open loop: as planned
  EXPECT_EQ(open.items[1].box_seen_error, 0.0);

  o.box_camera.enabled = true;
  const ExecutionResult closed = execute(c.order, c.plan, cell, c.trajectories, o);
  const ItemExecution& left = closed.items[0];
  const ItemExecution& right = closed.items[1];
  // The left item is played as before (nothing in the box yet); the camera saw it where it is
  // (its noise: 0.5 mm sigma per axis).
  EXPECT_EQ(left.place_shift.x(), 0.0);
  EXPECT_NEAR(left.placed_position.x(), open.items[0].placed_position.x(), 1e-9);
  const double seen_off = (left.placed_position - c.plan.placements[0].position).head<2>().norm();
  EXPECT_NEAR(right.box_seen_error, seen_off, 0.002);
  // The right item's target moves away by what the left one took of the gap, less the 2 mm
  // gap and plus the 1 mm kept, within the camera's error; it lands there.
  const double want = off - 0.002 + 0.001;
  EXPECT_GT(right.place_shift.x(), 0.0);
  EXPECT_NEAR(right.place_shift.x(), std::max(0.0, want), 0.0015);
  EXPECT_NEAR(right.placed_position.x() - c.plan.placements[1].position.x(), right.place_shift.x(), 0.0015);
  EXPECT_EQ(closed.place_corrections, 1);
  EXPECT_GE(right.box_replan_time, 0.0);
  // Open loop the right item's descent met the left one; closed loop it keeps clear.
  EXPECT_GE(open.collisions + open.descent_touches, 1);
  EXPECT_EQ(closed.collisions, 0);
  EXPECT_TRUE(right.placed_ok) << right.explanation;
  // The same noise draws: the camera's errors come from a stream of their own.
  EXPECT_EQ(closed.items[1].pick_offset, open.items[1].pick_offset);
}

TEST(BoxCamera, OptionsOutOfRangeAreRefusedByName) {
  ExecuteOptions o;
  o.box_camera.max_shift = 0.2;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("box_camera.max_shift"), std::string::npos) << e.what();
  }
  o = ExecuteOptions{};
  o.box_camera.position = -1e-3;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace robopack::sim
