#pragma once
/// @file
/// A general numerical inverse kinematics for any serial chain: damped least squares
/// (Levenberg-Marquardt) on the 6-D pose error, joints clamped to their limits, with seeded
/// random restarts.
///
/// Sources: C. W. Wampler, "Manipulator inverse kinematic solutions based on vector
/// formulations and damped least-squares methods", IEEE Trans. SMC 16(1), 1986; S. R. Buss,
/// "Introduction to inverse kinematics with Jacobian transpose, pseudoinverse and damped
/// least squares methods", 2004.

#include "robopack/robot/model.hpp"

#include <cstdint>
#include <random>

namespace robopack::robot {

/// Options of dls_ik().
struct DlsIkOptions {
  int max_iterations = 100;            ///< Iterations per attempt.
  int restarts = 30;                   ///< Random restarts after the attempt from the seed.
  double damping = 0.05;               ///< λ of (J Jᵀ + λ² I) [m].
  double max_step = 0.3;               ///< Largest joint change per iteration [rad].
  double position_tolerance = 1e-5;    ///< [m].
  double orientation_tolerance = 1e-4; ///< [rad].
  double rotation_weight = 0.3;        ///< Metres per radian in the error norm.
};

/// The workspace of dls_ik(): kinematics data, matrices and the restart generator.
struct DlsIkWorkspace {
  Data data;                                   ///< Kinematics workspace.
  Eigen::Matrix<double, 6, 6> A;               ///< J Jᵀ + λ² I.
  Eigen::Matrix<double, 6, 1> e;               ///< Pose error.
  Eigen::Matrix<double, 6, 1> y;               ///< (J Jᵀ + λ² I)⁻¹ e.
  VecX dq;                                     ///< Joint step.
  VecX q;                                      ///< Current iterate.
  std::mt19937_64 rng;                         ///< Restart sampler.
};

/// A workspace for `model` whose restarts are drawn from a generator seeded with `seed`.
DlsIkWorkspace make_dls_workspace(const Model& model, std::uint64_t seed);

/// Solve for tip pose `X_base_tip` starting at `seed` (size nq), then from random
/// configurations within the limits. Writes q and returns true on convergence within the
/// tolerances; allocates nothing once q has size nq.
bool dls_ik(const Model& model, DlsIkWorkspace& ws, const Pose& X_base_tip, const VecX& seed,
            VecX& q, const DlsIkOptions& options = {});

}  // namespace robopack::robot
