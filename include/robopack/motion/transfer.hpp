#pragma once
/// @file
/// Straight tool moves and the upright transfer of a held item.
///
/// straight_tool_move(): the tool's position moves on a line and its orientation turns only
/// about the world's vertical axis (by a given yaw), with the analytical IK (robot::srs_ik)
/// solved every `step` metres / `yaw_step` radians, seeded by the previous step; joint jumps
/// above `max_joint_jump` are rejected and every configuration is collision-checked (with
/// whatever the world holds).
///
/// ik_path(): a continuous joint path through a sequence of tool poses, searched over the
/// arm angle and the global configurations (dynamic programming), so that it ends in a given
/// configuration.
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
/// by `yaw` about the world's z axis on the way. `path` starts with q_from. Returns false with
/// `why` when IK fails, a joint jumps or a step collides.
bool straight_tool_move(const RobotCell& cell, CollisionWorld& world, const Pose& X_from, const Vec3& p_to, double yaw,
                        const VecX& q_from, const StraightMoveOptions& options, std::vector<VecX>& path,
                        std::string& why);

/// Options of ik_path().
struct IkPathOptions {
  int arm_angle_samples = 144;  ///< Arm-angle grid per turn (through q_from's); ψ moves at most one grid step per pose.
  double max_joint_jump = 0.1;  ///< Largest joint change between consecutive poses [rad].
  int collision_retries = 1;    ///< A colliding configuration is excluded and the search repeated this many times.
  int smoothing_window = 12;    ///< The grid path's arm angle is averaged over ± this many poses (0: not smoothed).
};

/// Outcome of ik_path().
enum class IkPathResult {
  AtGoal,     ///< A collision-free path ending in q_to.
  Elsewhere,  ///< A collision-free path ending in another solution at the last pose (or no q_to given).
  None,       ///< No joint path within the jump limit (or q_to collides).
  Collision,  ///< Paths exist but collide (after the retries).
};

/// A joint path through the tool poses `X_world_tips` (in order; the last is the goal pose)
/// from `q_from`, the analytical IK's at every pose: by dynamic programming over poses × arm
/// angles ψ (a grid through q_from's, ψ changing by at most one grid step per pose) × the 8
/// global configurations, consecutive configurations within max_joint_jump of each other,
/// joint-space length least; the arm angle of the result is then smoothed (a moving average,
/// solved again on the same configurations, kept only if it stays within the limits), since a
/// staircase arm angle makes the joint velocity turn at every stair. The configuration may thus change branch or arm angle wherever
/// that keeps the path continuous (the seeded IK's nearest solution may run into a joint limit
/// further on). With `q_to`, the path ends in q_to when it can (AtGoal), else in the cheapest
/// solution at the last pose (Elsewhere). Every configuration of the result is
/// collision-checked; a colliding one is excluded and the search repeated (collision_retries).
/// `path` starts with q_from and has one configuration per pose after it.
IkPathResult ik_path(const RobotCell& cell, CollisionWorld& world, const std::vector<Pose>& X_world_tips,
                     const VecX& q_from, const VecX* q_to, const IkPathOptions& options, std::vector<VecX>& path,
                     std::string& why);

/// Options of upright_transfer().
struct TransferOptions {
  StraightMoveOptions move;       ///< Steps.
  double clearance = 0.03;        ///< The held item's lowest point this far above the obstacles under the way [m].
  double raise_step = 0.05;       ///< When a step collides, the transfer height is raised by this [m] ...
  int raise_tries = 2;            ///< ... up to this many times.
  int arm_angle_samples = 144;    ///< ik_path()'s arm-angle grid.
  int collision_retries = 1;      ///< ik_path()'s retries.
  bool allow_other_end = false;   ///< If no way ends in q_to, return one ending in another solution at q_to's pose.
  int refine_tries = 1;           ///< Where ik_path() finds no way at all, the poses are halved in spacing this many times.
};

/// The upright transfer from configuration `q_from` to `q_to` (tool poses from forward
/// kinematics; q_to's tool orientation must be q_from's turned about the vertical), with the
/// held item `held` (already set in `world`, which checks every step): the tool poses of the
/// way up, across and down, 5 mm / yaw_step apart, solved by ik_path(). Tries the shorter turn
/// of the yaw first, then the longer. `path` starts with q_from and ends with q_to (with
/// allow_other_end, possibly another configuration at q_to's tool pose); `corners` receives
/// the indices of its two corners (top of the way up, top of the way down), where the motion
/// must come to rest.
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
