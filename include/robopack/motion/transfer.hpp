#pragma once
/// @file
/// Straight tool moves and the upright transfer of a held item.
///
/// straight_tool_move(): the tool's position moves on a line and its orientation turns only
/// about the world's vertical axis (by a given yaw), with the analytical IK (robot::srs_ik)
/// solved every `step` metres / `yaw_step` radians, seeded by the previous step; joint jumps
/// above `max_joint_jump` are rejected and every configuration is collision-checked (with
/// whatever the world holds). With a goal configuration, the arm angle ψ is interpolated
/// towards the goal's (robot::srs_ik_at_arm_angle, the solution nearest the previous step)
/// so that the move ends in that very configuration.
///
/// upright_transfer(): from pre-pick up to a transfer height, a horizontal move at that height
/// to above pre-place with the yaw turned about the cup axis, then down to pre-place: the held
/// item never tilts (the tool's orientation only turns about the vertical), so a top grasp's cup
/// axis stays vertical. The transfer height clears the pre-pick and pre-place heights (pre-place
/// already clears the rim and the placed items) and the cell's obstacles under the way; if
/// a step collides it is raised in steps.

#include "robopack/motion/cell.hpp"
#include "robopack/motion/collision.hpp"
#include "robopack/motion/suction.hpp"

#include <string>
#include <vector>

namespace robopack::motion {

/// Step sizes of straight tool moves.
struct StraightMoveOptions {
  double step = 0.005;          ///< Largest tool translation between IK solutions [m].
  double yaw_step = 0.035;      ///< Largest tool turn about the vertical between IK solutions [rad].
  double max_joint_jump = 0.1;  ///< Largest joint change between steps [rad].
};

/// A straight tool move from `X_from` (at `q_from`) to position `p_to`, the orientation turned
/// by `yaw` about the world's z axis on the way. `path` starts with q_from. With `steer`, the
/// arm angle moves towards steer's on the way; with `end_at_steer` too, the move must end in
/// `steer` (within max_joint_jump of the step before; the last vertex is then steer itself).
/// Returns false with `why` when IK fails, a joint jumps, a step collides or the move ends in
/// another configuration than required.
bool straight_tool_move(const RobotCell& cell, CollisionWorld& world, const Pose& X_from, const Vec3& p_to, double yaw,
                        const VecX& q_from, const StraightMoveOptions& options, std::vector<VecX>& path,
                        std::string& why, const VecX* steer = nullptr, bool end_at_steer = false);

/// Options of upright_transfer().
struct TransferOptions {
  StraightMoveOptions move;       ///< Steps.
  double clearance = 0.03;        ///< The held item's lowest point this far above the obstacles under the way [m].
  double raise_step = 0.05;       ///< When a step collides, the transfer height is raised by this [m] ...
  int raise_tries = 2;            ///< ... up to this many times.
};

/// The upright transfer from configuration `q_from` to `q_to` (tool poses from forward
/// kinematics; q_to's tool orientation must be q_from's turned about the vertical), with the
/// held item `held` (already set in `world`, which checks every step). Tries the shorter turn
/// of the yaw first, then the longer. `path` starts with q_from and ends with q_to; `corners`
/// receives the indices of its two corners (top of the way up, top of the way down), where the
/// motion must come to rest.
bool upright_transfer(const RobotCell& cell, CollisionWorld& world, const VecX& q_from, const VecX& q_to,
                      const HeldItem& held, const TransferOptions& options, std::vector<VecX>& path,
                      std::vector<std::size_t>& corners, std::string& why);

/// Whether configurations keep the held item within a tilt of upright (item_tilt()).
class TiltLimit {
 public:
  TiltLimit(const RobotCell& cell, const HeldPayload& payload, double max_tilt);
  /// item_tilt() at q [rad].
  double tilt(const VecX& q) const;
  /// tilt(q) <= max_tilt.
  bool ok(const VecX& q) const { return tilt(q) <= max_tilt_; }

 private:
  const RobotCell* cell_;
  HeldPayload payload_;
  double max_tilt_;
  mutable robot::Data data_;
};

}  // namespace robopack::motion
