// The guarded, force-limited descent (issue 7): its logic on a Cartesian toy arm with
// scripted forces, and a MuJoCo scene where the item's planned descent ends 2 mm into its
// neighbour, so that it lands on the neighbour's top edge.
#include "robopack/sim/execute.hpp"
#include "robopack/sim/guarded_descent.hpp"

#include "execute_support.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/model.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace robopack::sim {
namespace {

using Eigen::VectorXd;
using namespace test_support;
using test_support::at;  // beside this file's at() of a trajectory

// ---------------------------------------------------------------------------------------
// The logic on a toy arm: three prismatic joints along world x, y, z (q = tool position).

void toy_kinematics(const VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  X = Pose3::Identity();
  X.translation() = q.head<3>();
  J = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, 3);
  J.topRows<3>().setIdentity();
}

/// Transfer at z = 0.3 for 1 s, descent to z = 0 over 2 s (linear, rest at both ends by a
/// quintic), retreat back up over 1 s.
ItemTrajectory toy_trajectory() {
  ItemTrajectory tr;
  tr.item = 0;
  const auto add = [&](double t, double z, double vz) {
    tr.t.push_back(t);
    tr.q.push_back(Eigen::Vector3d(0, 0, z));
    tr.qd.push_back(Eigen::Vector3d(0, 0, vz));
  };
  for (int i = 0; i <= 100; ++i) add(0.01 * i, 0.3, 0.0);
  const auto quintic = [](double u, double& s, double& ds) {
    s = u * u * u * (10 - 15 * u + 6 * u * u);
    ds = 30 * u * u * (1 - u) * (1 - u);
  };
  for (int i = 1; i <= 200; ++i) {
    double s, ds;
    quintic(i / 200.0, s, ds);
    add(1.0 + 0.01 * i, 0.3 * (1 - s), -0.3 * ds / 2.0);
  }
  for (int i = 1; i <= 100; ++i) {
    double s, ds;
    quintic(i / 100.0, s, ds);
    add(3.0 + 0.01 * i, 0.3 * s, 0.3 * ds);
  }
  tr.phases = {{"transfer", 1.0}, {"descent", 3.0}, {"retreat", 4.0}};
  tr.t_grasp = 0.5;
  tr.t_release = 3.0;
  return tr;
}

/// The path's sample at time t (linear interpolation; enough for these checks).
void at(const ItemTrajectory& tr, double t, VectorXd& q, VectorXd& qd, VectorXd& qdd) {
  std::size_t k = 0;
  while (k + 2 < tr.t.size() && tr.t[k + 1] <= t) ++k;
  const double u = std::clamp((t - tr.t[k]) / (tr.t[k + 1] - tr.t[k]), 0.0, 1.0);
  q = tr.q[k] + u * (tr.q[k + 1] - tr.q[k]);
  qd = tr.qd[k] + u * (tr.qd[k + 1] - tr.qd[k]);
  qdd = (tr.qd[k + 1] - tr.qd[k]) / (tr.t[k + 1] - tr.t[k]);
}

/// Play the guard on the toy arm: the item (its bottom 5 mm under the tool) meets an edge at
/// z_edge when the tool is within `reach` of x = 0 along x (the contact's side is -x: force
/// from below, centre of pressure at x = -40 mm of the item's centre), or its support at
/// z_support anywhere. The contact is a spring of 5 N/mm (a box's compliance).
struct ToyRun {
  GuardedDescent guard;
  std::vector<VectorXd> q;  // the reference every period
  bool released = false;
  double release_tau = -1.0;
};

/// Plays `tr` through run.guard until it is finished, recording the reference. While the item
/// is held, contact(q, bottom, s) fills in the sensed contact (q the reference, `bottom` the
/// item's bottom height).
template <class Contact>
void play_with(ToyRun& run, const ItemTrajectory& tr, Contact&& contact) {
  VectorXd q, qd, qdd;
  for (int n = 0; n < 20000 && !run.guard.finished(0.2); ++n) {
    const double tau = run.guard.advance();
    at(tr, tau, q, qd, qdd);
    run.guard.modify(q, qd, qdd);
    run.q.push_back(q);
    DescentSense s;
    s.held = !run.released && tau < tr.t_release;
    s.item_centre = q.head<3>() - Eigen::Vector3d(0, 0, 0.03);
    s.half = Eigen::Vector2d(0.05, 0.04);
    s.bottom = -0.03;
    if (s.held) contact(q, q(2) - 0.005, s);
    if (run.guard.sense(s)) {
      run.released = true;
      run.release_tau = tau;
    }
  }
}

/// play_with() an edge at height z_edge under the item's -x side within `reach` of x = 0, and
/// (z_support > -0.5) a support under its whole footprint at z_support.
void play(ToyRun& run, const ItemTrajectory& tr, double z_edge, double reach, double z_support = -1.0) {
  play_with(run, tr, [&](const VectorXd& q, double bottom, DescentSense& s) {
    if (std::abs(q(0)) < reach && bottom < z_edge) {
      s.force = Eigen::Vector3d(0, 0, 5000.0 * (z_edge - bottom));
      s.moment = Eigen::Vector3d(0, s.force.z() * 0.04, 0);  // (-0.04, 0, -0.03) × F
      s.other = "the edge";
    }
    if (z_support > -0.5 && bottom < z_support) {
      s.force = Eigen::Vector3d(0, 0, 5000.0 * (z_support - bottom));
      s.other = "the support";
    }
  });
}

