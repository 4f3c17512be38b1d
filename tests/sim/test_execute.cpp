// Execution of a plan by the simulated robot (issue 7), on hand-built joint trajectories:
// straight Cartesian moves solved with the analytical IK, joint-space moves in between,
// each segment a rest-to-rest quintic in time. Small scenes, a few simulated seconds.
#include "robopack/sim/execute.hpp"
#include "robopack/sim/execute_animation.hpp"
#include "robopack/sim/execute_io.hpp"
#include "robopack/sim/execute_robot.hpp"
#include "robopack/sim/pick_correction.hpp"
#include "robopack/sim/result_json.hpp"

#include "execute_support.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/model.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

namespace robopack::sim {
namespace {

using Eigen::VectorXd;
using namespace test_support;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Order one_item_order(double mass) {
  Order o;
  o.name = "one";
  o.container.size = Vec3(0.30, 0.25, 0.20);
  o.container.wall_thickness = 0.005;
  Item it;
  it.id = "box";
  it.name = "test box";
  it.size = Vec3(0.10, 0.08, 0.06);
  it.mass = mass;
  o.items.push_back(it);
  return o;
}

Plan one_item_plan() {
  Plan p;
  Placement pl;
  pl.packed = true;
  pl.position = Vec3(0.15, 0.125, 0.03);
  p.placements.push_back(pl);
  p.sequence = {0};
  return p;
}

// MuJoCo's pose of `body` (after mj_forward) is `X`, to 1e-9 m and 1e-9 per rotation entry.
void expect_body_pose(const mjData* d, int body, const Pose3& X) {
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(d->xpos[3 * body + a], X.translation()(a), 1e-9);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(d->xmat[9 * body + 3 * a + b], X.linear()(a, b), 1e-9);
}

// The bodies and actuators of a RobotMjcf as a MuJoCo model (written to a temporary file named
// `name` and loaded with mj_loadXML), with its data; both freed with it. `model` is null, with
// MuJoCo's message in `error`, if the MJCF does not load.
struct LoadedMjcf {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  std::string error;
  LoadedMjcf(const RobotMjcf& r, const std::string& name) {
    const std::string xml = "<mujoco><compiler angle=\"radian\"/><worldbody>" + r.bodies +
                            "</worldbody><actuator>" + r.actuators + "</actuator></mujoco>";
    const std::string path = ::testing::TempDir() + "/" + name + ".xml";
    std::ofstream(path) << xml;
    char message[512] = "";
    model = mj_loadXML(path.c_str(), nullptr, message, sizeof message);
    error = message;
    if (model != nullptr) data = mj_makeData(model);
  }
  LoadedMjcf(const LoadedMjcf&) = delete;
  LoadedMjcf& operator=(const LoadedMjcf&) = delete;
  ~LoadedMjcf() {
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

struct Motion {
  ItemTrajectory tr;
  Vec3 prepick, pick, preplace, place;
};

/// Pick the item of one_item_order() at the cell's pick station, place it at its plan.
/// `lift_time` sets how hard the item is accelerated upwards; `press` puts the pick pose that
/// far into the item's top face (the cup presses the item onto the pick table).
Motion pick_and_place(Kinematics& k, const ExecutionCell& cell, const Order& order, const Plan& plan,
                      double lift_time = 0.6, bool place = true, double press = 0.0) {
  Motion m;
  const double h = order.items[0].size.z();
  m.pick = cell.X_world_pick * Vec3(0, 0, h - press);
  m.prepick = m.pick + Vec3(0, 0, 0.15);
  m.place = cell.X_world_container * (plan.placements[0].position + Vec3(0, 0, 0.5 * h + 0.005));
  m.preplace = m.place + Vec3(0, 0, 0.25);
  VectorXd home(7);
  home << 0, 0.35, 0, -1.6, 0, 1.1, 0;
  const VectorXd q_prepick = k.ik(m.prepick, home);
  const auto down = k.line(m.prepick, m.pick, q_prepick);
  std::vector<VectorXd> up(down.rbegin(), down.rend());
  const VectorXd q_preplace = k.ik(m.preplace, up.back());
  const auto descent = k.line(m.preplace, m.place, q_preplace);
  std::vector<VectorXd> retreat(descent.rbegin(), descent.rend());
  ItemTrajectory& tr = m.tr;
  tr.item = 0;
  segment(tr, {home, q_prepick}, 1.2, "approach");
  segment(tr, down, 0.6, "pick-descent");
  tr.t_grasp = tr.t.back();
  segment(tr, up, lift_time, "lift");
  if (place) {
    segment(tr, {up.back(), q_preplace}, 1.6, "transfer");
    segment(tr, descent, 0.6, "descent");
    tr.t_release = tr.t.back();
    segment(tr, retreat, 0.5, "retreat");
  } else {
    segment(tr, {up.back(), up.back()}, 0.4, "hold");
    tr.t_release = tr.t.back();
  }
  return m;
}

/// The one-item scene of the test cell with its pick-and-place motion.
struct OneItemRun {
  ExecutionCell cell;
  Order order;
  Plan plan;
  Motion m;
};

OneItemRun one_item_run() {
  OneItemRun r{test_cell(), one_item_order(0.3), one_item_plan(), {}};
  Kinematics k;
  r.m = pick_and_place(k, r.cell, r.order, r.plan);
  return r;
}

ExecuteOptions quick_options() {
  ExecuteOptions o;
  o.physics.transport.clear();  // tested by the physics check; keep these short
  o.physics.final_settle_time = 0.2;
  o.settle_time = 0.2;
  o.suction.cup_diameter = 0.040;  // these tests are sized for a 40 mm cup (75.4 N)
  return o;
}

TEST(RobotMjcf, JointsLimitsMassesFromTheUrdf) {
  const RobotMjcf r = robot_mjcf(slurp(kArm), slurp(kTool), Pose3::Identity());
  ASSERT_EQ(r.joints.size(), 7U);
  EXPECT_EQ(r.joints[0].name, "iiwa_joint_1");
  EXPECT_NEAR(r.joints[0].upper, 2.967060, 1e-9);
  EXPECT_NEAR(r.joints[3].effort, 176.0, 1e-9);
  EXPECT_NEAR(r.joints[6].velocity, 2.356194, 1e-9);
  // Link masses of the URDF: 5 + 5.76 + 6.35 + 3.5 * 3 + 1.8 + 1.2, tool 0.6 + 0.25.
  EXPECT_NEAR(r.mass, 5 + 5.76 + 6.35 + 10.5 + 1.8 + 1.2 + 0.85, 1e-9);
  EXPECT_FALSE(r.tool_geoms.empty());
  EXPECT_NE(r.bodies.find("fullinertia"), std::string::npos);
  EXPECT_THROW(robot_mjcf("<robot name='x'><link name='a'/></robot>", "", Pose3::Identity()), Error);
}

TEST(RobotMjcf, TcpMatchesTheKinematicsModel) {
  // MuJoCo's forward kinematics of the written MJCF against robopack::robot's at random q.
  const RobotMjcf r = robot_mjcf(slurp(kArm), slurp(kTool), Pose3::Identity());
  const LoadedMjcf mjcf(r, "h7_arm");
  ASSERT_NE(mjcf.model, nullptr) << mjcf.error;
  mjModel* m = mjcf.model;
  mjData* d = mjcf.data;
  Kinematics k;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const int tcp = mj_name2id(m, mjOBJ_BODY, "tcp");
  ASSERT_GE(tcp, 0);
  for (int trial = 0; trial < 5; ++trial) {
    VectorXd q(7);
    for (int j = 0; j < 7; ++j) q(j) = u(rng);
    for (int j = 0; j < 7; ++j) d->qpos[m->jnt_qposadr[j]] = q(j);
    mj_forward(m, d);
    const Pose3 X = robot::forward_kinematics(k.model, k.data, q);
    expect_body_pose(d, tcp, X);
  }
}

TEST(RobotMjcf, CupDiameterIsTheToolsCupCylinder) {
  // data/robots/suction_tool.urdf: collision "cup", a cylinder of radius 20 mm.
  EXPECT_NEAR(robot_mjcf(slurp(kArm), slurp(kTool), Pose3::Identity()).cup_diameter, 0.040, 1e-12);
  EXPECT_EQ(robot_mjcf(slurp(kArm), "", Pose3::Identity()).cup_diameter, 0.0);
}

TEST(Execute, DefaultCupIsTheToolsAndSetsTheHoldingForce) {
  const ExecutionCell cell = test_cell();
  const Order order = one_item_order(0.3);
  const Plan plan = one_item_plan();
  ExecuteOptions o = quick_options();
  o.suction.cup_diameter = 0.0;  // the default: from the tool URDF
  const ExecutionResult r = execute(order, plan, cell, {}, o);
  EXPECT_NEAR(r.cup_diameter, 0.040, 1e-12);
  EXPECT_NEAR(r.holding_force, 60e3 * std::numbers::pi * 0.020 * 0.020, 1e-9);  // 75.4 N
  EXPECT_EQ(r.not_picked, 1);  // no trajectory given
}

/// Decode an APNG written by encode_apng (chunk CRCs, sequence numbers, filters None/Sub/Up,
/// dispose none, blend source) into its full frames.
std::vector<std::vector<std::uint8_t>> decode_apng(const std::vector<std::uint8_t>& b, int& w, int& h) {
  const auto u32 = [&](std::size_t i) {
    return static_cast<std::uint32_t>(b[i]) << 24 | static_cast<std::uint32_t>(b[i + 1]) << 16 |
           static_cast<std::uint32_t>(b[i + 2]) << 8 | b[i + 3];
  };
  EXPECT_EQ(b[1], 'P');
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<std::uint8_t> canvas;
  std::uint32_t x = 0, y = 0, fw = 0, fh = 0, seq = 0, num_frames = 0;
  for (std::size_t i = 8; i + 12 <= b.size();) {
    const std::uint32_t n = u32(i);
    const std::string type(b.begin() + static_cast<long>(i) + 4, b.begin() + static_cast<long>(i) + 8);
    const std::uint8_t* data = b.data() + i + 8;
    EXPECT_EQ(crc32(0L, b.data() + i + 4, n + 4), u32(i + 8 + n)) << type;
    if (type == "IHDR") {
      w = static_cast<int>(u32(i + 8)), h = static_cast<int>(u32(i + 12));
      canvas.assign(static_cast<std::size_t>(w * h * 3), 0);
    } else if (type == "acTL") {
      num_frames = u32(i + 8);
    } else if (type == "fcTL") {
      EXPECT_EQ(u32(i + 8), seq++);
      fw = u32(i + 12), fh = u32(i + 16), x = u32(i + 20), y = u32(i + 24);
    } else if (type == "IDAT" || type == "fdAT") {
      const std::size_t skip = type == "fdAT" ? 4 : 0;
      if (skip != 0) {
        EXPECT_EQ(u32(i + 8), seq++);
      }
      const std::size_t row = fw * 3;
      std::vector<std::uint8_t> raw((row + 1) * fh);
      uLongf size = static_cast<uLongf>(raw.size());
      EXPECT_EQ(uncompress(raw.data(), &size, data + skip, n - skip), Z_OK);
      EXPECT_EQ(size, raw.size());
      std::vector<std::uint8_t> prev(row, 0), cur(row);
      for (std::uint32_t r = 0; r < fh; ++r) {
        const std::uint8_t f = raw[r * (row + 1)];
        for (std::size_t k = 0; k < row; ++k) {
          const int pred = f == 0 ? 0 : f == 1 ? (k >= 3 ? cur[k - 3] : 0) : prev[k];
          cur[k] = static_cast<std::uint8_t>(raw[r * (row + 1) + 1 + k] + pred);
        }
        std::copy(cur.begin(), cur.end(), canvas.begin() + static_cast<long>(((y + r) * static_cast<std::uint32_t>(w) + x) * 3));
        prev = cur;
      }
      frames.push_back(canvas);
    }
    i += 12 + n;
  }
  EXPECT_EQ(num_frames, frames.size());
  return frames;
}

TEST(Execute, AnimationIsAnApngOfTheFrames) {
  std::vector<Image> images(3);
  for (int k = 0; k < 3; ++k) {
    images[k].width = 7, images[k].height = 5;
    images[k].rgb.assign(7 * 5 * 3, 40);
    for (std::size_t i = 0; i < images[k].rgb.size(); i += 5) images[k].rgb[i] = static_cast<std::uint8_t>(i * 3 + 17);
  }
  images[1].rgb[3 * (2 * 7 + 3)] = 255;  // one pixel changes, then another region
  images[2] = images[1];
  for (int y = 1; y < 4; ++y) images[2].rgb[3 * (y * 7 + 5) + 1] = static_cast<std::uint8_t>(9 * y);
  const std::vector<std::uint8_t> apng = encode_apng({&images[0], &images[1], &images[2]}, 120);
  int w = 0, h = 0;
  const auto frames = decode_apng(apng, w, h);
  EXPECT_EQ(w, 7);
  EXPECT_EQ(h, 5);
  ASSERT_EQ(frames.size(), 3U);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(frames[k], images[k].rgb) << "frame " << k;
  EXPECT_THROW(encode_apng({}, 100), Error);
  Image odd = images[0];
  odd.width = 6;
  EXPECT_THROW(encode_apng({&images[0], &odd}, 100), Error);
}

TEST(Execute, OneItemPickedCarriedAndPlacedOnPlan) {
  const auto [cell, order, plan, m] = one_item_run();
  const ExecutionResult r = execute(order, plan, cell, {m.tr}, quick_options());
  ASSERT_EQ(r.items.size(), 1U);
  const ItemExecution& it = r.items[0];
  EXPECT_TRUE(r.simulation_ok);
  EXPECT_TRUE(it.picked);
  EXPECT_FALSE(it.dropped);
  EXPECT_TRUE(it.released_at_height) << it.release_height_error;
  EXPECT_LT(it.position_error, 0.005);
  EXPECT_LT(it.orientation_error, 0.05);
  // On plan already at its own placement and before the transport too.
  EXPECT_LT(it.placed_position_error, 0.005);
  EXPECT_LT(it.placed_orientation_error, 0.05);
  EXPECT_LT(it.settled_position_error, 0.005);
  EXPECT_LT(it.settled_orientation_error, 0.05);
  EXPECT_GT(it.placed_position_error + it.settled_position_error, 0.0);  // measured, not left at 0
  EXPECT_FALSE(it.tipped);
  EXPECT_TRUE(it.placed_ok) << it.explanation;
  std::string all;
  for (const std::string& f : r.failures) all += f + "\n";
  EXPECT_EQ(r.collisions, 0) << all;
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.items_placed_ok, 1);
  // 0.3 kg hanging: load about 2.9 N of 75 N, more while accelerating, far from the limit.
  EXPECT_GT(it.peak_suction_load, 0.03);
  EXPECT_LT(it.peak_suction_load, 0.3);
  EXPECT_LT(r.max_tracking_error, 0.01);
  // The planned motion, dwell, settling and final settle, plus the guarded descent's last
  // 8 mm at its approach speed (test_guarded_descent.cpp).
  const GuardedDescentOptions g;
  EXPECT_GT(r.simulated_time, m.tr.duration() + 0.2 + 0.2 + 0.2 + 0.5 * g.final_zone / g.approach_speed);
  EXPECT_LT(r.simulated_time, m.tr.duration() + 0.2 + 0.2 + 0.2 + g.final_zone / g.approach_speed + 0.5);  // + braking
  EXPECT_TRUE(r.items[0].descent_corrections.empty());
  EXPECT_GT(r.real_time_factor, 0.0);
}

TEST(Execute, SpeedOverridePlaysTheSamePathSlower) {
  const auto [cell, order, plan, m] = one_item_run();
  ExecuteOptions o = quick_options();
  o.guard.enabled = false;  // the planned path's own timing (the guard's approach zone adds time)
  o.speed_override = 0.5;
  const ExecutionResult r = execute(order, plan, cell, {m.tr}, o);
  EXPECT_NEAR(r.simulated_time, 2 * m.tr.duration() + 0.2 + 0.2 + 0.2, 0.02);
  EXPECT_TRUE(r.items[0].placed_ok) << r.items[0].explanation;
  o.speed_override = 1.5;
  EXPECT_THROW(execute(order, plan, cell, {m.tr}, o), Error);
}

TEST(Execute, HeavyItemAcceleratedHardDropsButHoldsWhenLiftedGently) {
  const ExecutionCell cell = test_cell();
  const Order order = one_item_order(6.0);  // 58.9 N of the 75.4 N holding force
  const Plan plan = one_item_plan();
  Kinematics k;
  ExecuteOptions o = quick_options();
  EXPECT_NEAR(o.suction.holding_force(), 60e3 * std::numbers::pi * 0.02 * 0.02, 1e-9);
  const Motion gentle = pick_and_place(k, cell, order, plan, 2.0, false);
  const ExecutionResult held = execute(order, plan, cell, {gentle.tr}, o);
  EXPECT_TRUE(held.items[0].picked);
  EXPECT_FALSE(held.items[0].dropped) << held.items[0].explanation;
  EXPECT_GT(held.items[0].peak_suction_load, 0.75);
  const Motion hard = pick_and_place(k, cell, order, plan, 0.3, false);  // peak 9.6 m/s^2 up
  const ExecutionResult fell = execute(order, plan, cell, {hard.tr}, o);
  EXPECT_TRUE(fell.items[0].picked);
  EXPECT_TRUE(fell.items[0].dropped);
  EXPECT_EQ(fell.items[0].drop_phase, "lift");
  EXPECT_EQ(fell.dropped, 1);
  EXPECT_FALSE(fell.items[0].placed_ok);
  EXPECT_NE(fell.items[0].explanation.find("dropped from the cup during lift"), std::string::npos)
      << fell.items[0].explanation;
  // A 60 mm cup (170 N) holds it.
  o.suction.cup_diameter = 0.060;
  EXPECT_FALSE(execute(order, plan, cell, {hard.tr}, o).items[0].dropped);
}

// The cup pressing the item onto the pick table (its pick pose 4 mm into the face, as a servo
// offset or a size error leaves it; the study's order 68 with noise: 44 N): while the item
// bears on the table the rigid weld's reaction to the press reads as a peel moment, about
// 2 x the holding force here for a 300 g box, and until 22 Dec the cup "dropped" it at the
// start of the lift. A real cup's bellows conform: the seal is judged once the item has left
// the table, where it hangs at a tenth of the holding force.
TEST(Execute, ACupPressingTheItemOnThePickTableDoesNotPeelIt) {
  const ExecutionCell cell = test_cell();
  Order order = one_item_order(0.3);
  order.items[0].size = Vec3(0.25, 0.20, 0.05);
  Plan plan = one_item_plan();
  plan.placements[0].position = Vec3(0.15, 0.125, 0.025);
  Kinematics k;
  const Motion pressing = pick_and_place(k, cell, order, plan, 0.6, true, 0.004);
  const ExecutionResult r = execute(order, plan, cell, {pressing.tr}, quick_options());
  ASSERT_EQ(r.items.size(), 1U);
  EXPECT_TRUE(r.items[0].picked);
  EXPECT_FALSE(r.items[0].dropped) << r.items[0].explanation;
  EXPECT_TRUE(r.items[0].placed_ok) << r.items[0].explanation;
  EXPECT_GT(r.items[0].peak_suction_load, 0.03);  // judged once lifted: its weight and the lift
  EXPECT_LT(r.items[0].peak_suction_load, 0.3);
}

TEST(Execute, ItemOffTheExpectedPickPoseIsNotPicked) {
  ExecutionCell cell = test_cell();
  const Order order = one_item_order(0.3);
  const Plan plan = one_item_plan();
  Kinematics k;
  const Motion m = pick_and_place(k, cell, order, plan);
  cell.X_world_pick.translation().x() += 0.045;  // the cup (r = 20 mm) overhangs the 50 mm half width
  const ExecutionResult r = execute(order, plan, cell, {m.tr}, quick_options());
  EXPECT_FALSE(r.items[0].picked);
  EXPECT_EQ(r.not_picked, 1);
  EXPECT_EQ(r.items_placed_ok, 0);
  EXPECT_NE(r.items[0].explanation.find("did not seal"), std::string::npos) << r.items[0].explanation;
  EXPECT_NE(r.items[0].explanation.find("overhangs the face edge by 15.0 mm"), std::string::npos) << r.items[0].explanation;
  // Tried again three times by default; without the noise the camera sees it where the plan
  // expects it, so each try fails the same way, after the arm has backed up along its approach.
  EXPECT_EQ(r.items[0].pick_retries, 3);
  EXPECT_EQ(r.pick_retries, 3);
  EXPECT_NE(r.items[0].explanation.find("at the last of 4 tries"), std::string::npos) << r.items[0].explanation;
  ExecuteOptions once = quick_options();
  once.pick_retries = 0;
  const ExecutionResult r0 = execute(order, plan, cell, {m.tr}, once);
  EXPECT_FALSE(r0.items[0].picked);
  EXPECT_EQ(r0.items[0].pick_retries, 0);
  EXPECT_EQ(r0.items[0].explanation.find("tries"), std::string::npos) << r0.items[0].explanation;
  EXPECT_GT(r.robot_time, r0.robot_time + 3.0);  // three retreats and approaches
}

// Each item is held with the cup its motion was planned with (ItemTrajectory::cup_diameter, a
// tool rack's): a 10 mm cup (4.7 N) drops a 1 kg item the run's 40 mm cup places, its message
// naming the cup, and a 200 mm cup overhangs the item's 100 x 80 mm top face and does not seal.
TEST(Execute, EachItemIsHeldWithTheCupItsMotionWasPlannedWith) {
  auto [cell, order, plan, m] = one_item_run();
  order.items[0].mass = 1.0;
  ExecuteOptions o = quick_options();
  const double small = 0.010;
  ASSERT_LT(o.suction.holding_force(small), order.items[0].mass * 9.81);
  ASSERT_GT(o.suction.holding_force(), 4 * order.items[0].mass * 9.81);

  const ExecutionResult run_cup = execute(order, plan, cell, {m.tr}, o);  // no cup of its own
  EXPECT_NEAR(run_cup.items[0].cup_diameter, o.suction.cup_diameter, 1e-15);
  EXPECT_FALSE(run_cup.items[0].dropped) << run_cup.items[0].explanation;
  EXPECT_TRUE(run_cup.items[0].placed_ok) << run_cup.items[0].explanation;

  ItemTrajectory tr = m.tr;
  tr.cup_diameter = small;
  const ExecutionResult r = execute(order, plan, cell, {tr}, o);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemExecution& it = r.items[0];
  EXPECT_NEAR(it.cup_diameter, small, 1e-15);
  EXPECT_TRUE(it.picked);
  EXPECT_TRUE(it.dropped);
  EXPECT_EQ(it.drop_phase, "lift");
  EXPECT_FALSE(it.placed_ok);
  EXPECT_EQ(r.dropped, 1);
  const std::string named = "× the " + std::to_string(std::lround(o.suction.holding_force(small))) +
                            " N holding force of the " + std::to_string(std::lround(1000 * small)) + " mm cup";
  EXPECT_NE(it.explanation.find("dropped from the cup during lift"), std::string::npos) << it.explanation;
  EXPECT_NE(it.explanation.find(named), std::string::npos) << it.explanation;
  // The run's cup stays the run's; the item's is in its JSON.
  EXPECT_NEAR(r.cup_diameter, o.suction.cup_diameter, 1e-15);
  EXPECT_NEAR(r.holding_force, o.suction.holding_force(), 1e-9);
  const nlohmann::json j = execution_to_json(r, o, {});
  EXPECT_NEAR(j.at("items").at(0).at("cup_m").get<double>(), small, 1e-15);
  EXPECT_NEAR(j.at("cup_diameter_m").get<double>(), o.suction.cup_diameter, 1e-15);

  tr.cup_diameter = 0.200;
  o.pick_retries = 0;  // without the noise a second try fails the same way
  const ExecutionResult wide = execute(order, plan, cell, {tr}, o);
  EXPECT_NEAR(wide.items[0].cup_diameter, tr.cup_diameter, 1e-15);
  EXPECT_FALSE(wide.items[0].picked);
  EXPECT_EQ(wide.not_picked, 1);
  char overhang[96];
  std::snprintf(overhang, sizeof overhang, "the 200 mm cup overhangs the face edge by %.1f mm",
                1000 * (0.5 * tr.cup_diameter - 0.5 * order.items[0].size.y()));
  EXPECT_NE(wide.items[0].explanation.find("did not seal"), std::string::npos) << wide.items[0].explanation;
  EXPECT_NE(wide.items[0].explanation.find(overhang), std::string::npos) << wide.items[0].explanation;

  tr.cup_diameter = -0.01;
  try {
    execute(order, plan, cell, {tr}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cup_diameter"), std::string::npos) << e.what();
  }
}

TEST(Execute, APickTheCupDoesNotSealOnIsMeasuredAgainAndTriedAgain) {
  const auto [cell, order, plan, m] = one_item_run();
  ExecuteOptions o = quick_options();
  o.noise.enabled = true;
  o.noise.pick_position = o.noise.pick_yaw = o.noise.size = o.noise.joint_offset = o.noise.gain_scale = 0.0;
  // A 78 mm cup on the 100 x 80 mm face, 1 mm from its edges along y (the study's 40 mm cup on
  // 42 mm faces): a camera error of 1 mm sigma makes it overhang about one time in three.
  o.suction.cup_diameter = 0.078;
  o.perception.position = 0.001;
  o.perception.yaw = 0.0;
  int failed_first = 0;
  bool recovered = false;
  for (std::uint64_t seed = 1; seed <= 40 && !recovered; ++seed) {
    o.noise.seed = seed;
    o.pick_retries = 0;
    const ExecutionResult once = execute(order, plan, cell, {m.tr}, o);
    if (once.items[0].picked) continue;
    ++failed_first;
    EXPECT_NE(once.items[0].explanation.find("did not seal"), std::string::npos) << once.items[0].explanation;
    o.pick_retries = 1;
    const ExecutionResult twice = execute(order, plan, cell, {m.tr}, o);
    const ItemExecution& e = twice.items[0];
    EXPECT_EQ(e.pick_retries, 1) << "seed " << seed;  // the first try is the same
    for (const ContactEvent& c : twice.contacts)
      ADD_FAILURE() << "seed " << seed << ": " << c.subject << " touched " << c.other << " in " << c.phase;
    if (!e.picked) continue;  // the second look was off too
    recovered = true;
    EXPECT_TRUE(e.placed_ok) << "seed " << seed << ": " << e.explanation;
    EXPECT_TRUE(e.explanation.empty()) << e.explanation;
    EXPECT_EQ(twice.not_picked, 0);
    EXPECT_GT(twice.robot_time, once.robot_time + 1.0);
  }
  EXPECT_GT(failed_first, 0) << "a seed whose first look makes the cup miss expected";
  EXPECT_TRUE(recovered) << "a seed whose second look is good expected";
}

TEST(Execute, PickRetriesOutsideTheirRangeAreRejectedByName) {
  ExecuteOptions o;
  o.pick_retries = -1;
  try {
    o.validate();
    ADD_FAILURE() << "pick_retries = -1 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pick_retries"), std::string::npos) << e.what();
  }
  o.pick_retries = 11;
  EXPECT_THROW(o.validate(), Error);
  o.pick_retries = 3;
  EXPECT_NO_THROW(o.validate());
}

TEST(Execute, ObstacleInTheWayIsReportedWithPhaseAndForce) {
  ExecutionCell cell = test_cell();
  const Order order = one_item_order(0.3);
  const Plan plan = one_item_plan();
  Kinematics k;
  const Motion m = pick_and_place(k, cell, order, plan);
  // A post where the held item passes halfway through the transfer.
  double t_mid = 0;
  for (const auto& [name, end] : m.tr.phases) {
    if (name == "lift") t_mid = end;
    if (name == "transfer") t_mid = 0.5 * (t_mid + end);
  }
  std::size_t s = 0;
  while (m.tr.t[s] < t_mid) ++s;
  const Vec3 tcp = robot::forward_kinematics(k.model, k.data, m.tr.q[s]).translation();
  cell.obstacles.push_back({"test post", at(tcp.x(), tcp.y(), tcp.z() - 0.06 - 0.15), Vec3(0.04, 0.04, 0.32)});
  const ExecutionResult r = execute(order, plan, cell, {m.tr}, quick_options());
  ASSERT_GE(r.collisions, 1);
  bool found = false;
  for (const ContactEvent& e : r.contacts)
    if (e.subject == "item 1 (test box)" && e.other == "the test post" && e.phase == "transfer") {
      found = true;
      EXPECT_GT(e.peak_force, 0.2);
    }
  EXPECT_TRUE(found);
  EXPECT_FALSE(r.success);
  bool worded = false;
  for (const std::string& f : r.failures)
    worded = worded || f.find("item 1 (test box) touched the test post during transfer at t = ") == 0;
  EXPECT_TRUE(worded);
}

TEST(Execute, NoiseIsSeededAndMonteCarloCountsPerItem) {
  const auto [cell, order, plan, m] = one_item_run();
  ExecuteOptions o = quick_options();
  o.noise.enabled = true;
  o.noise.seed = 5;
  const ExecutionResult a = execute(order, plan, cell, {m.tr}, o);
  const ExecutionResult b = execute(order, plan, cell, {m.tr}, o);
  EXPECT_EQ(a.items[0].position_error, b.items[0].position_error);
  o.noise.seed = 6;
  const ExecutionResult c = execute(order, plan, cell, {m.tr}, o);
  EXPECT_NE(a.items[0].position_error, c.items[0].position_error);
  // Large pick noise without the camera (picked at the nominal pose): some runs miss the
  // face or land off target.
  o.noise.pick_position = 0.02;
  o.perception.enabled = false;
  const MonteCarloResult mc = monte_carlo(order, plan, cell, {m.tr}, o, 3);
  EXPECT_EQ(mc.runs, 3);
  ASSERT_EQ(mc.item_success_rate.size(), 1U);
  EXPECT_LT(mc.item_success_rate[0], 1.0);
  EXPECT_DOUBLE_EQ(mc.placed_ok_share, mc.item_success_rate[0]);
  EXPECT_FALSE(mc.failures.empty());
}

TEST(PickCorrection, RampRisesHoldsAndFallsSmoothly) {
  const CorrectionRamp r{1.0, 2.0, 3.0, 5.0};
  EXPECT_EQ(r.at(0.5), 0.0);
  EXPECT_EQ(r.at(1.0), 0.0);
  EXPECT_NEAR(r.at(1.5), 0.5, 1e-12);
  EXPECT_EQ(r.at(2.0), 1.0);
  EXPECT_EQ(r.at(2.7), 1.0);
  EXPECT_NEAR(r.at(4.0), 0.5, 1e-12);
  EXPECT_EQ(r.at(5.0), 0.0);
  EXPECT_EQ(r.at(6.0), 0.0);
  // Zero slope at the ends of the ramps.
  EXPECT_LT(r.at(1.001), 1e-7);
  EXPECT_GT(r.at(1.999), 1.0 - 1e-7);
  EXPECT_LT(r.at(4.999), 1e-7);
  double last = 0;
  for (double t = 1.0; t <= 2.0; t += 0.01) {
    EXPECT_GE(r.at(t), last - 1e-15);
    last = r.at(t);
  }
}

/// The tool pose and Jacobian on the robot module's own kinematics (independent of the
/// executor's MuJoCo model), for checking the pick correction.
ToolKinematicsFn robot_module_kinematics(Kinematics& k) {
  return [&k](const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
    X = robot::forward_kinematics(k.model, k.data, q);
    robot::compute_jacobian(k.model, k.data);
    J = k.data.J;
  };
}

TEST(PickCorrection, ToolPosesAreTheCorrectedOnesOnTheArmsKinematics) {
  // The correction is solved on the executor's kinematics; checked here on the robot
  // module's independent forward kinematics.
  const auto [cell, order, plan, m] = one_item_run();
  Kinematics k;
  const ToolKinematicsFn fk = robot_module_kinematics(k);
  // The item sat 3 mm, −2 mm and 1.5° off its nominal pose at the pick station.
  Pose3 X_item = cell.X_world_pick;
  X_item.translate(Vec3(0, 0, 0.03));
  Pose3 X_measured = cell.X_world_pick;
  X_measured.translate(Vec3(0.003, -0.002, 0.03));
  X_measured.rotate(Eigen::AngleAxisd(1.5 * std::numbers::pi / 180, Vec3::UnitZ()));
  std::size_t g = 0;
  while (m.tr.t[g] < m.tr.t_grasp - 1e-9) ++g;
  Pose3 X_grasp;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  fk(m.tr.q[g], X_grasp, J);
  const Pose3 C = pick_correction(X_grasp, X_item, X_measured);
  // At the grasp, the corrected tool meets the item where it was measured, as the plan
  // meets it at the nominal pose.
  EXPECT_TRUE(((X_grasp * C).inverse() * X_measured).isApprox(X_grasp.inverse() * X_item, 1e-12));
  ASSERT_TRUE(pick_correction_ramp(m.tr).has_value());
  const CorrectionRamp ramp = *pick_correction_ramp(m.tr);
  ItemTrajectory no_phases = m.tr;
  no_phases.phases.clear();
  EXPECT_FALSE(pick_correction_ramp(no_phases).has_value());
  // Held through the grasp and the first quarter of the lift, out by the end of the lift.
  const double pick = m.tr.phases[1].second, lift = m.tr.phases[2].second;
  EXPECT_DOUBLE_EQ(ramp.out_start, pick + 0.25 * (lift - pick));
  EXPECT_EQ(ramp.out_end, lift);
  EXPECT_EQ(ramp.in_end, m.tr.phases[0].second);  // in during the (1.2 s) approach
  const CorrectedTrajectory c = correct_tool_path(m.tr, C, ramp, fk, k.model.lower(), k.model.upper());
  ASSERT_EQ(c.trajectory.t, m.tr.t);
  EXPECT_LT(c.max_position_residual, 1e-8);
  EXPECT_LT(c.max_angle_residual, 1e-8);
  EXPECT_GT(c.max_joint_change, 1e-3);
  EXPECT_LT(c.max_joint_change, 0.05);
  int held = 0, untouched = 0;
  double max_dqd = 0;
  for (std::size_t i = 0; i < m.tr.t.size(); ++i) {
    const double s = ramp.at(m.tr.t[i]);
    const Pose3 want = robot::forward_kinematics(k.model, k.data, m.tr.q[i]) * (s == 1.0 ? C : Pose3::Identity());
    const Pose3 got = robot::forward_kinematics(k.model, k.data, c.trajectory.q[i]);
    if (s == 1.0 || s == 0.0) {
      EXPECT_LT((got.translation() - want.translation()).norm(), 1e-8) << "sample " << i;
      EXPECT_LT(Eigen::AngleAxisd(got.linear() * want.linear().transpose()).angle(), 1e-8) << "sample " << i;
    }
    if (s == 1.0) ++held;
    if (s == 0.0 && m.tr.t[i] > ramp.out_end) {
      EXPECT_EQ(c.trajectory.q[i], m.tr.q[i]);  // the transfer, the descent and the retreat are the planned ones
      EXPECT_EQ(c.trajectory.qd[i], m.tr.qd[i]);
      ++untouched;
    }
    max_dqd = std::max(max_dqd, (c.trajectory.qd[i] - m.tr.qd[i]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(held, 50);  // the pick descent and a quarter of the lift
  EXPECT_GT(untouched, 250);  // the transfer (1.6 s), the descent and the retreat
  // A smooth, small correction [rad/s] (the joints move at up to ~1 rad/s): the 1.5° turned
  // back in 0.45 s of the lift peaks at 1.875 x 0.026 rad / 0.45 s = 0.11 rad/s.
  EXPECT_LT(max_dqd, 0.2);
}

// Why the correction is ramped out in the lift and not in the transfer: a transfer may pass
// through a singularity of the arm (here the wrist's: joint 6 through 0, the axes of joints 5
// and 7 in line; the study's order 65 passed the elbow's, joint 4 through 0, the arm stretched
// out), where the same small tool correction needs joint changes that vary fast along the
// path. Ramped out during such a transfer, a 3 mm, 0.5° correction puts rad/s into the joints
// (the study's item dropped at 66 m/s²); ramped out in the lift, the transfer is played as
// planned.
TEST(PickCorrection, ATransferThroughAWristSingularityIsPlayedAsPlanned) {
  const auto [cell, order, plan, m] = one_item_run();
  Kinematics k;
  const ToolKinematicsFn fk = robot_module_kinematics(k);
  // The trajectory up to the end of the lift, then a transfer that takes joint 6 from its
  // value through 0 to minus it, joint 7 turning with it.
  ItemTrajectory tr;
  std::size_t lifted = 0;
  while (m.tr.t[lifted] < m.tr.phases[2].second - 1e-9) ++lifted;
  tr.t.assign(m.tr.t.begin(), m.tr.t.begin() + static_cast<long>(lifted) + 1);
  tr.q.assign(m.tr.q.begin(), m.tr.q.begin() + static_cast<long>(lifted) + 1);
  tr.qd.assign(m.tr.qd.begin(), m.tr.qd.begin() + static_cast<long>(lifted) + 1);
  tr.phases.assign(m.tr.phases.begin(), m.tr.phases.begin() + 3);
  tr.t_grasp = m.tr.t_grasp;
  const VectorXd q_lifted = tr.q.back();
  ASSERT_GT(std::abs(q_lifted(5)), 0.3);
  VectorXd q_turned = q_lifted;
  q_turned(4) += std::numbers::pi;
  q_turned(5) = -q_lifted(5);
  q_turned(6) += std::numbers::pi;
  segment(tr, {q_lifted, q_turned}, 1.6, "transfer");
  segment(tr, {q_turned, q_turned}, 0.5, "descent");
  tr.t_release = tr.t.back();
  Pose3 X_grasp;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  std::size_t g = 0;
  while (tr.t[g] < tr.t_grasp - 1e-9) ++g;
  fk(tr.q[g], X_grasp, J);
  Pose3 X_item = cell.X_world_pick, X_measured = cell.X_world_pick;
  X_measured.translate(Vec3(0.003, -0.001, 0.0));
  X_measured.rotate(Eigen::AngleAxisd(0.5 * std::numbers::pi / 180, Vec3::UnitZ()));
  const Pose3 C = pick_correction(X_grasp, X_item, X_measured);
  const auto max_dqd = [&](const CorrectedTrajectory& c, double from, double to) {
    double v = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i)
      if (tr.t[i] >= from && tr.t[i] <= to) v = std::max(v, (c.trajectory.qd[i] - tr.qd[i]).cwiseAbs().maxCoeff());
    return v;
  };
  const double lift = tr.phases[2].second, transfer = tr.phases[3].second;
  ASSERT_TRUE(pick_correction_ramp(tr).has_value());
  const CorrectionRamp ramp = *pick_correction_ramp(tr);
  CorrectionRamp in_transfer = ramp;  // the ramp until 23 Dec 2026
  in_transfer.out_start = lift;
  in_transfer.out_end = transfer;
  const CorrectedTrajectory before = correct_tool_path(tr, C, in_transfer, fk, k.model.lower(), k.model.upper());
  const CorrectedTrajectory now = correct_tool_path(tr, C, ramp, fk, k.model.lower(), k.model.upper());
  EXPECT_GT(max_dqd(before, lift, transfer), 1.0);  // rad/s of correction in the transfer
  EXPECT_EQ(max_dqd(now, lift + 1e-9, transfer), 0.0);  // the transfer as planned
  EXPECT_LT(max_dqd(now, 0.0, lift), 0.1);              // a small, smooth correction before it
  EXPECT_LT(now.max_position_residual, 1e-8);
}

TEST(Execute, GraspAtTheMeasuredPosePutsTheItemOnPlan) {
  const auto [cell, order, plan, m] = one_item_run();
  ExecuteOptions o = quick_options();
  o.noise.enabled = true;
  o.noise.pick_position = 0.008;  // four times the default: far beyond a 1 mm clearance
  o.noise.pick_yaw = 0.035;
  o.noise.size = 0.0;
  o.noise.joint_offset = 0.0;
  o.noise.gain_scale = 0.0;
  o.noise.seed = 3;
  const ExecutionResult with_camera = execute(order, plan, cell, {m.tr}, o);
  o.perception.enabled = false;
  const ExecutionResult raw = execute(order, plan, cell, {m.tr}, o);
  const ItemExecution& a = with_camera.items[0];
  const ItemExecution& b = raw.items[0];
  // The same noise in both runs.
  EXPECT_EQ(a.pick_offset, b.pick_offset);
  ASSERT_GT(a.pick_offset, 0.003) << "seed with a large pick error expected";
  // Picked at the nominal pose, the item sits in the cup (and then in the box) as far off as
  // it sat at the pick station.
  EXPECT_FALSE(b.pick_corrected);
  EXPECT_NEAR(b.grasp_offset, b.pick_offset, 0.0005);
  EXPECT_GT(b.placed_position_error, 0.6 * b.pick_offset);
  // Grasped at the measured pose, only the camera's error (0.5 mm sigma) remains.
  EXPECT_TRUE(a.pick_corrected);
  EXPECT_EQ(with_camera.corrected_picks, 1);
  EXPECT_LT(a.correction_residual, 1e-6);
  EXPECT_LT(a.grasp_offset, 0.0015);
  EXPECT_NEAR(a.grasp_offset, a.measurement_error, 0.0005);
  EXPECT_LT(a.placed_position_error, 0.0015);
  EXPECT_TRUE(a.placed_ok) << a.explanation;
  EXPECT_EQ(with_camera.collisions, 0);
  // Without the noise nothing is measured or corrected.
  o.noise.enabled = false;
  o.perception.enabled = true;
  const ExecutionResult plain = execute(order, plan, cell, {m.tr}, o);
  EXPECT_FALSE(plain.items[0].pick_corrected);
  EXPECT_LT(plain.items[0].grasp_offset, 0.0003);
}

// The re-timing of the held segments (held_retiming.hpp): a 4 kg item (39.2 N of the 75.4 N
// holding force) grasped at its measured pose, over 1 mm off its centre (the camera's error),
// carried by a motion timed too hard for it (the lift in 0.25 s, 14 m/s² up). With that timing
// it drops in the lift; measured again with the motion planner's load model, the segments over
// 0.85 × the holding force are slowed down to it and the item holds and is placed.
TEST(Execute, ItemGraspedOffCentreDropsWithThePlannedTimingAndHoldsReTimed) {
  const ExecutionCell cell = test_cell();
  const Order order = one_item_order(4.0);
  const Plan plan = one_item_plan();
  Kinematics k;
  const Motion hard = pick_and_place(k, cell, order, plan, 0.25);
  ExecuteOptions o = quick_options();
  o.noise.enabled = true;
  o.noise.pick_position = 0.0;  // the item at its nominal pose; only the camera errs
  o.noise.pick_yaw = 0.0;
  o.noise.size = 0.0;
  o.noise.joint_offset = 0.0;
  o.noise.gain_scale = 0.0;
  o.perception.position = 0.001;
  o.noise.seed = 2;
  o.perception.retime_held = false;
  const ExecutionResult planned = execute(order, plan, cell, {hard.tr}, o);
  const ItemExecution& a = planned.items[0];
  ASSERT_TRUE(a.pick_corrected);
  ASSERT_GT(a.grasp_offset, 0.001) << "a seed whose grasp is off centre expected";
  EXPECT_TRUE(a.dropped);
  EXPECT_EQ(a.drop_phase, "lift");
  // Measured only: the lift over the limit, not slowed down.
  ASSERT_FALSE(a.held_timing.empty());
  EXPECT_EQ(a.held_timing[0].phase, "lift");
  EXPECT_GT(a.held_timing[0].load, 0.85);
  EXPECT_EQ(a.held_timing[0].time_scale, 1.0);
  EXPECT_GT(a.held_timing[0].simulated_load, 1.0);
  o.perception.retime_held = true;
  const ExecutionResult retimed = execute(order, plan, cell, {hard.tr}, o);
  const ItemExecution& b = retimed.items[0];
  EXPECT_EQ(b.grasp_offset, a.grasp_offset);  // the same grasp
  EXPECT_FALSE(b.dropped) << b.explanation;
  EXPECT_TRUE(b.placed_ok) << b.explanation;
  ASSERT_EQ(b.held_timing.size(), 3U);  // lift, transfer, descent
  EXPECT_GT(b.held_timing[0].time_scale, 1.0);
  EXPECT_LT(b.held_timing[0].time_scale, 4.0);
  for (const HeldSegmentTiming& h : b.held_timing) {
    EXPECT_LE(h.retimed_load, 0.85) << h.phase;
    EXPECT_LT(h.simulated_load, 1.0) << h.phase;
  }
  EXPECT_GT(retimed.robot_time, planned.robot_time);
  // Without the noise the planned trajectory is played as it is.
  o.noise.enabled = false;
  const ExecutionResult plain = execute(order, plan, cell, {hard.tr}, o);
  EXPECT_TRUE(plain.items[0].dropped);
  EXPECT_TRUE(plain.items[0].held_timing.empty());
}

TEST(Execute, BadInputThrowsNamingTheField) {
  const ExecutionCell cell = test_cell();
  const Order order = one_item_order(0.3);
  const Plan plan = one_item_plan();
  ExecuteOptions o;
  o.suction.vacuum = -1;
  try {
    execute(order, plan, cell, {}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("suction.vacuum"), std::string::npos) << e.what();
  }
  ItemTrajectory bad;
  bad.item = 0;
  bad.t = {0.0, 1.0};
  bad.q = {VectorXd::Zero(6), VectorXd::Zero(6)};
  bad.qd = bad.q;
  bad.t_grasp = 0.3, bad.t_release = 0.6;
  EXPECT_THROW(execute(order, plan, cell, {bad}, ExecuteOptions{}), Error);
  ExecutionCell missing = cell;
  missing.robot_urdf = "/no/such.urdf";
  EXPECT_THROW(execute(order, plan, missing, {}, ExecuteOptions{}), Error);
}

TEST(Execute, MarkPhasesFindsTheKeyConfigurations) {
  // A 1-joint trajectory 0 -> 1 (pre-pick) -> 0.5 (pick) -> 1 -> 2 (pre-place) -> 1.5 (place) -> 2.
  ItemTrajectory tr;
  tr.item = 0;
  const std::vector<double> knots{0, 1, 0.5, 1, 2, 1.5, 2};
  for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    for (int i = (k == 0 ? 0 : 1); i <= 10; ++i) {
      tr.t.push_back(static_cast<double>(k) + 0.1 * i);
      tr.q.push_back(VectorXd::Constant(1, knots[k] + (knots[k + 1] - knots[k]) * 0.1 * i));
      tr.qd.push_back(VectorXd::Zero(1));
    }
  mark_phases(tr, {VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 0.5), VectorXd::Constant(1, 2.0),
                   VectorXd::Constant(1, 1.5)});
  ASSERT_EQ(tr.phases.size(), 6U);
  EXPECT_NEAR(tr.phases[0].second, 1.0, 1e-9);  // approach ends at the pre-pick
  EXPECT_NEAR(tr.t_grasp, 2.0, 1e-9);
  EXPECT_NEAR(tr.phases[2].second, 3.0, 1e-9);  // lift back to the pre-pick
  EXPECT_NEAR(tr.t_release, 5.0, 1e-9);
  EXPECT_EQ(tr.phases[5].first, "retreat");
  EXPECT_THROW(mark_phases(tr, {VectorXd::Constant(1, 9.0), VectorXd::Constant(1, 0.5), VectorXd::Constant(1, 2.0),
                                VectorXd::Constant(1, 1.5)}),
               Error);
}

TEST(ExecuteIo, ReadsTrajectoriesAndCells) {
  Order order = one_item_order(0.3);
  const std::string traj = R"({"format": "robopack.trajectory/1", "items": [
    {"id": "box", "index": 0, "success": true,
     "waypoints": [{"name": "start", "q": [0]}, {"name": "pre-pick", "q": [1]}, {"name": "pick", "q": [0.5]},
                   {"name": "pre-place", "q": [2]}, {"name": "place", "q": [1.5]}, {"name": "retreat", "q": [2]}],
     "trajectory": {"t": [0, 1, 2, 3, 4, 5, 6], "q": [[0], [1], [0.5], [1], [2], [1.5], [2]],
                    "qd": [[0], [0], [0], [0], [0], [0], [0]]}},
    {"id": "box", "index": 0, "success": false}]})";
  const auto trs = parse_trajectories(traj, order);
  ASSERT_EQ(trs.size(), 1U);
  // A repeated sample (same time and configuration) is kept once; a real step back in time is an error.
  std::string twice = traj;
  twice.replace(twice.find("[0, 1, 2, 3,"), 12, "[0, 1, 2, 2, 3,");
  twice.replace(twice.find("[[0], [1], [0.5], [1],"), 22, "[[0], [1], [0.5], [0.5], [1],");
  twice.replace(twice.find("[[0], [0], [0], [0],"), 20, "[[0], [0], [0], [0], [0],");
  const auto once = parse_trajectories(twice, order);
  ASSERT_EQ(once.size(), 1U);
  EXPECT_EQ(once[0].t.size(), 7U);
  EXPECT_NEAR(trs[0].t_grasp, 2.0, 1e-9);
  EXPECT_NEAR(trs[0].t_release, 5.0, 1e-9);
  try {
    parse_trajectories(R"({"format": "robopack.trajectory/1", "items": [{"id": "other", "index": 0, "success": true}]})",
                       order, "t.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: items[0].id"), std::string::npos) << e.what();
  }
  const ExecutionCell c = parse_execution_cell(R"({"format": "robopack.cell/1", "units": "m", "angle_units": "deg",
    "robot": {"urdf": "arm.urdf", "tool_urdf": "/abs/tool.urdf", "base": {"xyz": [0, 0, 0]}},
    "container": {"xyz": [0.4, -0.1, -0.2], "rpy_deg": [0, 0, 90]}, "pick_station": {"xyz": [0, 0.5, -0.1]},
    "obstacles": [{"name": "table", "xyz": [0, 0, -0.5], "size": [1, 1, 0.1]}]})",
                                               "/cells");
  EXPECT_EQ(c.robot_urdf, std::filesystem::path("/cells/arm.urdf"));
  EXPECT_EQ(c.tool_urdf, std::filesystem::path("/abs/tool.urdf"));
  EXPECT_NEAR(c.X_world_container.linear()(1, 0), 1.0, 1e-12);  // x axis turned onto y
  ASSERT_EQ(c.obstacles.size(), 1U);
  EXPECT_EQ(c.obstacles[0].name, "table");
  EXPECT_THROW(parse_execution_cell(R"({"format": "robopack.cell/1", "robot": {}})", "/"), Error);
}

