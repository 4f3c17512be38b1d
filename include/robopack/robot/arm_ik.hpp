#pragma once
/// @file
/// The inverse kinematics of an arm, whichever solver its structure allows: the analytical
/// S-R-S solver (7 joints, iiwa type; the arm angle ψ its redundancy), the closed-form UR
/// solver (6 joints, three parallel axes and an offset wrist; no redundancy), or the general
/// numerical solver (any chain). make_arm_ik() picks the first that fits unless told.

#include "robopack/robot/ik_solver.hpp"
#include "robopack/robot/model.hpp"
#include "robopack/robot/numeric_ik.hpp"
#include "robopack/robot/srs_ik.hpp"
#include "robopack/robot/ur_ik.hpp"

#include <string>
#include <string_view>

namespace robopack::robot {

/// Options of ArmIk::solve().
struct ArmIkOptions {
  int coarse_samples = 36;    ///< S-R-S: ψ grid searched first.
  int fine_samples = 720;     ///< S-R-S: ψ grid when the coarse grid finds nothing.
  double limit_margin = 0.0;  ///< Solutions stay this far inside the joint limits [rad].
};

/// An arm's IK: the solver and its structure.
struct ArmIk {
  IkSolver solver = IkSolver::Srs;  ///< Srs, Ur or Numeric (never Auto).
  SrsKinematics srs;                ///< Solver Srs.
  UrKinematics ur;                  ///< Solver Ur.
  Model model;                      ///< The arm (Numeric; the joint count for all).
  std::string why_numeric;          ///< With Auto, why the analytical solvers did not fit.

  /// Joints of the arm.
  int nq() const { return model.nq(); }
  /// Whether the solutions form a one-parameter family at a pose (the S-R-S arm angle).
  bool redundant() const { return solver == IkSolver::Srs; }

  /// The limit-respecting solution nearest `seed` for `X_base_tip` (base frame). Numeric: from
  /// the seed, then seeded restarts (generator seeded from the pose, so that the answer depends
  /// only on the arguments).
  bool solve(const Pose& X_base_tip, const VecX& seed, VecX& q, const ArmIkOptions& options = {}) const;

  /// The branches at the `n` redundancy values `psi` (S-R-S: arm angles; others: ignored, every
  /// entry the same): out[i][b], valid[i][b]; joints taken nearest `reference` where the solver
  /// lets them wrap (UR). Numeric: one branch, the solution nearest `reference`. Returns false when
  /// no branch is valid at any entry.
  bool branches(const Pose& X_base_tip, const double* psi, int n, const VecX& reference, IkSolutions* out,
                IkValid* valid, double limit_margin = 0.0) const;

  /// The redundancy value of q (S-R-S: arm_angle(); others 0).
  double redundancy(const VecX& q) const;
};

/// The IK of `model` (arm with its tool, tip = tool centre point): `prefer` Auto tries S-R-S,
/// then UR, then takes the numerical solver; a named analytical solver that does not fit
/// throws robopack::Error saying why.
ArmIk make_arm_ik(const Model& model, IkSolver prefer = IkSolver::Auto);

}  // namespace robopack::robot