/// play_with() the item between two top edges at height z_edge, a wall's on its -x side and a
/// neighbour's on its +x side: free while the tool's x offset is in [lo, hi].
void play_between(ToyRun& run, const ItemTrajectory& tr, double z_edge, double lo, double hi) {
  play_with(run, tr, [&](const VectorXd& q, double bottom, DescentSense& s) {
    if (bottom < z_edge && (q(0) < lo || q(0) > hi)) {
      const double side = q(0) < lo ? -0.04 : 0.04;  // the edge's side of the footprint
      s.force = Eigen::Vector3d(0, 0, 5000.0 * (z_edge - bottom));
      s.moment = Eigen::Vector3d(0, -side * s.force.z(), 0);  // (side, 0, -0.03) x F
      s.other = side < 0 ? "the wall" : "the neighbour";
    }
  });
}

/// The lowest tool height the reference reached [m].
double lowest_z(const std::vector<VectorXd>& q) {
  double m = 1;
  for (const VectorXd& p : q) m = std::min(m, p(2));
  return m;
}

/// The largest change of the reference from one period to the next [m].
double max_jump(const std::vector<VectorXd>& q) {
  double m = 0;
  for (std::size_t k = 1; k < q.size(); ++k) m = std::max(m, (q[k] - q[k - 1]).norm());
  return m;
}

