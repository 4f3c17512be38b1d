#pragma once
// Shared test fixtures: the default cell and small hand-built orders and plans.
#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/motion/cell.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <Eigen/Geometry>

#include <numbers>

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace robopack::motion::testing {

inline const RobotCell& default_cell() {
  static const RobotCell cell = load_robot_cell(io::read_cell_file(ROBOPACK_SOURCE_DIR "/data/cells/default.json"));
  return cell;
}

/// `order` with only the orientations that leave the default tool's cup a face to hold (and,
/// for side grasps, a face that holds the item's weight), as
/// `robopack plan` and `pack` plan it (arrange::filter_for_cup).
inline Order cup_order(const Order& order) {
  arrange::CupOptions cup;
  cup.diameter = tool_cup_diameter(default_cell().model);
  SuctionModel suction;  // side faces must hold the item's weight, as the CLI asks (planning.cpp)
  suction.cup_diameter = cup.diameter;
  cup.holding_force = suction.holding_force();
  cup.friction = suction.friction;
  return arrange::filter_for_cup(order, cup).order;
}

inline Item make_item(const std::string& id, Vec3 size, double mass = 0.3) {
  Item it;
  it.id = id;
  it.name = id;
  it.size = size;
  it.mass = mass;
  return it;
}

// The paper's container with the given items placed (WDH) with their bottom-face centres at xy, z.
struct Placed {
  std::string id;
  Vec3 size;
  Vec3 centre;
};

inline void build(const std::vector<Placed>& items, Order& order, Plan& plan) {
  order = Order{};
  order.name = "test";
  order.container.size = Vec3(0.32, 0.27, 0.36);
  plan = Plan{};
  for (std::size_t i = 0; i < items.size(); ++i) {
    order.items.push_back(make_item(items[i].id, items[i].size));
    Placement p;
    p.packed = true;
    p.position = items[i].centre;
    plan.placements.push_back(p);
    plan.sequence.push_back(static_cast<int>(i));
  }
}

/// A top-down tool pose (cup axis down) at `p` [m] in the world, turned by `yaw` [rad] about z.
inline Pose top_down(const Vec3& p, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

/// The default cell's analytical IK at world tool pose `X` (from its home); a failure fails the test.
inline VecX ik(const Pose& X) {
  VecX q(7);
  EXPECT_TRUE(robot::srs_ik(default_cell().kin, default_cell().cell.X_world_base.inverse() * X, default_cell().cell.home, q));
  return q;
}

/// A deterministic arrangement budget: no wall clock, `generations` BRKGA generations.
inline arrange::PlannerOptions quick_arrangement(int generations) {
  arrange::PlannerOptions o;
  o.time_limit_s = 0;  // deterministic
  o.max_generations = generations;
  return o;
}

/// Expects `f()` to throw robopack::Error whose message names `field`.
template <class F>
void expect_error_naming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no error naming " << field;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace robopack::motion::testing
