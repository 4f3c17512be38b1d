#include "robopack/robot/dls_ik.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace robopack::robot {

DlsIkWorkspace make_dls_workspace(const Model& model, std::uint64_t seed) {
  DlsIkWorkspace ws{make_data(model), {}, {}, {}, VecX::Zero(model.nq()), VecX::Zero(model.nq()),
                    std::mt19937_64(seed)};
  return ws;
}

bool dls_ik(const Model& model, DlsIkWorkspace& ws, const Pose& X_base_tip, const VecX& seed,
            VecX& q, const DlsIkOptions& options) {
  const int n = model.nq();
  if (seed.size() != n) {
    throw Error("dls_ik: seed has " + std::to_string(seed.size()) + " values, robot has " + std::to_string(n));
  }
  if (q.size() != n) q.resize(n);
  const double w = options.rotation_weight;
  const double lambda2 = options.damping * options.damping;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    if (attempt == 0) {
      ws.q = seed;
    } else {
      for (int k = 0; k < n; ++k) {
        ws.q(k) = model.joints[k].lower + unit(ws.rng) * (model.joints[k].upper - model.joints[k].lower);
      }
    }
    for (int it = 0; it < options.max_iterations; ++it) {
      forward_kinematics(model, ws.data, ws.q);
      ws.e = pose_error(ws.data.X_base_tip, X_base_tip);
      if (ws.e.head<3>().norm() < options.position_tolerance &&
          ws.e.tail<3>().norm() < options.orientation_tolerance) {
        q = ws.q;
        return true;
      }
      compute_jacobian(model, ws.data);
      // Weighted rows: rotation errors count w metres per radian.
      ws.data.J.bottomRows<3>() *= w;
      ws.e.tail<3>() *= w;
      ws.A.noalias() = ws.data.J * ws.data.J.transpose();
      ws.A.diagonal().array() += lambda2;
      ws.y = ws.A.ldlt().solve(ws.e);
      ws.dq.noalias() = ws.data.J.transpose() * ws.y;
      const double m = ws.dq.cwiseAbs().maxCoeff();
      if (m > options.max_step) ws.dq *= options.max_step / m;
      ws.q += ws.dq;
      for (int k = 0; k < n; ++k) ws.q(k) = std::clamp(ws.q(k), model.joints[k].lower, model.joints[k].upper);
    }
  }
  return false;
}

}  // namespace robopack::robot
