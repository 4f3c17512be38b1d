#include "robopack/robot/numeric_ik.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace robopack::robot {

NumericIkWorkspace make_numeric_workspace(const Model& model, std::uint64_t seed) {
  const int n = model.nq();
  return NumericIkWorkspace{make_data(model), VecX::Zero(n), VecX::Zero(n), VecX::Zero(n),
                            Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n), std::mt19937_64(seed)};
}

bool numeric_ik(const Model& model, NumericIkWorkspace& ws, const Pose& X_base_tip, const VecX& seed, VecX& q,
                const NumericIkOptions& o, int* iterations) {
  const int n = model.nq();
  if (seed.size() != n) {
    throw Error("numeric_ik: seed has " + std::to_string(seed.size()) + " values, robot has " + std::to_string(n));
  }
  if (q.size() != n) q.resize(n);
  const double w = o.rotation_weight;
  auto lo = [&](int k) { return model.joints[static_cast<std::size_t>(k)].lower + o.limit_margin; };
  auto hi = [&](int k) { return model.joints[static_cast<std::size_t>(k)].upper - o.limit_margin; };
  // Weighted error of the configuration in ws.data (after forward_kinematics).
  Eigen::Matrix<double, 6, 1> e, e_try;
  auto error = [&](const VecX& x, Eigen::Matrix<double, 6, 1>& out) {
    out = pose_error(forward_kinematics(model, ws.data, x), X_base_tip);
    const bool done = out.head<3>().norm() < o.position_tolerance && out.tail<3>().norm() < o.orientation_tolerance;
    out.tail<3>() *= w;
    return done;
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> A;
  auto& J = ws.J;
  Eigen::Matrix<double, 6, 1> y;
  int used = 0;
  bool solved = false;
  for (int attempt = 0; used < o.max_iterations && !solved; ++attempt) {
    if (attempt == 0) {
      for (int k = 0; k < n; ++k) ws.q(k) = std::clamp(seed(k), lo(k), hi(k));
    } else {
      for (int k = 0; k < n; ++k) ws.q(k) = lo(k) + unit(ws.rng) * (hi(k) - lo(k));
    }
    solved = error(ws.q, e);
    double E = e.squaredNorm();
    double lambda = 1e-3;  // relative to the error (Sugihara): λ² = lambda · E + 1e-9
    // ws.data holds the kinematics of ws.q; the Jacobian is taken from it.
    const auto jacobian = [&] {
      compute_jacobian(model, ws.data);
      ws.data.J.bottomRows<3>() *= w;
      J = ws.data.J;
    };
    if (!solved) jacobian();
    for (int it = 0; it < o.attempt_iterations && used < o.max_iterations && !solved; ++it, ++used) {
      A.noalias() = J * J.transpose();
      A.diagonal().array() += lambda * E + 1e-9;
      y = A.ldlt().solve(e);
      ws.dq.noalias() = J.transpose() * y;
      const double m = ws.dq.cwiseAbs().maxCoeff();
      if (m > o.max_step) ws.dq *= o.max_step / m;
      for (int k = 0; k < n; ++k) ws.q_try(k) = std::clamp(ws.q(k) + ws.dq(k), lo(k), hi(k));
      const bool done = error(ws.q_try, e_try);
      const double E_try = e_try.squaredNorm();
      if (done || E_try < E) {
        ws.q.swap(ws.q_try);
        e = e_try;
        E = E_try;
        solved = done;
        lambda = std::max(lambda * 0.25, 1e-7);
        if (!solved) jacobian();
      } else {
        lambda *= 8.0;
        if (lambda > 1e4) break;  // stalled: restart
      }
    }
  }
  if (iterations) *iterations = used;
  if (solved) q = ws.q;
  return solved;
}

}  // namespace robopack::robot