// The cup an item's motion was planned with ("cup_m", optional): read, and a bad one refused
// naming the file, the item's JSON path and the problem.
TEST(ExecuteIo, ReadsEachItemsCupAndRefusesABadOne) {
  const Order order = one_item_order(0.3);
  const auto file = [](const std::string& cup) {
    return std::string(R"({"format": "robopack.trajectory/1", "items": [
      {"id": "box", "index": 0, "success": false},
      {"id": "box", "index": 0, "success": true)") +
           (cup.empty() ? "" : ", \"cup_m\": " + cup) + R"(,
       "waypoints": [{"name": "pre-pick", "q": [1]}, {"name": "pick", "q": [0.5]},
                     {"name": "pre-place", "q": [2]}, {"name": "place", "q": [1.5]}, {"name": "retreat", "q": [2]}],
       "trajectory": {"t": [0, 1, 2, 3, 4, 5], "q": [[1], [0.5], [1], [2], [1.5], [2]],
                      "qd": [[0], [0], [0], [0], [0], [0]]}}]})";
  };
  const auto cup_of = [&](const std::string& cup) {
    const std::vector<ItemTrajectory> trs = parse_trajectories(file(cup), order, "t.json");
    return trs.size() == 1 ? trs[0].cup_diameter : -1.0;
  };
  EXPECT_EQ(cup_of(""), 0.0);  // older files: the executor's cup
  EXPECT_EQ(cup_of("0.02"), 0.02);
  EXPECT_EQ(cup_of("1"), 1.0);
  for (const std::string bad : {"0", "-0.02", "\"0.02\"", "1.01", "null", "[0.02]"}) {
    try {
      cup_of(bad);
      ADD_FAILURE() << "cup_m " << bad << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("t.json: items[1].cup_m: must be"), std::string::npos) << e.what();
    }
  }
}

