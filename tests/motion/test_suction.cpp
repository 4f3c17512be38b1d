// The suction capacity model, the payload-aware time scaling of held-item motions and the
// upright transfer (straight tool moves turning only about the vertical).

#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/motion/collision.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/motion/transfer.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;
using testing::ik;
using testing::top_down;
constexpr double kDeg = std::numbers::pi / 180;

SuctionModel cup24(double safety = 1.0) {
  SuctionModel s;
  s.cup_diameter = 0.024;
  s.safety_factor = safety;
  return s;
}

TEST(Suction, HoldingForceAndTheExecutorsTableValues) {
  EXPECT_NEAR(cup24().holding_force(), 60e3 * std::numbers::pi * 0.012 * 0.012, 1e-9);
  EXPECT_NEAR(cup24().holding_force(), 27.14, 0.01);
  // docs/execute.md: liquid detergent (784 g, 118 mm) holds 1.3 m/s² laterally and about 7.5° of tilt.
  const double a = allowed_acceleration(cup24(), 0.784, 0.118);
  EXPECT_NEAR(a, (27.143 - 0.784 * kGravity) * 0.012 / (2 * 0.784 * 0.118), 0.01);
  EXPECT_NEAR(a, 1.26, 0.02);
  const Vec3 down(0, 0, -1);
  EXPECT_NEAR(suction_load_ratio(cup24(), 0.784, 0.118, down, Vec3(a, 0, 0)), 1.0, 1e-9);
  auto tilted = [](double deg) { return Vec3(std::sin(deg * kDeg), 0, -std::cos(deg * kDeg)); };
  EXPECT_LT(suction_load_ratio(cup24(), 0.784, 0.118, tilted(7), Vec3::Zero()), 1.0);
  EXPECT_GT(suction_load_ratio(cup24(), 0.784, 0.118, tilted(8), Vec3::Zero()), 1.0);
  // The safety factor halves the capacity: less acceleration allowed, none at all for 1.5 kg.
  EXPECT_LT(allowed_acceleration(cup24(2.0), 0.784, 0.118), 0.5 * a);
  EXPECT_EQ(allowed_acceleration(cup24(2.0), 1.5, 0.118), 0.0);
  // Shear bounds it when the lever is short.
  EXPECT_NEAR(allowed_acceleration(cup24(), 0.2, 0.0), 0.5 * (27.143 - 0.2 * kGravity) / 0.2, 0.01);
}

TEST(Suction, ToolCupDiameterFromTheToolUrdf) {
  EXPECT_NEAR(tool_cup_diameter(default_cell().model), 0.040, 1e-12);  // radius 20 mm
  robot::Model bare = default_cell().model;
  for (robot::Link& l : bare.links) l.shapes.clear();
  EXPECT_NEAR(tool_cup_diameter(bare), 0.040, 1e-12);
  EXPECT_NEAR(tool_cup_diameter(bare, 0.030), 0.030, 1e-12);
}

TEST(Suction, ValidateNamesTheField) {
  SuctionModel s;
  s.safety_factor = 0.5;
  testing::expect_error_naming([&] { s.validate(); }, "suction.safety_factor");
  s = SuctionModel{};
  s.vacuum = 0;
  EXPECT_THROW(s.validate(), Error);
  for (const double bad : {0.0, -0.1, 1.01}) {
    s = SuctionModel{};
    s.max_load = bad;
    testing::expect_error_naming([&] { s.validate(); }, "suction.max_load");
  }
  // The limit in the units of suction_load_ratio() (the capacity F_hold / k): 0.85 × 2.
  EXPECT_NEAR(SuctionModel{}.load_limit(), 1.7, 1e-12);
}

// An item hanging under the cup (top grasp): its centre `lever` below the lip, its up axis the
// tool's -z.
HeldPayload hanging(double mass, double lever) {
  HeldPayload p;
  p.mass = mass;
  p.X_tip_com = Pose::Identity();
  p.X_tip_com.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix();
  p.X_tip_com.translation() = Vec3(0, 0, lever);
  return p;
}

// An upright transfer between two top-down poses over the default cell, with a held box.
std::vector<VecX> upright_path(CollisionWorld& world, const Pose& A, const Pose& B, std::vector<std::size_t>& corners) {
  HeldItem held;
  held.X_tip_item = hanging(0.5, 0.1).X_tip_com;
  held.size = Vec3(0.1, 0.08, 0.2);
  held.name = "box";
  world.set_held_item(held, true);
  std::vector<VecX> path;
  std::string why;
  EXPECT_TRUE(upright_transfer(default_cell(), world, ik(A), ik(B), held, TransferOptions{}, path, corners, why)) << why;
  world.set_held_item(std::nullopt);
  return path;
}

// upright_path() from above the pick station (yaw 0) to above the box (yaw 1 rad): the held
// motion the timing tests measure.
std::vector<VecX> pick_to_box_path(CollisionWorld& world, std::vector<std::size_t>& corners) {
  return upright_path(world, top_down(Vec3(0.05, 0.55, -0.05), 0.0), top_down(Vec3(0.56, 0.0, 0.02), 1.0), corners);
}

