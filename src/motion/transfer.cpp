#include "robopack/motion/transfer.hpp"

#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

namespace robopack::motion {

bool straight_tool_move(const RobotCell& cell, CollisionWorld& world, const Pose& X_from, const Vec3& p_to, double yaw,
                        const VecX& q_from, const StraightMoveOptions& options, std::vector<VecX>& path,
                        std::string& why, const VecX* steer, bool end_at_steer) {
  path = {q_from};
  const Vec3 p0 = X_from.translation();
  const double psi_turn =
      steer ? std::remainder(robot::arm_angle(cell.kin, *steer) - robot::arm_angle(cell.kin, q_from), 2 * std::numbers::pi)
            : 0.0;
  const int n = std::max({1, static_cast<int>(std::ceil((p_to - p0).norm() / options.step)),
                          static_cast<int>(std::ceil(std::abs(yaw) / options.yaw_step)),
                          static_cast<int>(std::ceil(std::abs(psi_turn) / options.yaw_step))});
  const Pose X_base_world = cell.cell.X_world_base.inverse();
  Pose X = X_from;
  VecX q(q_from.size());
  robot::SrsIkOptions o;
  o.coarse_samples = 36;
  o.fine_samples = 360;
  const double psi_goal = steer ? robot::arm_angle(cell.kin, *steer) : 0.0;
  std::array<std::array<double, 7>, 8> sols{};
  std::array<bool, 8> valid{};
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    if (yaw != 0.0) X.linear() = Eigen::AngleAxisd(f * yaw, Vec3::UnitZ()).toRotationMatrix() * X_from.linear();
    X.translation() = p0 + f * (p_to - p0);
    const Pose X_base_tip = X_base_world * X;
    bool found = false;
    if (steer) {
      // The arm angle a share of the way to the goal's; the solution nearest the last step.
      const double psi_prev = robot::arm_angle(cell.kin, path.back());
      const double psi = psi_prev + std::remainder(psi_goal - psi_prev, 2 * std::numbers::pi) / (n - i + 1);
      if (robot::srs_ik_at_arm_angle(cell.kin, X_base_tip, psi, sols, valid) > 0) {
        double best = 1e300;
        for (std::size_t c = 0; c < sols.size(); ++c) {
          if (!valid[c]) continue;
          double d = 0;
          for (int k = 0; k < 7; ++k) d = std::max(d, std::abs(sols[c][static_cast<std::size_t>(k)] - path.back()(k)));
          if (d < best) {
            best = d;
            for (int k = 0; k < 7; ++k) q(k) = sols[c][static_cast<std::size_t>(k)];
          }
        }
        found = best <= options.max_joint_jump;
      }
    }
    if (!found && !robot::srs_ik(cell.kin, X_base_tip, path.back(), q, o)) {
      why = "no IK on the straight move at step " + std::to_string(i) + " of " + std::to_string(n);
      return false;
    }
    if (i == n && end_at_steer && (q - *steer).cwiseAbs().maxCoeff() <= options.max_joint_jump) q = *steer;
    Eigen::Index worst_joint = 0;
    const double jump = (q - path.back()).cwiseAbs().maxCoeff(&worst_joint);
    if (jump > options.max_joint_jump) {
      std::ostringstream s;
      s.precision(3);
      s << "the straight move needs a joint jump (" << jump << " rad at joint " << worst_joint + 1 << ") at step " << i
        << " of " << n;
      why = s.str();
      return false;
    }
    if (world.in_collision(q, &why)) {
      why = "collision at step " + std::to_string(i) + " of " + std::to_string(n) + ": " + why;
      return false;
    }
    path.push_back(q);
  }
  if (end_at_steer && (path.back() - *steer).cwiseAbs().maxCoeff() > 0) {
    std::ostringstream s;
    s.precision(3);
    s << "the move ends in another arm configuration (" << (path.back() - *steer).cwiseAbs().maxCoeff()
      << " rad from the goal)";
    why = s.str();
    return false;
  }
  return true;
}

