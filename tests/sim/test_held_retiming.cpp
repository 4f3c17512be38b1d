// Re-timing the held segments of the played trajectory (robopack/sim/held_retiming.hpp): the
// uniform stretch of one segment, and the re-timing with the motion planner's load model on
// the robot module's kinematics. The executor's use of it (MuJoCo): test_execute.cpp,
// Execute.ItemGraspedOffCentreDropsWithThePlannedTimingAndHoldsReTimed.
#include "robopack/sim/held_retiming.hpp"

#include "execute_support.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace robopack::sim {
namespace {

using Eigen::VectorXd;
using namespace test_support;

// Rest, a held move from a to b in `duration`, rest again: phases "approach" (to t = 0.5,
// grasp), "lift" (the move), "hold" (0.5 s, released at its end).
ItemTrajectory held_move(const VectorXd& a, const VectorXd& b, double duration) {
  ItemTrajectory tr;
  segment(tr, {a, a}, 0.5, "approach");
  tr.t_grasp = tr.t.back();
  segment(tr, {a, b}, duration, "lift");
  segment(tr, {b, b}, 0.5, "hold");
  tr.t_release = tr.t.back();
  return tr;
}

// The cubic Hermite reference the executor plays (src/sim/execute.cpp) at time t.
VectorXd hermite(const ItemTrajectory& tr, double t) {
  std::size_t k = 0;
  while (k + 2 < tr.t.size() && tr.t[k + 1] <= t) ++k;
  const double h = tr.t[k + 1] - tr.t[k], s = (t - tr.t[k]) / h, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * tr.q[k] + (s3 - 2 * s2 + s) * h * tr.qd[k] + (-2 * s3 + 3 * s2) * tr.q[k + 1] +
         (s3 - s2) * h * tr.qd[k + 1];
}

TEST(StretchSegment, PlaysTheSamePathSlowerAndMovesWhatFollows) {
  VectorXd a(7), b(7);
  a << 0, 0.35, 0, -1.6, 0, 1.1, 0;
  b << 0.6, 0.2, 0.1, -1.2, 0.2, 1.3, 0.5;
  const ItemTrajectory tr = held_move(a, b, 0.8);
  const double from = tr.phase_end("approach"), to = tr.phase_end("lift");
  const ItemTrajectory slow = stretch_segment(tr, from, to, 2.5);
  ASSERT_EQ(slow.t.size(), tr.t.size());
  EXPECT_NEAR(slow.phase_end("approach"), from, 1e-12);
  EXPECT_NEAR(slow.phase_end("lift"), from + 2.5 * (to - from), 1e-12);
  EXPECT_NEAR(slow.phase_end("hold"), tr.phase_end("hold") + 1.5 * (to - from), 1e-12);
  EXPECT_NEAR(slow.t_grasp, tr.t_grasp, 1e-12);
  EXPECT_NEAR(slow.t_release, tr.t_release + 1.5 * (to - from), 1e-12);
  EXPECT_NEAR(slow.duration(), tr.duration() + 1.5 * (to - from), 1e-12);
  // The reference inside is the old one at from + (t − from) / 2.5; before and after the same.
  for (double u = 0.0; u <= 1.0; u += 0.037) {
    const double t = from + u * 2.5 * (to - from);
    EXPECT_LT((hermite(slow, t) - hermite(tr, from + (t - from) / 2.5)).cwiseAbs().maxCoeff(), 1e-12) << u;
  }
  EXPECT_LT((hermite(slow, 0.3) - hermite(tr, 0.3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((hermite(slow, slow.phase_end("lift") + 0.2) - hermite(tr, to + 0.2)).cwiseAbs().maxCoeff(), 1e-12);
  // Scale 1: unchanged; below 1 or the ends reversed: misuse.
  const ItemTrajectory same = stretch_segment(tr, from, to, 1.0);
  EXPECT_EQ(same.t, tr.t);
  EXPECT_THROW(stretch_segment(tr, from, to, 0.9), Error);
  EXPECT_THROW(stretch_segment(tr, to, from, 2.0), Error);
}

TEST(RetimeHeldSegments, SlowsOnlyTheSegmentOverTheLimitToIt) {
  Kinematics k;
  const motion::ToolPoseFn fk = [&](const VectorXd& q) { return robot::forward_kinematics(k.model, k.data, q); };
  VectorXd home(7);
  home << 0, 0.35, 0, -1.6, 0, 1.1, 0;
  const VectorXd a = k.ik(Vec3(0.5, 0.0, 0.1), home), b = k.ik(Vec3(0.3, 0.4, 0.3), a);  // the cup pointing down
  // 4 kg 50 mm below the lip: 0.52 × the holding force at rest, over 0.85 × it above 1.2 m/s²
  // sideways; a hard swing.
  const ItemTrajectory tr = held_move(a, b, 0.5);
  Pose3 X_tool_com = Pose3::Identity();
  X_tool_com.translation() = Vec3(0, 0, 0.05);
  motion::SuctionModel cup;  // 40 mm, 60 kPa: 75.4 N
  cup.safety_factor = 1.0;
  std::vector<HeldSegmentTiming> measured;
  const ItemTrajectory as_is = retime_held_segments(tr, fk, X_tool_com, 4.0, cup, 0.85, 1.0, 0.002, measured);
  ASSERT_EQ(measured.size(), 2U);  // lift and hold: between the grasp and the release
  EXPECT_EQ(measured[0].phase, "lift");
  EXPECT_EQ(measured[1].phase, "hold");
  ASSERT_GT(measured[0].load, 0.85) << "the swing must overload the model for this test to mean anything";
  EXPECT_EQ(measured[0].time_scale, 1.0);  // largest scale 1: measured only
  EXPECT_EQ(as_is.t, tr.t);
  std::vector<HeldSegmentTiming> report;
  const ItemTrajectory slow = retime_held_segments(tr, fk, X_tool_com, 4.0, cup, 0.85, 4.0, 0.002, report);
  ASSERT_EQ(report.size(), 2U);
  EXPECT_GT(report[0].time_scale, 1.0);
  EXPECT_LE(report[0].retimed_load, 0.85);
  EXPECT_GT(report[0].retimed_load, 0.8);  // the smallest slow-down, not more
  EXPECT_EQ(report[1].time_scale, 1.0);    // at rest: within
  EXPECT_NEAR(slow.phase_end("lift") - slow.phase_end("approach"),
              report[0].time_scale * (tr.phase_end("lift") - tr.phase_end("approach")), 1e-9);
  // Measured again: the stretched segment is within the limit.
  std::vector<HeldSegmentTiming> again;
  retime_held_segments(slow, fk, X_tool_com, 4.0, cup, 0.85, 1.0, 0.002, again);
  EXPECT_NEAR(again[0].load, report[0].retimed_load, 1e-6);
  EXPECT_THROW(retime_held_segments(tr, fk, X_tool_com, 0.0, cup, 0.85, 4.0, 0.002, report), Error);
  EXPECT_THROW(retime_held_segments(tr, fk, X_tool_com, 4.0, cup, 0.85, 0.5, 0.002, report), Error);
  EXPECT_THROW(retime_held_segments(tr, fk, X_tool_com, 4.0, cup, 0.85, 4.0, -1.0, report), Error);
}

}  // namespace
}  // namespace robopack::sim
