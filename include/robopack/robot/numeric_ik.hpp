#pragma once
/// @file
/// The general numerical inverse kinematics, the default for an arm nobody wrote a solver for:
/// Levenberg-Marquardt on the weighted 6-D pose error with an adaptive damping (a step that
/// does not lower the error is rejected and the damping raised, an accepted one lowers it),
/// joints clamped to their limits, and seeded random restarts when an attempt stalls, as
/// TRAC-IK restarts its Newton solver (P. Beeson, B. Ames, "TRAC-IK: an open-source library
/// for improved solving of generic inverse kinematics", Humanoids 2015). Budgets count
/// iterations, not time.
///
/// Sources: K. Levenberg (1944), D. Marquardt (1963); T. Sugihara, "Solvability-unconcerned
/// inverse kinematics by the Levenberg-Marquardt method", IEEE T-RO 27(5), 2011 (the damping
/// scaled by the error).

#include "robopack/robot/model.hpp"

#include <cstdint>
#include <random>

namespace robopack::robot {

/// Options of numeric_ik().
struct NumericIkOptions {
  int attempt_iterations = 40;          ///< Iterations of one attempt before a restart.
  int max_iterations = 1500;            ///< Iterations over all attempts (the budget).
  double position_tolerance = 1e-5;     ///< [m].
  double orientation_tolerance = 1e-4;  ///< [rad].
  double rotation_weight = 0.3;         ///< Metres per radian in the error norm.
  double max_step = 0.5;                ///< Largest joint change per iteration [rad].
  double limit_margin = 0.0;            ///< Solutions stay this far inside the joint limits [rad].
};

/// The workspace of numeric_ik(): kinematics data, matrices and the restart generator.
struct NumericIkWorkspace {
  Data data;
  VecX q, q_try, dq;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;  ///< Weighted Jacobian of q.
  std::mt19937_64 rng;
};

/// A workspace for `model` whose restarts are drawn from a generator seeded with `seed`.
NumericIkWorkspace make_numeric_workspace(const Model& model, std::uint64_t seed);

/// Solve for `X_base_tip` from `seed` (size nq), then from random configurations within the
/// limits. Writes q and returns true when the error is within the tolerances; allocates nothing
/// once q has size nq. `iterations` (optional) receives the iterations spent.
bool numeric_ik(const Model& model, NumericIkWorkspace& ws, const Pose& X_base_tip, const VecX& seed, VecX& q,
                const NumericIkOptions& options = {}, int* iterations = nullptr);

}  // namespace robopack::robot
