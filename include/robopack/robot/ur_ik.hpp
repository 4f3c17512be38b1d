#pragma once
/// @file
/// Closed-form inverse kinematics of 6-joint arms of the Universal Robots type: joints 2, 3
/// and 4 about parallel axes, the axes of joints 5 and 6 intersecting (an offset wrist: the
/// wrist is not spherical). Up to 8 solutions: shoulder left/right (joint 1), wrist up/down
/// (joint 5), elbow up/down (joint 3).
///
/// Sources: K. P. Hawkins, "Analytic inverse kinematics for the Universal Robots UR-5/UR-10
/// arms", Georgia Tech technical report, 2013 (the same decomposition, in DH parameters); here
/// written on the joint axes of the product-of-exponentials form, as in A. J. Elias, J. T. Wen,
/// "IK-Geo: unified robot inverse kinematics using subproblem decomposition", Mechanism and
/// Machine Theory 209 (2025), so that the URDF's joint frames need no DH conversion: joint 1 by
/// the invariance of the wrist point's height along the parallel axes, joint 5 by that of the
/// last axis' direction, joint 6 from the orientation, joints 3, 2, 4 in the plane of the
/// parallel axes (each a Paden-Kahan subproblem).

#include "robopack/robot/model.hpp"

#include <array>

namespace robopack::robot {

/// Up to 8 IK solutions of up to 7 joints (unused joints 0) and which of them are valid.
using IkSolutions = std::array<std::array<double, 7>, 8>;
using IkValid = std::array<bool, 8>;

/// The UR structure of a Model at q = 0, in the base frame (product of exponentials).
struct UrKinematics {
  std::array<Vec3, 6> axis{};   ///< Unit joint axes.
  std::array<Vec3, 6> point{};  ///< A point on each axis.
  Vec3 wrist = Vec3::Zero();    ///< The intersection of axes 5 and 6.
  Pose M = Pose::Identity();    ///< Tip pose at q = 0.
  std::array<double, 6> lower{};  ///< Position limits [rad].
  std::array<double, 6> upper{};  ///< Position limits [rad].
};

/// Extract the UR structure of `model`: 6 revolute joints, axes 2-4 parallel, axes 5 and 6
/// intersecting, axis 1 not parallel to axis 2. Throws robopack::Error saying which condition fails.
UrKinematics make_ur_kinematics(const Model& model);

/// The 8 solutions for `X_base_tip`, each joint taken as the 2π-equivalent nearest
/// `reference` (6 values) within the limits shrunk by `limit_margin`; `valid[b]` whether branch b
/// exists there (b = 4 shoulder + 2 wrist + elbow). Returns the number of valid solutions.
int ur_ik_all(const UrKinematics& kin, const Pose& X_base_tip, const double* reference, IkSolutions& out,
              IkValid& valid, double limit_margin = 0.0);

/// The valid solution nearest `seed` (size 6, max-norm of the joint differences). Writes q and
/// returns true, or returns false when the pose has none.
bool ur_ik(const UrKinematics& kin, const Pose& X_base_tip, const VecX& seed, VecX& q, double limit_margin = 0.0);

}  // namespace robopack::robot