// A uniform box turned 180° about its vertical axis fills the same space, so it counts as
// placed as planned; every other rotation keeps its angle.
TEST(CuboidOrientationError, OnlyTheHalfTurnAboutTheVerticalIsASymmetry) {
  using Eigen::AngleAxisd;
  using Eigen::Quaterniond;
  using Eigen::Vector3d;
  const double pi = std::numbers::pi;
  const auto err = [](const AngleAxisd& r) { return cuboid_orientation_error(Quaterniond(r)); };
  EXPECT_NEAR(cuboid_orientation_error(Quaterniond::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(err(AngleAxisd(pi, Vector3d::UnitZ())), 0.0, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(-pi, Vector3d::UnitZ())), 0.0, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi + 0.02, Vector3d::UnitZ())), 0.02, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(0.03, Vector3d::UnitZ())), 0.03, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi / 2, Vector3d::UnitZ())), pi / 2, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi, Vector3d::UnitX())), pi, 1e-9);   // upside down
  EXPECT_NEAR(err(AngleAxisd(0.05, Vector3d::UnitY())), 0.05, 1e-9);  // a tilt stays a tilt
  // Half turn about z, then a small tilt: only the tilt is left.
  const Quaterniond q = Quaterniond(AngleAxisd(pi, Vector3d::UnitZ())) * Quaterniond(AngleAxisd(0.04, Vector3d::UnitX()));
  EXPECT_NEAR(cuboid_orientation_error(q), 0.04, 1e-9);
}

