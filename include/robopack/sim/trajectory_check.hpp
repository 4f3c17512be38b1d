#pragma once
/// @file
/// Checking trajectories against the robot before they are executed (docs/validation.md):
/// finite values, joint position, velocity and acceleration limits of the arm's URDF,
/// continuity between samples, and the work they would cost the simulation. A trajectory that
/// fails is refused with an error naming the item, the joint and the time; nothing is run.

#include "robopack/core/order.hpp"
#include "robopack/sim/execute.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::sim {

/// The arm's joint limits the trajectories are checked against.
struct JointLimits {
  std::vector<std::string> names;  ///< URDF joint names.
  Eigen::VectorXd lower, upper;    ///< Position limits [rad].
  Eigen::VectorXd velocity;        ///< Velocity limits [rad/s].
  Eigen::VectorXd acceleration;    ///< Acceleration limits [rad/s^2] (the motion planner's: velocity x ratio).
};

/// The motion planner's joint acceleration limit as a multiple of the velocity limit
/// (motion::MotionOptions::acceleration_ratio's default) [1/s].
inline constexpr double kAccelerationRatio = 2.0;

/// The longest motion of one item a trajectory may hold [s] (the planner's take 5-20 s).
inline constexpr double kMaxItemDuration = 300.0;

/// The most simulation steps `execute` runs (with the speed override and settling): about
/// 40x the steps of a 20-item order at the default time step.
inline constexpr double kMaxExecuteSteps = 5e6;

/// The arm's limits from its URDF (the cell's robot_urdf), accelerations velocity x `ratio`.
JointLimits arm_joint_limits(const std::filesystem::path& robot_urdf, double ratio = kAccelerationRatio);

/// Check every trajectory: the joint count, finite values, t[0] = 0 and increasing times, a
/// duration of at most kMaxItemDuration, positions within the limits (1e-5 rad of rounding),
/// velocities |qd| and |dq/dt| between samples within the limits (5 % and 1e-4 rad/s slack),
/// accelerations over windows of at least 20 ms within 3x the limit, and the item being one
/// the plan packs. Throws robopack::Error "trajectory of item 'ID' (item K): joint NAME at
/// t = T s: ...".
void check_trajectories(const Order& order, const Plan& plan, const std::vector<ItemTrajectory>& trajectories,
                        const JointLimits& limits);

/// The simulation steps executing `trajectories` with `options` costs (durations / speed
/// override, the settling and the transport, over the time step). Throws robopack::Error if
/// it is above kMaxExecuteSteps, naming the options to change.
double execution_steps(const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& options);

}  // namespace robopack::sim
