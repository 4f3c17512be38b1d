#pragma once
/// @file
/// Forward kinematics and the geometric Jacobian of a serial chain (robot::Model). Free
/// functions that write into a robot::Data workspace and allocate nothing.

#include "robopack/robot/model.hpp"

namespace robopack::robot {

/// Rotation of joint `joint` by angle `q` [rad] about its axis (a pure rotation).
Pose joint_motion(const Joint& joint, double q);

/// Fill data.X_base_link, data.X_base_joint and data.X_base_tip for configuration q
/// (size model.nq()). Returns data.X_base_tip.
const Pose& forward_kinematics(const Model& model, Data& data, const VecX& q);

/// Fill data.J with the tip's geometric Jacobian in the base frame (rows: linear velocity of
/// the tip origin, then angular velocity) from the poses of the last forward_kinematics().
void compute_jacobian(const Model& model, Data& data);

/// Orientation and position error of `X_current` with respect to `X_target`, in the base
/// frame: (p_target - p_current, rotation vector of R_target R_current^T).
Eigen::Matrix<double, 6, 1> pose_error(const Pose& X_current, const Pose& X_target);

}  // namespace robopack::robot