// An item with a square footprint turned by a quarter turn about z fills the same space: the
// motion planner picks such items up turned by its symmetry turns (order 16 item 2 of the
// 100-order study at c75c6bc, a glass jar 88 x 88 mm, was reported "90.0° from its planned
// pose" though placed 0.0 mm off). Other footprints keep the quarter turn's angle.
TEST(CuboidOrientationError, AQuarterTurnIsASymmetryOfASquareFootprint) {
  using Eigen::AngleAxisd;
  using Eigen::Quaterniond;
  using Eigen::Vector3d;
  const double pi = std::numbers::pi;
  const Vector3d square(0.088, 0.088, 0.106), oblong(0.10, 0.08, 0.106);
  const auto err = [](const AngleAxisd& r, const Vector3d& size) { return cuboid_orientation_error(Quaterniond(r), size); };
  EXPECT_NEAR(err(AngleAxisd(pi / 2, Vector3d::UnitZ()), square), 0.0, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(-pi / 2, Vector3d::UnitZ()), square), 0.0, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi / 2 + 0.02, Vector3d::UnitZ()), square), 0.02, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi / 4, Vector3d::UnitZ()), square), pi / 4, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi / 2, Vector3d::UnitZ()), oblong), pi / 2, 1e-9);
  EXPECT_NEAR(err(AngleAxisd(pi / 2, Vector3d::UnitX()), square), pi / 2, 1e-9);  // on its side stays off
  EXPECT_NEAR(err(AngleAxisd(pi, Vector3d::UnitZ()), oblong), 0.0, 1e-9);
}

}  // namespace
}  // namespace robopack::sim