bool upright_transfer(const RobotCell& cell, CollisionWorld& world, const VecX& q_from, const VecX& q_to,
                      const HeldItem& held, const TransferOptions& options, std::vector<VecX>& path,
                      std::vector<std::size_t>& corners, std::string& why) {
  robot::Data data = robot::make_data(cell.model);
  const Pose X_from = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q_from);
  const Pose X_to = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q_to);
  const Eigen::Matrix3d R = X_to.linear() * X_from.linear().transpose();
  if (R(2, 2) < 1.0 - 1e-6) {
    why = "the end orientations differ by more than a turn about the vertical";
    return false;
  }
  const double yaw_short = std::atan2(R(1, 0), R(0, 0));
  // The held item's lowest point below the tool.
  double below = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(((c & 1) ? 0.5 : -0.5) * held.size.x(), ((c & 2) ? 0.5 : -0.5) * held.size.y(),
                      ((c & 4) ? 0.5 : -0.5) * held.size.z());
    below = std::max(below, -(X_from.linear() * (held.X_tip_item * corner)).z());
  }
  // Height: at least the ends' heights, and clear of the obstacles under the way.
  const Vec3 p0 = X_from.translation(), p1 = X_to.translation();
  double z = std::max(p0.z(), p1.z());
  const double grow = 0.5 * held.size.norm() + 0.05;
  const Eigen::Vector2d lo = (p0.head<2>().cwiseMin(p1.head<2>()).array() - grow).matrix();
  const Eigen::Vector2d hi = (p0.head<2>().cwiseMax(p1.head<2>()).array() + grow).matrix();
  for (const BoxObstacle& b : cell.cell.obstacles) {
    Eigen::Vector3d bmin = Vec3::Constant(1e300), bmax = Vec3::Constant(-1e300);
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner(((c & 1) ? 0.5 : -0.5) * b.size.x(), ((c & 2) ? 0.5 : -0.5) * b.size.y(),
                        ((c & 4) ? 0.5 : -0.5) * b.size.z());
      const Vec3 w = b.X_world_box * corner;
      bmin = bmin.cwiseMin(w);
      bmax = bmax.cwiseMax(w);
    }
    if (bmax.x() < lo.x() || bmin.x() > hi.x() || bmax.y() < lo.y() || bmin.y() > hi.y()) continue;
    z = std::max(z, bmax.z() + options.clearance + below);
  }
  std::vector<double> yaws = {yaw_short};
  if (std::abs(yaw_short) > 1e-9) yaws.push_back(yaw_short - std::copysign(2 * std::numbers::pi, yaw_short));
  std::string first_why;
  for (int t = 0; t <= options.raise_tries; ++t) {
    const double zt = z + t * options.raise_step;
    std::vector<VecX> up, across, down;
    Pose X_top = X_from;
    X_top.translation().z() = zt;
    if (!straight_tool_move(cell, world, X_from, X_top.translation(), 0.0, q_from, options.move, up, why)) {
      why = "up to the transfer height: " + why;
      if (first_why.empty()) first_why = why;
      continue;
    }
    for (const double yaw : yaws) {
      const Vec3 p_over(p1.x(), p1.y(), zt);
      if (!straight_tool_move(cell, world, X_top, p_over, yaw, up.back(), options.move, across, why)) {
        why = "across at the transfer height: " + why;
        if (first_why.empty()) first_why = why;
        continue;
      }
      Pose X_over = X_top;
      X_over.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * X_top.linear();
      X_over.translation() = p_over;
      if (!straight_tool_move(cell, world, X_over, p1, 0.0, across.back(), options.move, down, why, &q_to, true)) {
        why = "down to pre-place: " + why;
        if (first_why.empty()) first_why = why;
        continue;
      }
      path = up;
      corners = {path.size() - 1};
      path.insert(path.end(), across.begin() + 1, across.end());
      corners.push_back(path.size() - 1);
      path.insert(path.end(), down.begin() + 1, down.end());
      return true;
    }
  }
  why = first_why;
  return false;
}

TiltLimit::TiltLimit(const RobotCell& cell, const HeldPayload& payload, double max_tilt)
    : cell_(&cell), payload_(payload), max_tilt_(max_tilt), data_(robot::make_data(cell.model)) {}

double TiltLimit::tilt(const VecX& q) const {
  return item_tilt(cell_->cell.X_world_base * robot::forward_kinematics(cell_->model, data_, q), payload_);
}

}  // namespace robopack::motion
