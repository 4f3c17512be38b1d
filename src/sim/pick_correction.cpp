#include "robopack/sim/pick_correction.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <string>

namespace robopack::sim {

namespace {

using Eigen::VectorXd;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Quintic smooth step on [0, 1]: zero first and second derivatives at both ends.
double smooth_step(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

/// C scaled by s: rotation angle and translation times s.
Pose3 scaled(const Pose3& C, double s) {
  const Eigen::AngleAxisd aa(C.linear());
  Pose3 X = Pose3::Identity();
  X.linear() = Eigen::AngleAxisd(s * aa.angle(), aa.axis()).toRotationMatrix();
  X.translation() = s * C.translation();
  return X;
}

}  // namespace

double CorrectionRamp::at(double t) const {
  if (t <= in_start || t >= out_end) return 0.0;
  if (t < in_end) return smooth_step((t - in_start) / (in_end - in_start));
  if (t <= out_start) return 1.0;
  return 1.0 - smooth_step((t - out_start) / (out_end - out_start));
}

std::optional<CorrectionRamp> pick_correction_ramp(const ItemTrajectory& tr) {
  const double approach = tr.phase_end("approach"), pick = tr.phase_end("pick-descent"), lift = tr.phase_end("lift"),
               transfer = tr.phase_end("transfer");
  if (approach < 0 || pick < 0 || lift < 0 || transfer < 0 || tr.t.empty()) return std::nullopt;
  CorrectionRamp r;
  r.in_start = tr.t.front();
  // In during the approach; a short approach (the motion starts near the pre-pick) also
  // uses the first half of the pick descent, still well above the item.
  r.in_end = approach - r.in_start >= 0.5 ? approach : approach + 0.5 * (pick - approach);
  // Out during the lift, from a quarter of it (the item clear of the table): a transfer can
  // pass near a singularity of the arm, where the same small tool correction needs joint
  // changes that vary fast along the path (order 65 of the study: 3.5 mm took 0.18 rad and
  // 5.7 rad/s more in a transfer that stretches the arm out, joint 4, the elbow, through 0,
  // while the cup turns 164°; 66 m/s² on the item, and it dropped). The lift is a short
  // straight move near the grasp's configuration. A lift under 0.2 s (not the motion
  // planner's) keeps the correction until the end of the transfer.
  if (lift - pick >= 0.2) {
    r.out_start = pick + 0.25 * (lift - pick);
    r.out_end = lift;
  } else {
    r.out_start = lift;
    r.out_end = transfer;
  }
  return r;
}

Pose3 pick_correction(const Pose3& X_world_tool_grasp, const Pose3& X_world_item_nominal,
                      const Pose3& X_world_item_measured) {
  return X_world_tool_grasp.inverse() * (X_world_item_measured * X_world_item_nominal.inverse()) * X_world_tool_grasp;
}

CorrectedTrajectory correct_tool_path(const ItemTrajectory& tr, const Pose3& C, const CorrectionRamp& ramp,
                                      const ToolKinematicsFn& kinematics, const VectorXd& lower,
                                      const VectorXd& upper) {
  if (tr.q.size() != tr.t.size() || tr.qd.size() != tr.t.size())
    throw Error("pick correction: t, q and qd of the trajectory differ in length");
  if (!(ramp.in_start <= ramp.in_end && ramp.in_end <= ramp.out_start && ramp.out_start <= ramp.out_end))
    throw Error("pick correction: the ramp's times must be in order (in_start <= in_end <= out_start <= out_end)");
  CorrectedTrajectory out;
  out.trajectory = tr;
  const std::size_t n = tr.t.size();
  if (n == 0) return out;
  const Eigen::Index nq = tr.q.front().size();
  if ((lower.size() != 0 && lower.size() != nq) || (upper.size() != 0 && upper.size() != nq))
    throw Error("pick correction: joint limits do not match the trajectory's joint count");
  std::vector<VectorXd> delta(n, VectorXd::Zero(nq));
  Pose3 X;
  Jacobian J(6, nq);
  constexpr double damping = 1e-6;  // λ² of the damped least squares (rad², m²)
  for (std::size_t k = 0; k < n; ++k) {
    const double s = ramp.at(tr.t[k]);
    if (s <= 0.0) continue;
    kinematics(tr.q[k], X, J);
    const Pose3 target = X * scaled(C, s);
    VectorXd q = tr.q[k];
    Eigen::Matrix<double, 6, 1> e = robot::pose_error(X, target);
    for (int it = 0; it < 8 && (e.head<3>().norm() > 1e-9 || e.tail<3>().norm() > 1e-9); ++it) {
      const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + damping * Eigen::Matrix<double, 6, 6>::Identity();
      q += J.transpose() * A.ldlt().solve(e);
      if (lower.size() == nq) q = q.cwiseMax(lower);
      if (upper.size() == nq) q = q.cwiseMin(upper);
      kinematics(q, X, J);
      e = robot::pose_error(X, target);
    }
    delta[k] = q - tr.q[k];
    out.trajectory.q[k] = q;
    out.max_position_residual = std::max(out.max_position_residual, e.head<3>().norm());
    out.max_angle_residual = std::max(out.max_angle_residual, e.tail<3>().norm());
    out.max_joint_change = std::max(out.max_joint_change, delta[k].cwiseAbs().maxCoeff());
  }
  // q̇ += dΔ/dt (central differences; one-sided at the ends).
  if (n >= 2) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
      if (delta[a].isZero(0.0) && delta[k].isZero(0.0) && delta[b].isZero(0.0)) continue;
      out.trajectory.qd[k] = tr.qd[k] + (delta[b] - delta[a]) / (tr.t[b] - tr.t[a]);
    }
  }
  return out;
}

}  // namespace robopack::sim