TEST(Transfer, UprightTransferKeepsTheCupVerticalAndEndsInTheGoal) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  const Pose A = top_down(Vec3(0.05, 0.55, -0.05), 0.3), B = top_down(Vec3(0.56, 0.0, 0.02), 0.3 + 2.0);
  std::vector<std::size_t> corners;
  const std::vector<VecX> path = upright_path(world, A, B, corners);
  ASSERT_EQ(corners.size(), 2U);
  ASSERT_GT(path.size(), 50U);
  EXPECT_EQ((path.front() - ik(A)).norm(), 0.0);
  EXPECT_EQ((path.back() - ik(B)).norm(), 0.0);
  // Dense: every 0.002 rad between the vertices.
  EXPECT_LT(max_item_tilt(cell.model, cell.cell.X_world_base, path, hanging(0.5, 0.1), 0.002), 0.5 * kDeg);
  for (std::size_t k = 1; k < path.size(); ++k) EXPECT_LE((path[k] - path[k - 1]).cwiseAbs().maxCoeff(), 0.1 + 1e-12);
  // The way up and down is vertical: the highest tool point is above both ends.
  robot::Data data = robot::make_data(cell.model);
  double top = -1e9;
  for (const VecX& q : path) top = std::max(top, (cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q)).translation().z());
  EXPECT_GE(top, 0.02 - 1e-9);
}

TEST(Transfer, PayloadTimingBoundsTheMeasuredLoadAndSlowsHeavyItemsMore) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  std::vector<std::size_t> corners;
  const std::vector<VecX> path = pick_to_box_path(world, corners);
  const VecX v = cell.model.velocity_limits(), a = 2.0 * v;
  const SuctionModel s = cup24(2.0);
  std::vector<TrajectoryPoint> free_run;
  double T0 = 0;
  std::size_t from = 0;
  for (std::size_t k = 0; k <= corners.size(); ++k) {
    const std::size_t to = k < corners.size() ? corners[k] : path.size() - 1;
    T0 += time_parameterize(std::vector<VecX>(path.begin() + static_cast<std::ptrdiff_t>(from),
                                              path.begin() + static_cast<std::ptrdiff_t>(to) + 1),
                            v, a, false, T0, 0.02, free_run);
    from = to;
  }
  double peak0 = 0, ratio0 = 0;
  measure_held_load(cell.model, cell.cell.X_world_base, free_run, s, hanging(0.784, 0.118), peak0, ratio0);
  ASSERT_GT(ratio0, 1.0) << "the unscaled transfer must overload the cup for this test to mean anything";
  std::vector<TrajectoryPoint> light_out, heavy_out;
  const HeldTiming light = time_parameterize_held(cell.model, cell.cell.X_world_base, path, corners, v, a, false, 0.0, 0.02, s,
                                                  hanging(0.138, 0.125), 20.0, light_out);
  const HeldTiming heavy = time_parameterize_held(cell.model, cell.cell.X_world_base, path, corners, v, a, false, 0.0, 0.02, s,
                                                  hanging(0.784, 0.118), 20.0, heavy_out);
  EXPECT_GT(heavy.time_scale, 1.0);
  EXPECT_GT(heavy.time_scale, light.time_scale);
  EXPECT_GT(heavy.duration, light.duration);
  EXPECT_NEAR(heavy.duration, heavy.time_scale * T0, 1e-6 * T0 + 1e-9);
  // The scaled trajectory, measured again: within the capacity (2 % for the sampling), and
  // about the 1/s² scaling of the unscaled peak: the load is measured on the executor's cubic
  // Hermite reference through the 20 ms samples, which overshoots a step of the trapezoid's
  // acceleration by up to about half, depending on where in a sample period the step falls.
  double peak = 0, ratio = 0;
  measure_held_load(cell.model, cell.cell.X_world_base, heavy_out, s, hanging(0.784, 0.118), peak, ratio);
  EXPECT_LE(ratio, 1.02);
  EXPECT_NEAR(ratio, heavy.peak_load_ratio, 1e-12);
  EXPECT_NEAR(peak, heavy.peak_acceleration, 1e-12);
  const double scaled = peak * heavy.time_scale * heavy.time_scale / peak0;
  EXPECT_GT(scaled, 1 / 1.5);
  EXPECT_LT(scaled, 1.5);
  EXPECT_LT((heavy_out.back().q - path.back()).norm(), 1e-9);
}

