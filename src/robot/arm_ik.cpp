#include "robopack/robot/arm_ik.hpp"

#include "robopack/core/error.hpp"

#include <cstring>

namespace robopack::robot {

ArmIk make_arm_ik(const Model& model, IkSolver prefer) {
  ArmIk ik;
  ik.model = model;
  if (prefer == IkSolver::Srs || prefer == IkSolver::Auto) {
    try {
      ik.srs = make_srs_kinematics(model);
      ik.solver = IkSolver::Srs;
      return ik;
    } catch (const Error& e) {
      if (prefer == IkSolver::Srs) throw;
      ik.why_numeric = std::string("S-R-S: ") + e.what();
    }
  }
  if (prefer == IkSolver::Ur || prefer == IkSolver::Auto) {
    try {
      ik.ur = make_ur_kinematics(model);
      ik.solver = IkSolver::Ur;
      ik.why_numeric.clear();
      return ik;
    } catch (const Error& e) {
      if (prefer == IkSolver::Ur) throw;
      ik.why_numeric += std::string("; UR: ") + e.what();
    }
  }
  ik.solver = IkSolver::Numeric;
  return ik;
}

namespace {

// A generator seed from the pose's bits: the numeric solver's restarts depend on the arguments only.
std::uint64_t pose_seed(const Pose& X) {
  std::uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < 12; ++i) {
    const double v = X.matrix()(i % 3, i / 3);
    std::uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    h ^= b + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  }
  return h;
}

}  // namespace

bool ArmIk::solve(const Pose& X_base_tip, const VecX& seed, VecX& q, const ArmIkOptions& options) const {
  switch (solver) {
    case IkSolver::Srs: {
      SrsIkOptions o;
      o.coarse_samples = options.coarse_samples;
      o.fine_samples = options.fine_samples;
      o.limit_margin = options.limit_margin;
      return srs_ik(srs, X_base_tip, seed, q, o);
    }
    case IkSolver::Ur:
      return ur_ik(ur, X_base_tip, seed, q, options.limit_margin);
    default: {
      thread_local NumericIkWorkspace ws;
      if (ws.q.size() != model.nq()) ws = make_numeric_workspace(model, 0);
      ws.rng.seed(pose_seed(X_base_tip));
      NumericIkOptions o;
      o.limit_margin = options.limit_margin;
      return numeric_ik(model, ws, X_base_tip, seed, q, o);
    }
  }
}

bool ArmIk::branches(const Pose& X_base_tip, const double* psi, int n, const VecX& reference, IkSolutions* out,
                     IkValid* valid, double limit_margin) const {
  if (solver == IkSolver::Srs) return srs_ik_at_arm_angles(srs, X_base_tip, psi, n, out, valid, limit_margin);
  bool any = false;
  if (solver == IkSolver::Ur) {
    if (n > 0) any = ur_ik_all(ur, X_base_tip, reference.data(), out[0], valid[0], limit_margin) > 0;
  } else if (n > 0) {
    VecX q;
    ArmIkOptions o;
    o.limit_margin = limit_margin;
    valid[0].fill(false);
    out[0] = {};
    if (solve(X_base_tip, reference, q, o)) {
      for (int k = 0; k < q.size(); ++k) out[0][0][static_cast<std::size_t>(k)] = q(k);
      valid[0][0] = any = true;
    }
  }
  for (int i = 1; i < n; ++i) out[i] = out[0], valid[i] = valid[0];
  return any;
}

double ArmIk::redundancy(const VecX& q) const { return solver == IkSolver::Srs ? arm_angle(srs, q) : 0.0; }

}  // namespace robopack::robot
