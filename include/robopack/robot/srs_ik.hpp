#pragma once
/// @file
/// Analytical inverse kinematics of 7-joint spherical-shoulder / revolute-elbow /
/// spherical-wrist (S-R-S) arms such as the KUKA LBR iiwa, parametrised by the arm angle ψ
/// (the rotation of the elbow about the shoulder-wrist line).
///
/// Source: C. Faria, F. Ferreira, W. Erlhagen, S. Monteiro, E. Bicho, "Position-based
/// kinematics for 7-DoF serial manipulators with global configuration control, joint limit
/// and singularity avoidance", Mechanism and Machine Theory 121 (2018) 317-334. As there,
/// the shoulder and wrist rotations are written R = A sin ψ + B cos ψ + C, so that every ψ
/// costs a few multiplications and atan2 calls, and the 8 global configurations (signs of
/// joints 2, 4, 6) are enumerated. Unlike the paper, the feasible ψ intervals are not derived
/// in closed form: ψ is searched outward from the seed's arm angle on a coarse and then a
/// fine grid, and the solution nearest the seed that respects the joint limits is returned.

#include "robopack/robot/model.hpp"

#include <array>

namespace robopack::robot {

/// The S-R-S structure of a Model, extracted by make_srs_kinematics().
struct SrsKinematics {
  double d_bs = 0.0;  ///< Base origin to shoulder centre, along base z [m].
  double d_se = 0.0;  ///< Shoulder to elbow [m].
  double d_ew = 0.0;  ///< Elbow to wrist centre [m].
  double d_w7 = 0.0;  ///< Wrist centre to joint 7's frame, along its z [m].
  Pose X_7_tip = Pose::Identity();  ///< Tip in the frame of joint 7 (after its rotation).
  std::array<double, 7> sign{};     ///< +1 / -1: joint k's axis is sign * (z, y, z, y, z, y, z)[k].
  std::array<double, 7> lower{};    ///< Position limits [rad].
  std::array<double, 7> upper{};    ///< Position limits [rad].
};

/// Extract the S-R-S structure of `model`: 7 joints with axes ±z, ±y, ±z, ±y, ±z, ±y, ±z,
/// joint frames offset only along z without rotation. Throws robopack::Error naming the
/// joint that breaks the pattern.
SrsKinematics make_srs_kinematics(const Model& model);

/// Options of srs_ik().
struct SrsIkOptions {
  int coarse_samples = 36;   ///< ψ grid over [-π, π) searched first.
  int fine_samples = 720;    ///< ψ grid searched when the coarse grid finds nothing.
  double limit_margin = 0.0; ///< Solutions must stay this far inside the joint limits [rad].
};

/// Up to 8 solutions (the global configurations) for tip pose `X_base_tip` at arm angle
/// `psi`, written to `out`; `valid[i]` tells whether solution i exists and respects the
/// limits (shrunk by `limit_margin`). Returns the number of valid solutions.
int srs_ik_at_arm_angle(const SrsKinematics& kin, const Pose& X_base_tip, double psi,
                        std::array<std::array<double, 7>, 8>& out, std::array<bool, 8>& valid,
                        double limit_margin = 0.0);

/// srs_ik_at_arm_angle() at the `n` arm angles `psi[0..n)` for one pose, the ψ-independent
/// part computed once: out[i] and valid[i] for psi[i]. Returns false (all invalid) when the
/// wrist centre is out of reach.
bool srs_ik_at_arm_angles(const SrsKinematics& kin, const Pose& X_base_tip, const double* psi, int n,
                          std::array<std::array<double, 7>, 8>* out, std::array<bool, 8>* valid,
                          double limit_margin = 0.0);

/// The arm angle of configuration q (size 7) [rad], in (-π, π]: 0 when the elbow lies in the
/// plane the arm has with joint 3 at zero.
double arm_angle(const SrsKinematics& kin, const VecX& q);

/// Solve for `X_base_tip`: the joint-limit-respecting solution nearest `seed` (size 7) found
/// by searching ψ outward from arm_angle(seed). Writes q (resized to 7 once) and returns
/// true, or returns false when the grid finds no solution. Allocates nothing when q has size 7.
bool srs_ik(const SrsKinematics& kin, const Pose& X_base_tip, const VecX& seed, VecX& q,
            const SrsIkOptions& options = {});

}  // namespace robopack::robot
