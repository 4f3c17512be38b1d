#pragma once
// Test support shared by the executor's tests (test_execute.cpp, test_guarded_descent.cpp):
// the default cell's numbers, the arm + tool kinematics with a straight-line IK helper, and
// rest-to-rest quintic segments for hand-built joint trajectories.
#include "robopack/sim/execute.hpp"

#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/model.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace robopack::sim::test_support {

using Eigen::VectorXd;

inline const std::string kArm = ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf";
inline const std::string kTool = ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf";

inline Pose3 at(double x, double y, double z) {
  Pose3 X = Pose3::Identity();
  X.translation() = Vec3(x, y, z);
  return X;
}

/// The default cell's numbers (data/cells/default.json).
inline ExecutionCell test_cell() {
  ExecutionCell c;
  c.robot_urdf = kArm;
  c.tool_urdf = kTool;
  c.X_world_container = at(0.40, -0.135, -0.20);
  c.X_world_pick = at(0.05, 0.55, -0.10);
  c.obstacles = {{"robot pedestal", at(0, 0, -0.4005), Vec3(0.3, 0.3, 0.8)},
                 {"container table", at(0.56, 0, -0.505), Vec3(0.6, 0.6, 0.6)},
                 {"pick table", at(0.05, 0.55, -0.35), Vec3(0.3, 0.3, 0.5)},
                 {"floor", at(0, 0, -0.82), Vec3(3, 3, 0.04)}};
  return c;
}

/// The arm + tool kinematics (as the motion planner builds them).
struct Kinematics {
  robot::Model model;
  robot::SrsKinematics kin;
  robot::Data data;
  Kinematics() {
    const robot::Model tool = robot::load_urdf(kTool);
    model = robot::attach_tool(robot::load_urdf(kArm), tool, VectorXd::Zero(tool.nq()));
    kin = robot::make_srs_kinematics(model);
    data = robot::make_data(model);
  }
  /// Tool pointing down at `p` (world = base frame here), cup rotated by `yaw`.
  VectorXd ik(const Vec3& p, const VectorXd& seed, double yaw = 0.0) {
    Pose3 X = Pose3::Identity();
    X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX())).toRotationMatrix();
    X.translation() = p;
    VectorXd q;
    EXPECT_TRUE(robot::srs_ik(kin, X, seed, q)) << "no IK at " << p.transpose();
    return q;
  }
  std::vector<VectorXd> line(const Vec3& a, const Vec3& b, const VectorXd& seed, int steps = 10) {
    std::vector<VectorXd> out;
    VectorXd q = seed;
    for (int s = 0; s <= steps; ++s) {
      q = ik(a + (b - a) * (static_cast<double>(s) / steps), q);
      out.push_back(q);
    }
    return out;
  }
};


/// Append a rest-to-rest quintic along polyline `path` lasting `duration`.
inline void segment(ItemTrajectory& tr, const std::vector<VectorXd>& path, double duration, const std::string& name) {
  std::vector<double> s{0.0};
  for (std::size_t k = 1; k < path.size(); ++k) s.push_back(s.back() + (path[k] - path[k - 1]).norm());
  const double L = s.back();
  const double t0 = tr.t.empty() ? 0.0 : tr.t.back();
  const int n = std::max(2, static_cast<int>(std::ceil(duration / 0.01)));
  for (int i = tr.t.empty() ? 0 : 1; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    const double sigma = u * u * u * (10 - 15 * u + 6 * u * u) * L;
    const double dsigma = 30 * u * u * (1 - u) * (1 - u) / duration * L;
    std::size_t k = 1;
    while (k + 1 < s.size() && s[k] < sigma) ++k;
    const double piece = s[k] - s[k - 1];
    const double f = piece > 0 ? std::clamp((sigma - s[k - 1]) / piece, 0.0, 1.0) : 1.0;
    tr.t.push_back(t0 + u * duration);
    tr.q.push_back(path[k - 1] + f * (path[k] - path[k - 1]));
    tr.qd.push_back(piece > 0 ? VectorXd((path[k] - path[k - 1]) / piece * dsigma) : VectorXd::Zero(path[0].size()));
  }
  tr.phases.emplace_back(name, tr.t.back());
}

}  // namespace robopack::sim::test_support
