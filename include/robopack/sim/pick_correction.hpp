#pragma once
/// @file
/// Grasping at the measured pick pose (docs/execute.md, "Perception at the pick station"):
/// the cell's camera measures where the item really sits at the pick station, and the
/// robot's planned joint trajectory is corrected so that the tool meets the item where it
/// was measured. The correction is a small rigid motion of the tool, constant in the tool
/// frame (X_tool → X_tool · C), ramped in smoothly before the grasp, held through the grasp
/// and the start of the lift, and ramped out again by the end of the lift: the item leaves the
/// pick station held as the plan assumed, and the transfer and the descent into the box are
/// the planned ones. Each corrected sample is solved on the arm's kinematics (Newton steps
/// with the damped least-squares inverse of the geometric Jacobian, from the planned
/// configuration), so the correction is exact to the solver's tolerance, not a first-order
/// guess; its residual is reported.

#include "robopack/sim/execute.hpp"

#include <Eigen/Core>

#include <functional>
#include <optional>

namespace robopack::sim {

/// Tool pose X (world) and its geometric Jacobian J (6 × joints; linear velocity of the
/// tool origin first, then angular velocity, world frame) at joint configuration q.
using ToolKinematicsFn =
    std::function<void(const Eigen::VectorXd& q, Pose3& X, Eigen::Matrix<double, 6, Eigen::Dynamic>& J)>;

/// When the correction applies: 0 before `in_start`, a smooth (quintic, zero velocity and
/// acceleration at both ends) rise to 1 at `in_end`, 1 until `out_start`, a smooth fall to 0
/// at `out_end`, 0 after [s, item time]. in_start <= in_end <= out_start <= out_end.
struct CorrectionRamp {
  double in_start = 0.0;
  double in_end = 0.0;
  double out_start = 0.0;
  double out_end = 0.0;

  /// The share of the correction applied at time t, in [0, 1].
  double at(double t) const;
};

/// The ramp for a grasp at the measured pose on a trajectory with the executor's phases
/// (mark_phases()): in during the approach (if it lasts at least 0.5 s; else until halfway
/// down the pick descent), held through the grasp and the first quarter of the lift, out by
/// the end of the lift (a lift under 0.2 s: held through it, out during the transfer).
/// Empty if the trajectory lacks these phases (then it cannot be corrected).
std::optional<CorrectionRamp> pick_correction_ramp(const ItemTrajectory& trajectory);

/// The correction of the tool, in its own frame, that makes a grasp planned for an item at
/// `X_world_item_nominal` meet the item at `X_world_item_measured` (both the item's pose at
/// the pick station), for the planned tool pose at the grasp `X_world_tool_grasp`:
/// C = X_tool⁻¹ · (X_measured · X_nominal⁻¹) · X_tool.
Pose3 pick_correction(const Pose3& X_world_tool_grasp, const Pose3& X_world_item_nominal,
                      const Pose3& X_world_item_measured);

/// A trajectory corrected by pick_correction_tool_path().
struct CorrectedTrajectory {
  ItemTrajectory trajectory;         ///< Same times and phases; q and q̇ corrected.
  double max_position_residual = 0;  ///< Largest |p(q) − p_target| over the corrected samples [m].
  double max_angle_residual = 0;     ///< Largest rotation angle between R(q) and R_target [rad].
  double max_joint_change = 0;       ///< Largest |Δq| of a joint [rad].
};

/// Correct every sample of `trajectory` so that its tool pose is X(q) · C^s, s = ramp.at(t)
/// (C^s: the rotation angle and the translation of C scaled by s). Each sample is solved
/// by Newton steps from its planned configuration (at most 8, until the residual is below
/// 1e-9 m and 1e-9 rad); velocities get the time derivative of the correction (central
/// differences over the samples). Joint limits `lower`/`upper` (empty: none) are enforced
/// by clamping. Throws robopack::Error on sizes that do not match.
CorrectedTrajectory correct_tool_path(const ItemTrajectory& trajectory, const Pose3& C, const CorrectionRamp& ramp,
                                      const ToolKinematicsFn& kinematics, const Eigen::VectorXd& lower = {},
                                      const Eigen::VectorXd& upper = {});

}  // namespace robopack::sim