TEST(GuardedDescent, NoContactPlaysThePathUnchanged) {
  const ItemTrajectory tr = toy_trajectory();
  GuardedDescentOptions o;
  o.final_zone = 0.0;  // no approach zone: the path is played as planned
  ToyRun run{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  ASSERT_TRUE(run.guard.active());
  play(run, tr, -1.0, 0.0);
  EXPECT_TRUE(run.guard.corrections().empty());
  EXPECT_EQ(run.q.size(), static_cast<std::size_t>(std::ceil(4.2 / 0.002 - 1e-9)));
  EXPECT_NEAR(run.q.back()(2), 0.3, 1e-12);
  // With the approach zone of the last 8 mm: slower there, the same path.
  ToyRun slow{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(slow, tr, -1.0, 0.0);
  EXPECT_GT(slow.q.size(), run.q.size());
  EXPECT_TRUE(slow.guard.corrections().empty());
  for (const VectorXd& q : slow.q) EXPECT_NEAR(q(0), 0.0, 1e-12);
  EXPECT_NEAR(slow.q.back()(2), 0.3, 1e-12);
  GuardedDescentOptions off;
  off.enabled = false;
  EXPECT_FALSE(GuardedDescent(off, tr, toy_kinematics, 0.002).active());
}

// In an approach zone the path's rate follows the speed cap, which divides by the planned
// path's vertical speed: piecewise constant between samples. On a coarsely sampled descent
// (0.1 s) the tool's reference velocity must still change smoothly from one period to the
// next: a jump in the rate is a jump in the joint reference's velocity and a spike in its
// feed-forward acceleration (the nominal contacts of 6734872's study), also where the cap
// rises again out of the zone.
TEST(GuardedDescent, ReferenceVelocityInAnApproachZoneChangesSmoothly) {
  ItemTrajectory tr = toy_trajectory();
  ItemTrajectory coarse;
  coarse.item = tr.item;
  for (std::size_t k = 0; k < tr.t.size(); ++k)
    if (k % 10 == 0 || k + 1 == tr.t.size()) {
      coarse.t.push_back(tr.t[k]);
      coarse.q.push_back(tr.q[k]);
      coarse.qd.push_back(tr.qd[k]);
    }
  coarse.phases = tr.phases;
  coarse.t_grasp = tr.t_grasp;
  coarse.t_release = tr.t_release;
  const double dt = 0.002;
  ToyRun run{GuardedDescent({}, coarse, toy_kinematics, dt), {}, false, -1.0};
  run.guard.set_slow_zones({{0.05, 0.15}});  // tool heights above the release [m]
  VectorXd q, qd, qdd;
  double previous_v = 0.0, max_accel = 0.0, min_speed = 1.0;
  for (int n = 0; n < 20000 && !run.guard.finished(0.2); ++n) {
    const double tau = run.guard.advance();
    at(coarse, tau, q, qd, qdd);
    run.guard.modify(q, qd, qdd);
    const double v = qd(2);
    if (tau > 1.0 && tau < coarse.t_release) {
      max_accel = std::max(max_accel, std::abs(v - previous_v) / dt);
      if (q(2) > 0.06 && q(2) < 0.14) min_speed = std::min(min_speed, std::abs(v));
    }
    previous_v = v;
    DescentSense s;
    s.held = tau < coarse.t_release;
    run.guard.sense(s);
  }
  EXPECT_LT(min_speed, 0.05);  // the zone did slow the tool (planned: up to 0.225 m/s)
  // The planned descent accelerates at up to 0.43 m/s^2; braking into and out of the zone at
  // GuardedDescentOptions::braking (1 m/s^2).
  EXPECT_LT(max_accel, 2.0);
}

// Below a neighbour's or a wall's top the item slides down along its face (or just off it):
// with slide_speed set (0.1 m/s by default) the tool goes no faster there. MuJoCo's pyramidal
// cone pushes a sliding item off the face in proportion to its speed: the study's order 14
// dropped a 1.9 kg bottle kicked 44 N off a wall at 0.45 m/s. Above the top, and with nothing
// beside it, the planned speed.
TEST(GuardedDescent, BesideAFaceTheToolSlidesDownAtMostTheSlideSpeed) {
  const ItemTrajectory tr = toy_trajectory();
  const auto fastest = [&](double slide_speed, double low, double high) {
    GuardedDescentOptions o;
    o.slide_speed = slide_speed;
    ToyRun run{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
    run.guard.set_slow_zones({{0.15, 0.162}});  // a neighbour's top 0.15 m above the release
    play(run, tr, -1.0, 0.0);
    EXPECT_TRUE(run.guard.corrections().empty());
    EXPECT_NEAR(run.q.back()(2), 0.3, 1e-12);
    double v = 0;
    for (std::size_t k = 1; k < run.q.size(); ++k) {
      const double z = run.q[k](2);
      if (z > low && z < high && z < run.q[k - 1](2)) v = std::max(v, (run.q[k - 1](2) - z) / 0.002);
    }
    return v;
  };
  EXPECT_LT(fastest(0.1, 0.01, 0.14), 0.1 + 1e-6);  // below the top: at most the slide speed
  EXPECT_GT(fastest(0.1, 0.17, 0.3), 0.2);          // above it the planned speed (up to 0.225 m/s)
  EXPECT_GT(fastest(0.0, 0.01, 0.14), 0.15);        // off: the path's
  EXPECT_DOUBLE_EQ(GuardedDescentOptions{}.slide_speed, 0.1);
}

TEST(GuardedDescent, EdgeContactStopsMovesAwayAndGoesOn) {
  const ItemTrajectory tr = toy_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  // The edge 20 mm above the release height, touched while the tool is within 1 mm of x = 0:
  // one step of 1.5 mm clears it.
  play(run, tr, 0.020, 0.001);
  ASSERT_EQ(run.guard.corrections().size(), 1U);
  const DescentCorrection& c = run.guard.corrections()[0];
  EXPECT_EQ(c.kind, DescentCorrection::Kind::Touch);
  EXPECT_NEAR(c.move.x(), 0.0015, 1e-12);  // away from the centre of pressure (-x side)
  EXPECT_EQ(c.move.y(), 0.0);
  EXPECT_GT(c.force, 3.0);
  EXPECT_LT(c.force, 40.0);  // stopped in time
  EXPECT_NEAR(c.height, 0.020 + 0.005 - 0.0, 0.004);
  EXPECT_EQ(c.other, "the edge");
  EXPECT_FALSE(run.guard.aborted());
  // It reached the release height displaced by the step, went back up, and ramped the offset out.
  const double lowest = lowest_z(run.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);
  EXPECT_NEAR(run.q.back()(0), 0.0, 1e-12);
  EXPECT_NEAR(run.q.back()(2), 0.3, 1e-9);
  // Smooth: no larger step of the reference in a period than the planned path's own.
  ToyRun plain{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(plain, tr, -1.0, 0.0);
  EXPECT_LT(max_jump(run.q), max_jump(plain.q) * 1.0001);
  double widest = 0;
  for (const VectorXd& q : run.q) widest = std::max(widest, std::abs(q(0)));
  EXPECT_NEAR(widest, 0.0015, 1e-9);
  EXPECT_NE(describe_corrections("item 2 (box)", run.guard.corrections())
                .find("item 2 (box) touched the edge during descent at t = "),
            std::string::npos);
  EXPECT_NE(describe_corrections("item 2 (box)", run.guard.corrections()).find("moved 1.5 mm away (+x)"),
            std::string::npos);
}

// A slightly yawed item's bottom corner (-x, -y) rubs down a wall on its -y side: the wall
// pushes +y, the friction of the slide (mu 0.5) upward. The centre of pressure is at the
// corner, as near the -x edge as the -y one (the study's order 1 with noise: its canned food
// was moved along x four times and set aside); the horizontal force says the way out is +y.
TEST(GuardedDescent, SideFaceAgainstAWallMovesAlongItsForceNotToTheCornersOtherEdge) {
  const ItemTrajectory tr = toy_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  const double z_edge = 0.020;
  play_with(run, tr, [&](const VectorXd& q, double bottom, DescentSense& s) {
    if (bottom < z_edge && q(1) < 0.001) {
      const double normal = 10000.0 * (z_edge - bottom);
      s.force = Eigen::Vector3d(0, normal, 0.5 * normal);
      const Eigen::Vector3d corner(-0.05, -0.0395, -0.03);  // relative to the item's centre
      s.moment = corner.cross(s.force);
      s.other = "the wall";
    }
  });
  EXPECT_FALSE(run.guard.aborted());
  const auto& cs = run.guard.corrections();
  ASSERT_EQ(cs.size(), 1U);
  EXPECT_EQ(cs[0].kind, DescentCorrection::Kind::Touch);
  EXPECT_EQ(cs[0].move.x(), 0.0);
  EXPECT_NEAR(cs[0].move.y(), 0.0015, 1e-12);
  const double lowest = lowest_z(run.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);  // reached the release height
  EXPECT_NE(describe_corrections("item 3 (can)", cs).find("moved 1.5 mm away (+y)"), std::string::npos);
}

// An edge-on-edge contact (the study's order 89 with noise): the item's bottom edge along x
// on its -y side meets a neighbour's top edge, and the sensed force points along +x. Moving
// along x never clears it; the plan puts the neighbour 2 mm away along -y (a wall 4 mm along
// +y) and nothing within 25 mm along x, so with the plan's room the guard moves +y.
TEST(GuardedDescent, AContactOnASideThePlanLeavesFreeIsTakenForTheTightNeighbours) {
  const ItemTrajectory tr = toy_trajectory();
  const double z_edge = 0.020;
  const auto edge_on_edge = [&](const VectorXd& q, double bottom, DescentSense& s) {
    if (bottom < z_edge && q(1) < 0.001) {
      const double normal = 10000.0 * (z_edge - bottom);
      s.force = Eigen::Vector3d(normal, 0, 0.5 * normal);
      s.moment = Eigen::Vector3d(0, -0.0395, -0.03).cross(s.force);
      s.other = "the pouch";
    }
  };
  ToyRun sensed{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_with(sensed, tr, edge_on_edge);
  EXPECT_TRUE(sensed.guard.aborted());  // along x to the 4 mm bound
  ASSERT_FALSE(sensed.guard.corrections().empty());
  EXPECT_GT(sensed.guard.corrections()[0].move.x(), 0.0);

  ToyRun planned{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  Eigen::Matrix2d room;
  room << 0.034, 0.025, 0.002, 0.004;
  planned.guard.set_side_room(room);
  play_with(planned, tr, edge_on_edge);
  EXPECT_FALSE(planned.guard.aborted());
  const auto& cs = planned.guard.corrections();
  ASSERT_EQ(cs.size(), 1U);
  EXPECT_EQ(cs[0].move.x(), 0.0);
  EXPECT_NEAR(cs[0].move.y(), 0.0015, 1e-12);  // away from the nearer neighbour
  const double lowest = lowest_z(planned.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);  // reached the release height

  // With something close along x as well, the sensed direction stands.
  ToyRun both{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  room << 0.002, 0.025, 0.002, 0.004;
  both.guard.set_side_room(room);
  play_with(both, tr, edge_on_edge);
  ASSERT_FALSE(both.guard.corrections().empty());
  EXPECT_GT(both.guard.corrections()[0].move.x(), 0.0);
}

TEST(GuardedDescent, SideRoomIsThePlannedGapToTheNearestNeighbourOrWall) {
  const Eigen::Vector3d container(0.5, 0.4, 0.4);
  const PlannedBox item{{0.357, 0.3065, 0.126}, {0.236, 0.179, 0.034}};  // x 0.239-0.475, y 0.217-0.396
  std::vector<PlannedBox> placed = {
      {{0.359, 0.1895, 0.082}, {0.240, 0.051, 0.164}},  // beside it along -y, 2 mm, taller
      {{0.3685, 0.3075, 0.0885}, {0.259, 0.181, 0.041}},  // under it (top 0.109 at its bottom)
      {{0.100, 0.100, 0.200}, {0.050, 0.050, 0.400}},    // diagonal to it
  };
  Eigen::Matrix2d r = side_room(item, placed, container);
  EXPECT_NEAR(r(0, 0), 0.239, 1e-12);  // the walls along x
  EXPECT_NEAR(r(0, 1), 0.025, 1e-12);
  EXPECT_NEAR(r(1, 0), 0.002, 1e-12);  // the pouch, not the wall
  EXPECT_NEAR(r(1, 1), 0.004, 1e-12);  // the wall
  // A box planned 1 mm into its +x side (overlapping along y by 100 mm): a gap of -1 mm there.
  placed.push_back({{0.475 + 0.020 - 0.001, 0.300, 0.126}, {0.040, 0.100, 0.034}});
  r = side_room(item, placed, container);
  EXPECT_NEAR(r(0, 1), -0.001, 1e-12);
  EXPECT_NEAR(r(1, 0), 0.002, 1e-12);
}

TEST(GuardedDescent, PersistentContactLiftsTheItemBackAndReportsIt) {
  const ItemTrajectory tr = toy_trajectory();
  GuardedDescentOptions o;
  o.max_tries = 3;  // 3 steps of 1.5 mm reach the 4 mm bound: the tries run out first
  ToyRun run{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(run, tr, 0.020, 1.0);  // an edge everywhere: no move clears it
  EXPECT_TRUE(run.guard.aborted());
  const auto& cs = run.guard.corrections();
  ASSERT_EQ(cs.size(), static_cast<std::size_t>(o.max_tries + 1));
  for (int k = 0; k < o.max_tries; ++k) EXPECT_EQ(cs[k].kind, DescentCorrection::Kind::Touch);
  EXPECT_EQ(cs.back().kind, DescentCorrection::Kind::Abort);
  EXPECT_NE(cs.back().reason.find("persisted after 3 corrections"), std::string::npos) << cs.back().reason;
  EXPECT_FALSE(run.released);
  // Never pushed on: the tool stayed above the edge's contact by the few mm of the stops.
  const double lowest = lowest_z(run.q);
  EXPECT_GT(lowest, 0.020);
  // Lifted back to the pre-place; the offset (at most max_offset) ramped out.
  EXPECT_NEAR(run.q.back()(2), 0.3, 1e-9);
  EXPECT_NEAR(run.q.back()(0), 0.0, 1e-12);
  double widest = 0;
  for (const VectorXd& q : run.q) widest = std::max(widest, std::abs(q(0)));
  EXPECT_LE(widest, o.max_offset + 1e-12);
}

// Squeezed between two edges (a wall's and a neighbour's top edge, the plan's 1 mm gap on
// each side used up by size noise): the room is x in [2.0, 2.8] mm of the planned path. Steps
// of 1.5 mm go 0 -> 1.5 (blocked on the -x side) -> 3.0 (blocked on the +x side) and would
// go back and forth; the guard brackets the room and goes to its middle, 2.25 mm, and places.
TEST(GuardedDescent, SqueezedBetweenTwoEdgesGoesToTheMiddleOfTheRoom) {
  const ItemTrajectory tr = toy_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  const double z_edge = 0.020;
  play_between(run, tr, z_edge, 0.0020, 0.0028);
  EXPECT_FALSE(run.guard.aborted());
  const auto& cs = run.guard.corrections();
  ASSERT_EQ(cs.size(), 3U);
  EXPECT_NEAR(cs[0].move.x(), 0.0015, 1e-12);
  EXPECT_NEAR(cs[1].move.x(), 0.0015, 1e-12);
  EXPECT_NEAR(cs[2].move.x(), -0.00075, 1e-12);  // back to the middle of [1.5, 3.0] mm
  EXPECT_EQ(cs[2].other, "the neighbour");
  const double lowest = lowest_z(run.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);  // reached the release height
  // Room narrower than a fifth of a step against rigid edges: pressed in up to the squeeze
  // force (NoRoomPressesTheItemInUpToTheSqueezeForce), then given up, not pushed on.
  ToyRun tight{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_with(tight, tr, [&](const VectorXd& q, double bottom, DescentSense& s) {
    if (bottom < z_edge) {  // blocked below 1.5 mm on one side, above it on the other
      const double side = q(0) < 0.0015 - 1e-9 ? -0.04 : 0.04;
      s.force = Eigen::Vector3d(0, 0, 5000.0 * (z_edge - bottom));
      s.moment = Eigen::Vector3d(0, -side * s.force.z(), 0);
    }
  });
  EXPECT_TRUE(tight.guard.aborted());
  ASSERT_FALSE(tight.guard.corrections().empty());
  EXPECT_NE(tight.guard.corrections().back().reason.find("touched on both sides"), std::string::npos)
      << tight.guard.corrections().back().reason;
  EXPECT_LT(tight.guard.corrections().back().force, GuardedDescentOptions{}.force_limit);
}

// No room between two edges (the size noise made the item a fraction of a millimetre wider
// than the gap): with squeeze_force the item goes down between them anyway, stopping only at
// that force. Neighbours that give way (their edges push back at most 10 N: they slide on the
// floor) let it in; rigid ones stop it at 20 N and it gives up, saying so.
TEST(GuardedDescent, NoRoomPressesTheItemInUpToTheSqueezeForce) {
  const ItemTrajectory tr = toy_trajectory();
  const double z_edge = 0.020;
  const auto edges = [&](double cap) {
    return [=](const VectorXd& q, double bottom, DescentSense& s) {
      if (bottom < z_edge) {  // blocked below 1.5 mm on one side, above it on the other
        const double side = q(0) < 0.0015 - 1e-9 ? -0.04 : 0.04;
        s.force = Eigen::Vector3d(0, 0, std::min(cap, 5000.0 * (z_edge - bottom)));
        s.moment = Eigen::Vector3d(0, -side * s.force.z(), 0);
      }
    };
  };
  GuardedDescentOptions o;
  EXPECT_DOUBLE_EQ(o.squeeze_force, 20.0);  // the default
  ToyRun yielding{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_with(yielding, tr, edges(10.0));
  EXPECT_FALSE(yielding.guard.aborted());
  const double lowest = lowest_z(yielding.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);  // reached the release height

  ToyRun rigid{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_with(rigid, tr, edges(1e9));
  EXPECT_TRUE(rigid.guard.aborted());
  ASSERT_FALSE(rigid.guard.corrections().empty());
  const DescentCorrection& last = rigid.guard.corrections().back();
  EXPECT_NE(last.reason.find("no room, and pressed in with up to 20 N it did not go down"), std::string::npos)
      << last.reason;
  EXPECT_GE(last.force, 20.0);
  EXPECT_LT(last.force, o.force_limit);

  // Off: given up at the first "no room", at the contact force.
  o.squeeze_force = 0.0;
  ToyRun off{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_with(off, tr, edges(10.0));
  EXPECT_TRUE(off.guard.aborted());
  EXPECT_LT(off.guard.corrections().back().force, 10.0 + 1e-9);
}

// The bisection goes on while the bracketed room is at least a fifth of a step wide: free
// between 1.15 and 1.45 mm, the tool touches at 0 (-> 1.5), 1.5 (-> 0.75, the middle of
// [0, 1.5]), 0.75 (-> 1.125) and 1.125, where 0.375 mm of room is left: it moves to the middle,
// 1.3125 mm, and is placed. (Until 23 Dec 2026 the 0.19 mm move gave up: "no room".)
TEST(GuardedDescent, SqueezedRoomAQuarterStepWideIsStillTried) {
  const ItemTrajectory tr = toy_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play_between(run, tr, 0.020, 0.00115, 0.00145);
  EXPECT_FALSE(run.guard.aborted());
  const auto& cs = run.guard.corrections();
  ASSERT_EQ(cs.size(), 4U);
  EXPECT_NEAR(cs[2].move.x(), 0.000375, 1e-12);
  EXPECT_NEAR(cs[3].move.x(), 0.0001875, 1e-12);
  EXPECT_NEAR(run.q.back()(0), 0.0, 1e-9);  // the offset ramped out after the release
  const double lowest = lowest_z(run.q);
  EXPECT_NEAR(lowest, 0.0, 1e-6);
}

TEST(GuardedDescent, SupportMetEarlyReleasesThere) {
  const ItemTrajectory tr = toy_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(run, tr, -1.0, 0.0, -0.003);  // met 2 mm above the release height
  ASSERT_TRUE(run.released);
  ASSERT_EQ(run.guard.corrections().size(), 1U);
  EXPECT_EQ(run.guard.corrections()[0].kind, DescentCorrection::Kind::Support);
  EXPECT_LT(run.release_tau, tr.t_release);
  const double lowest = lowest_z(run.q);
  EXPECT_GT(lowest, 0.0);  // not pushed down to the planned height
  EXPECT_NEAR(run.q.back()(2), 0.3, 1e-9);  // the retreat went back up
}

/// A side grasp's motion on the toy arm: the descent of toy_trajectory(), then the retreat
/// backs the cup 50 mm off the face (along -x) over 0.5 s and goes straight up over 1 s: it
/// ends 50 mm beside where the descent began, not there.
ItemTrajectory toy_side_trajectory() {
  ItemTrajectory tr = toy_trajectory();
  while (tr.t.back() > 3.0 + 1e-9) {
    tr.t.pop_back();
    tr.q.pop_back();
    tr.qd.pop_back();
  }
  const auto quintic = [](double u, double& s, double& ds) {
    s = u * u * u * (10 - 15 * u + 6 * u * u);
    ds = 30 * u * u * (1 - u) * (1 - u);
  };
  const auto add = [&](double t, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    tr.t.push_back(t);
    tr.q.push_back(p);
    tr.qd.push_back(v);
  };
  for (int i = 1; i <= 50; ++i) {
    double u, du;
    quintic(i / 50.0, u, du);
    add(3.0 + 0.01 * i, Eigen::Vector3d(-0.05 * u, 0, 0), Eigen::Vector3d(-0.05 * du / 0.5, 0, 0));
  }
  for (int i = 1; i <= 100; ++i) {
    double u, du;
    quintic(i / 100.0, u, du);
    add(3.5 + 0.01 * i, Eigen::Vector3d(-0.05, 0, 0.3 * u), Eigen::Vector3d(0, 0, 0.3 * du));
  }
  tr.phases = {{"transfer", 1.0}, {"descent", 3.0}, {"retreat", 4.5}};
  return tr;
}

// A side grasp's retreat is not the descent reversed: the guard still acts, and after an
// early release it backs the cup off the face first (as the planned retreat does), goes up
// the descent with that offset and blends to the trajectory's end; no jump on the way.
TEST(GuardedDescent, SideGraspSupportMetEarlyBacksOffTheFaceThenGoesUp) {
  const ItemTrajectory tr = toy_side_trajectory();
  ToyRun run{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  ASSERT_TRUE(run.guard.active());
  EXPECT_FALSE(run.guard.reversible());
  play(run, tr, -1.0, 0.0, -0.003);  // the support met 2 mm above the release height
  ASSERT_TRUE(run.released);
  ASSERT_EQ(run.guard.corrections().size(), 1U);
  EXPECT_EQ(run.guard.corrections()[0].kind, DescentCorrection::Kind::Support);
  EXPECT_LT(run.release_tau, tr.t_release);
  const double lowest = lowest_z(run.q);
  EXPECT_GT(lowest, 0.0);  // not pushed down to the planned height
  // Off the face before going up: while the tool is within 10 mm of the lowest point after
  // the release, x goes from 0 to -50 mm; above 20 mm it is at -50 mm (the planned column).
  bool off = false;
  std::size_t low_k = 0;
  for (std::size_t k = 0; k < run.q.size(); ++k)
    if (run.q[k](2) <= lowest + 1e-12) low_k = k;
  for (std::size_t k = low_k; k < run.q.size(); ++k) {
    if (run.q[k](2) > lowest + 0.01 && run.q[k](2) < 0.29) {
      EXPECT_NEAR(run.q[k](0), -0.05, 1e-9) << k;
      off = true;
    }
  }
  EXPECT_TRUE(off);
  // Ends at the trajectory's last configuration, at rest.
  EXPECT_NEAR((run.q.back() - tr.q.back()).norm(), 0.0, 1e-12);
  EXPECT_TRUE(run.guard.finished(0.2));
  // Smooth: no larger step per period than the planned path's own largest.
  ToyRun plain{GuardedDescent({}, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(plain, tr, -1.0, 0.0);
  EXPECT_LT(max_jump(run.q), max_jump(plain.q) * 1.0001);
  EXPECT_NEAR((plain.q.back() - tr.q.back()).norm(), 0.0, 1e-12);
}

// Given up on a side grasp: the item (still held) goes back up the descent, never pushed on,
// then a joint-space blend takes the arm to the trajectory's end without a jump.
TEST(GuardedDescent, SideGraspPersistentContactLiftsBackAndBlendsToTheRetreatsEnd) {
  const ItemTrajectory tr = toy_side_trajectory();
  GuardedDescentOptions o;
  ToyRun run{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(run, tr, 0.020, 1.0);  // an edge everywhere
  EXPECT_TRUE(run.guard.aborted());
  ASSERT_FALSE(run.guard.corrections().empty());
  EXPECT_EQ(run.guard.corrections().back().kind, DescentCorrection::Kind::Abort);
  EXPECT_FALSE(run.released);
  const double lowest = lowest_z(run.q);
  EXPECT_GT(lowest, 0.020);
  // Back up at the pre-place height before it moves along -x to the retreat's end.
  for (const VectorXd& q : run.q)
    if (q(0) < -0.005) {
      EXPECT_GT(q(2), 0.3 - 1e-6);
    }
  EXPECT_NEAR((run.q.back() - tr.q.back()).norm(), 0.0, 1e-12);
  ToyRun plain{GuardedDescent(o, tr, toy_kinematics, 0.002), {}, false, -1.0};
  play(plain, tr, -1.0, 0.0);
  EXPECT_LT(max_jump(run.q), max_jump(plain.q) * 1.0001);
  // A retreat that ends far from the descent's start (neither grasp's) is played as planned.
  ItemTrajectory far = tr;
  for (std::size_t k = 0; k < far.q.size(); ++k)
    if (far.t[k] > 3.0) far.q[k](0) *= 5.0;  // 250 mm off
  EXPECT_FALSE(GuardedDescent(o, far, toy_kinematics, 0.002).active());
}

TEST(GuardedDescent, BadOptionsThrowNamingTheField) {
  GuardedDescentOptions o;
  o.step = 0;
  EXPECT_THROW(o.validate(), Error);
  const auto expect_naming = [](const GuardedDescentOptions& bad, const std::string& field) {
    try {
      bad.validate();
      ADD_FAILURE() << "no error naming " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  o = {};
  o.force_limit = 1.0;
  expect_naming(o, "guard.force_limit");
  o = {};
  o.slide_speed = -0.1;
  expect_naming(o, "guard.slide_speed");
  o = {};
  o.squeeze_force = 2.0;  // below the contact force
  expect_naming(o, "guard.squeeze_force");
  o.squeeze_force = 90.0;  // above the force limit
  expect_naming(o, "guard.squeeze_force");
}

// ---------------------------------------------------------------------------------------
// The executor: two items side by side; the second's descent planned 2 mm into the first.

/// Pick item `i` at the pick station and place it at its plan shifted by `shift`.
ItemTrajectory pick_and_place(Kinematics& arm, const ExecutionCell& cell, const Order& order, const Plan& plan, int i,
                              const Vec3& shift) {
  const double h = order.items[i].size.z();
  const Vec3 pick = cell.X_world_pick * Vec3(0, 0, h);
  const Vec3 prepick = pick + Vec3(0, 0, 0.15);
  const Vec3 place = cell.X_world_container * (plan.placements[i].position + shift + Vec3(0, 0, 0.5 * h + 0.005));
  const Vec3 preplace = place + Vec3(0, 0, 0.20);
  VectorXd home(7);
  home << 0, 0.35, 0, -1.6, 0, 1.1, 0;
  const VectorXd q_prepick = arm.ik(prepick, home);
  const auto down = arm.line(prepick, pick, q_prepick);
  const std::vector<VectorXd> up(down.rbegin(), down.rend());
  const VectorXd q_preplace = arm.ik(preplace, up.back());
  const auto descent = arm.line(preplace, place, q_preplace);
  const std::vector<VectorXd> retreat(descent.rbegin(), descent.rend());
  ItemTrajectory tr;
  tr.item = i;
  segment(tr, {home, q_prepick}, 1.2, "approach");
  segment(tr, down, 0.6, "pick-descent");
  tr.t_grasp = tr.t.back();
  segment(tr, up, 0.6, "lift");
  segment(tr, {up.back(), q_preplace}, 1.6, "transfer");
  segment(tr, descent, 0.8, "descent");
  tr.t_release = tr.t.back();
  segment(tr, retreat, 0.5, "retreat");
  return tr;
}

struct Scene {
  ExecutionCell cell = test_cell();
  Order order;
  Plan plan;
  std::vector<ItemTrajectory> trajectories;
};

/// A 100 x 80 x 90 mm box at x = 80 mm, then a 100 x 80 x 60 mm box beside it 1 mm away (the
/// planner's clearance), whose descent ends 3 mm towards the first, 2 mm into it: it meets
/// the first's top edge 85 mm above its release.
Scene neighbour_scene() {
  Scene s;
  s.order.name = "neighbours";
  s.order.container.size = Vec3(0.30, 0.25, 0.20);
  s.order.container.wall_thickness = 0.005;
  Item a;
  a.id = "tall", a.name = "tall box", a.size = Vec3(0.10, 0.08, 0.09), a.mass = 0.4;
  Item b;
  b.id = "low", b.name = "low box", b.size = Vec3(0.10, 0.08, 0.06), b.mass = 0.3;
  s.order.items = {a, b};
  Placement pa, pb;
  pa.packed = pb.packed = true;
  pa.position = Vec3(0.08, 0.125, 0.045);
  pb.position = Vec3(0.08 + 0.10 + 0.001, 0.125, 0.03);
  s.plan.placements = {pa, pb};
  s.plan.sequence = {0, 1};
  Kinematics arm;
  s.trajectories = {pick_and_place(arm, s.cell, s.order, s.plan, 0, Vec3::Zero()),
                    pick_and_place(arm, s.cell, s.order, s.plan, 1, Vec3(-0.003, 0, 0))};
  return s;
}

ExecuteOptions quick_options() {
  ExecuteOptions o;
  o.physics.transport.clear();
  o.physics.final_settle_time = 0.2;
  o.settle_time = 0.2;
  o.suction.cup_diameter = 0.040;
  return o;
}

TEST(GuardedDescent, ItemPlannedIntoItsNeighbourIsMovedAwayAndPlaced) {
  const Scene s = neighbour_scene();
  ExecuteOptions o = quick_options();
  const ExecutionResult guarded = execute(s.order, s.plan, s.cell, s.trajectories, o);
  ASSERT_EQ(guarded.items.size(), 2U);
  const ItemExecution& b = guarded.items[1];
  EXPECT_TRUE(guarded.items[0].placed_ok) << guarded.items[0].explanation;
  EXPECT_FALSE(b.dropped) << b.explanation;
  EXPECT_TRUE(b.placed_ok) << b.explanation << " / " << b.descent_report;
  ASSERT_GE(b.descent_corrections.size(), 1U) << b.explanation;
  EXPECT_EQ(b.descent_corrections[0].kind, DescentCorrection::Kind::Touch);
  EXPECT_GT(b.descent_corrections[0].move.x(), 0.0);  // away from the tall box
  EXPECT_EQ(b.descent_corrections[0].other, "item 1 (tall box)");
  EXPECT_LT(b.peak_suction_load, 1.0);
  // Moved away twice by 1.5 mm (the 2 mm overlap): it ends on plan.
  double moved = 0;
  for (const DescentCorrection& c : b.descent_corrections) moved += c.move.x();
  EXPECT_NEAR(moved, 0.003, 1e-9);
  EXPECT_LT(b.position_error, 0.002);
  EXPECT_EQ(guarded.descent_touches, static_cast<int>(b.descent_corrections.size()));
  EXPECT_NE(b.descent_report.find("item 2 (low box) touched item 1 (tall box) during descent at t = "),
            std::string::npos)
      << b.descent_report;
  EXPECT_NE(b.descent_report.find(", and placed"), std::string::npos) << b.descent_report;
  EXPECT_TRUE(guarded.simulation_ok);
  // Without the guard the arm pushes the box down onto the edge: not placed.
  o.guard.enabled = false;
  const ExecutionResult plain = execute(s.order, s.plan, s.cell, s.trajectories, o);
  EXPECT_FALSE(plain.items[1].placed_ok);
  EXPECT_TRUE(plain.items[1].dropped) << plain.items[1].explanation;
  EXPECT_TRUE(plain.items[1].descent_corrections.empty());
}

}  // namespace
}  // namespace robopack::sim