// An item held on a horizontal cup (a side grasp), 30 mm behind the lip of the 24 mm cup
// (27.1 N), safety factor 2: 0.45 kg peels the cup with 2 L m g / r = 5 m g, 0.81 × the holding
// force at rest, 1.63 × the capacity F_hold / 2; the safety factor cannot be kept and the timing
// aims at 10 % over the weight: 1.79 × the capacity, 0.90 × the holding force, with no margin
// for the dynamics the model leaves out (the study's drops at 1.01 × came from side grasps
// planned that close to it). With suction.max_load (0.85) the target is capped at 1.7.
TEST(Transfer, PayloadTimingKeepsASideGraspWithinTheLoadLimit) {
  const RobotCell& cell = default_cell();
  const Eigen::Matrix3d side = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()).toRotationMatrix();
  Pose A = top_down(Vec3(0.56, 0.0, 0.10), 0.0), B = top_down(Vec3(0.45, 0.30, 0.25), 0.0);
  A.linear() = side * A.linear();
  B.linear() = side * B.linear();
  const std::vector<VecX> path = {ik(A), ik(B)};
  const VecX v = cell.model.velocity_limits(), a = 2.0 * v;
  HeldPayload held;
  held.mass = 0.45;
  held.X_tip_com.translation() = Vec3(0, 0, 0.03);
  SuctionModel s = cup24(2.0);
  std::vector<TrajectoryPoint> out;
  const HeldTiming t = time_parameterize_held(cell.model, cell.cell.X_world_base, path, {}, v, a, false, 0.0, 0.02, s,
                                              held, 20.0, out);
  ASSERT_GT(1.1 * t.static_load_ratio, s.load_limit()) << "the old target must lie over the limit for this test";
  ASSERT_LT(t.static_load_ratio, s.load_limit());
  EXPECT_GT(t.time_scale, 1.0);
  EXPECT_LE(t.peak_load_ratio, s.load_limit());
  double peak = 0, ratio = 0;
  measure_held_load(cell.model, cell.cell.X_world_base, out, s, held, peak, ratio);
  EXPECT_LE(ratio / s.safety_factor, s.max_load);
  // Without the margin (max_load 1): the old target, over 0.85 × the holding force.
  s.max_load = 1.0;
  std::vector<TrajectoryPoint> out1;
  const HeldTiming t1 = time_parameterize_held(cell.model, cell.cell.X_world_base, path, {}, v, a, false, 0.0, 0.02, s,
                                               held, 20.0, out1);
  EXPECT_GT(t1.peak_load_ratio, 1.7);
  EXPECT_LT(t1.time_scale, t.time_scale);
}

// The load track of a held motion on another forward kinematics (the executor's): the same
// figures as measure_held_load() on the planner's model, and evaluated at a time scale s it is
// the load of the trajectory with every time stretched by s (the executor's re-timing, docs/
// execute.md "Re-timing the held segments"); time_scale_for_load() finds the smallest such s.
TEST(Suction, LoadTrackAtATimeScaleIsTheStretchedTrajectorysLoad) {
  const RobotCell& cell = default_cell();
  CollisionWorld world(cell);
  std::vector<std::size_t> corners;
  const std::vector<VecX> path = pick_to_box_path(world, corners);
  const VecX v = cell.model.velocity_limits(), a = 2.0 * v;
  std::vector<TrajectoryPoint> traj;
  time_parameterize(path, v, a, false, 0.0, 0.02, traj);
  const SuctionModel s = cup24(1.0);
  const HeldPayload held = hanging(0.784, 0.118);
  robot::Data data = robot::make_data(cell.model);
  const ToolPoseFn fk = [&](const VecX& q) { return Pose(cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q)); };
  const HeldLoadTrack track = held_load_track(fk, traj, held);
  double peak = 0, ratio = 0;
  measure_held_load(cell.model, cell.cell.X_world_base, traj, s, held, peak, ratio);
  EXPECT_EQ(peak_load_ratio(track, s), ratio);
  ASSERT_GT(ratio, 0.6) << "the unscaled motion must be over the target for this test to mean anything";
  // Stretched by 1.7: every time, the velocities / 1.7.
  std::vector<TrajectoryPoint> slow = traj;
  for (TrajectoryPoint& p : slow) p.t *= 1.7, p.qd /= 1.7;
  double peak_slow = 0, ratio_slow = 0;
  measure_held_load(cell.model, cell.cell.X_world_base, slow, s, held, peak_slow, ratio_slow);
  EXPECT_NEAR(peak_slow, peak / (1.7 * 1.7), 1e-9 * peak);
  EXPECT_NEAR(peak_load_ratio(track, s, 1.7), ratio_slow, 1e-9);
  EXPECT_LT(ratio_slow, ratio);
  // The smallest scale within 0.6: at it within, 1 % faster over.
  const double k = time_scale_for_load(track, s, 0.6, 20.0);
  EXPECT_GT(k, 1.0);
  EXPECT_LE(peak_load_ratio(track, s, k), 0.6);
  EXPECT_GT(peak_load_ratio(track, s, k / 1.01), 0.6);
  EXPECT_EQ(time_scale_for_load(track, s, 1.01 * ratio, 20.0), 1.0);
  // The weight alone over the target: the largest scale.
  EXPECT_EQ(time_scale_for_load(track, s, 0.5 * peak_load_ratio(track, s, 1e6), 3.0), 3.0);
  EXPECT_THROW(peak_load_ratio(track, s, 0.5), Error);
  EXPECT_THROW(time_scale_for_load(track, s, 0.85, 0.9), Error);
}

}  // namespace
}  // namespace robopack::motion