namespace robopack::sim {
namespace {

TEST(RobotMjcf, ToolJointsTurnTheCupAsTheKinematicsModel) {
  // The cup-direction joint is a fixed MJCF body listed in tool_joints; turning the body as the
  // executor does (pose at 0 times the rotation about the axis) puts the tcp where robopack::robot
  // puts it with the tool's joint there.
  const RobotMjcf r = robot_mjcf(slurp(kArm), slurp(kTool), Pose3::Identity());
  ASSERT_EQ(r.tool_joints.size(), 2U);
  EXPECT_EQ(r.tool_joints[1].name, "cup_pitch_joint");
  EXPECT_EQ(r.tool_joints[1].body, "cup_link");
  EXPECT_NEAR(r.tool_joints[1].upper, std::numbers::pi / 2, 1e-8);
  const LoadedMjcf mjcf(r, "h3_tool_joint");
  ASSERT_NE(mjcf.model, nullptr) << mjcf.error;
  mjModel* m = mjcf.model;
  mjData* d = mjcf.data;
  const VectorXd q_tool = Eigen::Vector2d(0.0, std::numbers::pi / 2);
  for (std::size_t k = 0; k < r.tool_joints.size(); ++k) {
    const ToolJoint& tj = r.tool_joints[k];
    const Eigen::Quaterniond rq(tj.X_parent_joint.linear() *
                                Eigen::AngleAxisd(q_tool(static_cast<Eigen::Index>(k)), tj.axis).toRotationMatrix());
    const int b = mj_name2id(m, mjOBJ_BODY, tj.body.c_str());
    ASSERT_GE(b, 0);
    m->body_quat[4 * b] = rq.w(), m->body_quat[4 * b + 1] = rq.x(), m->body_quat[4 * b + 2] = rq.y(),
                    m->body_quat[4 * b + 3] = rq.z();
  }
  const robot::Model tool = robot::load_urdf(kTool);
  const robot::Model side = robot::attach_tool(robot::load_urdf(kArm), tool, q_tool);
  robot::Data data = robot::make_data(side);
  const int tcp = mj_name2id(m, mjOBJ_BODY, "tcp");
  const VectorXd q = (VectorXd(7) << 0.3, -0.5, 0.2, 1.1, -0.4, 0.7, 0.1).finished();
  for (int j = 0; j < 7; ++j) d->qpos[m->jnt_qposadr[j]] = q(j);
  mj_forward(m, d);
  const Pose3 X = robot::forward_kinematics(side, data, q);
  expect_body_pose(d, tcp, X);
}

/// One 80 x 80 x 150 mm item of 0.3 kg, not graspable from above, planned at (0.16, y) on the
/// floor of a 320 x 270 x 360 mm box, with the motion planner's (side-grasp) motion for it in
/// the default cell (motion seed 5), through the trajectory file's format.
struct SideGraspCase {
  Order order;
  Plan plan;
  motion::MotionResult motion;
  std::vector<ItemTrajectory> trajectories;
};

SideGraspCase side_grasp_case(const std::string& name, double y) {
  const motion::RobotCell cell = motion::load_robot_cell(io::read_cell_file(io::default_cell_path()));
  SideGraspCase c;
  c.order.name = name;
  c.order.container.size = Vec3(0.32, 0.27, 0.36);
  Item it;
  it.id = "tall";
  it.name = "tall box";
  it.size = Vec3(0.08, 0.08, 0.15);
  it.mass = 0.3;
  it.graspable_from_top = false;
  c.order.items.push_back(it);
  Placement pl;
  pl.packed = true;
  pl.position = Vec3(0.16, y, 0.075);
  c.plan.placements.push_back(pl);
  c.plan.sequence = {0};
  motion::MotionOptions mo;
  mo.seed = 5;
  c.motion = motion::plan_motions(cell, c.order, c.plan, mo);
  if (c.motion.items.size() == 1 && c.motion.items[0].status == motion::MotionStatus::Success)
    c.trajectories = parse_trajectories(io::motion_to_json(c.order, cell, c.motion).dump(), c.order);
  return c;
}

// A side grasp end to end: the motion planner's motion for an item not graspable from above
// (the default cell, the cup pitched sideways at the foot of the vertical tube), through the
// trajectory file's format, executed: picked by a vertical face, carried upright, placed on plan.
TEST(Execute, SideGraspPlacesAnItemNotGraspableFromAbove) {
  const SideGraspCase c = side_grasp_case("side", 0.135);
  const Order& order = c.order;
  const Plan& plan = c.plan;
  ASSERT_EQ(c.motion.items.size(), 1U);
  ASSERT_EQ(c.motion.items[0].status, motion::MotionStatus::Success) << c.motion.items[0].message;
  const std::vector<ItemTrajectory>& trs = c.trajectories;
  ASSERT_EQ(trs.size(), 1U);
  ASSERT_EQ(trs[0].tool_q.size(), 2);
  EXPECT_NEAR(trs[0].tool_q(1), std::numbers::pi / 2, 1e-6);
  EXPECT_GT(trs[0].tool_turn, 0.0);
  ExecuteOptions o = quick_options();
  o.suction.cup_diameter = 0.0;  // the tool's cup
  const ExecutionResult r = execute(order, plan, read_execution_cell(default_execution_cell_path()), trs, o);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemExecution& ex = r.items[0];
  std::string all;
  for (const std::string& f : r.failures) all += f + "\n";
  EXPECT_TRUE(ex.picked) << ex.explanation;
  EXPECT_FALSE(ex.dropped) << ex.explanation;
  EXPECT_TRUE(ex.placed_ok) << ex.explanation << "\n" << all;
  EXPECT_LT(ex.placed_position_error, 0.005);
  EXPECT_LT(ex.max_cup_tilt, 0.05);  // from the horizontal cup axis at the grasp
  EXPECT_EQ(r.collisions, 0) << all;
}

// A side-grasped item flush with a wall (the plan's 1 mm) that is 3 mm wider than planned
// (size noise): its bottom edge meets the wall's top edge on the way down, on the far side of
// the cup, which peels a cup on a vertical face. The guarded descent acts on side grasps too:
// it stops, moves away from the wall and places it; unguarded it is dropped or not placed.
TEST(Execute, SideGraspedItemWiderThanPlannedIsMovedOffTheWallByTheGuard) {
  const SideGraspCase c = side_grasp_case("side-wall", 0.041);  // 1 mm from the wall at y = 0
  const Order& order = c.order;
  const Plan& plan = c.plan;
  ASSERT_EQ(c.motion.items.size(), 1U);
  ASSERT_EQ(c.motion.items[0].status, motion::MotionStatus::Success) << c.motion.items[0].message;
  ASSERT_EQ(c.motion.items[0].grasp_face, "+y");  // the face opposite the wall, its column free
  const std::vector<ItemTrajectory>& trs = c.trajectories;
  ASSERT_EQ(trs.size(), 1U);
  Order wider = order;  // the real item: 3 mm wider along y, so 2 mm into the wall at its plan
  wider.items[0].size.y() += 0.003;
  ExecuteOptions o = quick_options();
  o.suction.cup_diameter = 0.0;
  const ExecutionResult r = execute(wider, plan, read_execution_cell(default_execution_cell_path()), trs, o);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemExecution& ex = r.items[0];
  EXPECT_TRUE(ex.picked) << ex.explanation;
  EXPECT_FALSE(ex.dropped) << ex.explanation;
  ASSERT_FALSE(ex.descent_corrections.empty()) << ex.explanation;
  EXPECT_EQ(ex.descent_corrections[0].kind, DescentCorrection::Kind::Touch);
  EXPECT_GT(ex.descent_corrections[0].move.y(), 0.0);  // away from the wall
  EXPECT_NE(ex.descent_corrections[0].other.find("wall"), std::string::npos) << ex.descent_corrections[0].other;
  EXPECT_TRUE(ex.placed_ok) << ex.explanation << " / " << ex.descent_report;
  EXPECT_LT(ex.peak_suction_load, 1.0);
  EXPECT_TRUE(r.simulation_ok);
  o.guard.enabled = false;
  const ExecutionResult plain = execute(wider, plan, read_execution_cell(default_execution_cell_path()), trs, o);
  EXPECT_TRUE(plain.items[0].dropped || !plain.items[0].placed_ok) << plain.items[0].explanation;
  EXPECT_GT(plain.items[0].peak_suction_load, ex.peak_suction_load);
}

// The camera measures the item's size too (the noise on, here only the size noise, σ 3 mm, seed
// 3: the item comes out about 2.3 mm wider along y, measured exactly): the side-grasped item of the
// test above, planned 1 mm from the wall at y = 0 and held by its +y face, extends that much
// more towards the wall. Its place target is moved off the wall by that much less 0.5 mm (the
// default margin: half the planned 1 mm kept), so it goes down without touching; without the
// place correction it meets the wall's top edge and the guard has to move it.
TEST(Execute, MeasuredSizeMovesThePlaceTargetOffTheWall) {
  const SideGraspCase c = side_grasp_case("side-wall", 0.041);
  ASSERT_EQ(c.trajectories.size(), 1U);
  ASSERT_EQ(c.motion.items[0].grasp_face, "+y");
  ExecuteOptions o = quick_options();
  o.suction.cup_diameter = 0.0;
  o.noise.enabled = true;
  o.noise.pick_position = o.noise.pick_yaw = o.noise.joint_offset = o.noise.gain_scale = 0.0;
  o.noise.size = 0.003;
  o.perception.position = o.perception.yaw = o.perception.size = 0.0;
  o.perception.place_correction = true;  // off by default
  o.noise.seed = 3;
  const ExecutionCell cell = read_execution_cell(default_execution_cell_path());
  const ExecutionResult r = execute(c.order, c.plan, cell, c.trajectories, o);
  ASSERT_EQ(r.items.size(), 1U);
  const ItemExecution& ex = r.items[0];
  EXPECT_EQ(ex.place_shift.x(), 0.0);
  EXPECT_GT(ex.place_shift.y(), 0.0015);  // off the wall by the growth less half the planned 1 mm
  EXPECT_LT(ex.place_shift.y(), 0.002);
  EXPECT_EQ(r.place_corrections, 1);
  EXPECT_TRUE(ex.descent_corrections.empty()) << ex.descent_report;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(ex.placed_ok) << ex.explanation;
  o.perception.place_correction = false;
  const ExecutionResult plain = execute(c.order, c.plan, cell, c.trajectories, o);
  EXPECT_EQ(plain.items[0].place_shift.y(), 0.0);
  ASSERT_FALSE(plain.items[0].descent_corrections.empty());
  EXPECT_NE(plain.items[0].descent_corrections[0].other.find("wall"), std::string::npos)
      << plain.items[0].descent_corrections[0].other;
}

}  // namespace
}  // namespace robopack::sim

