#include "robopack/motion/timing.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robopack::motion {
namespace {

// Speed profile of one piece of length L from speed w0 to w1 with speed limit v and acceleration
// limit a: accelerate, cruise, decelerate (w0, w1 <= v and reachable from each other within L).
struct Piece {
  double L = 0, w0 = 0, w1 = 0, a = 0, p = 0, ta = 0, tc = 0, T = 0;
  Piece(double L_, double w0_, double w1_, double v, double a_) : L(L_), w0(w0_), w1(w1_), a(a_) {
    p = std::min(v, std::sqrt(0.5 * (w0 * w0 + w1 * w1) + a * L));
    p = std::max({p, w0, w1});
    ta = (p - w0) / a;
    const double td = (p - w1) / a;
    const double s_ramps = (p * p - w0 * w0) / (2 * a) + (p * p - w1 * w1) / (2 * a);
    tc = p > 0 ? std::max(0.0, L - s_ramps) / p : 0.0;
    T = ta + tc + td;
  }
  // Arc length from the piece's start and speed at time t in [0, T].
  void at(double t, double& s, double& sd) const {
    t = std::clamp(t, 0.0, T);
    if (t < ta) {
      s = w0 * t + 0.5 * a * t * t;
      sd = w0 + a * t;
    } else if (t < ta + tc) {
      s = (p * p - w0 * w0) / (2 * a) + p * (t - ta);
      sd = p;
    } else {
      const double r = T - t;
      s = L - (w1 * r + 0.5 * a * r * r);
      sd = w1 + a * r;
    }
    s = std::clamp(s, 0.0, L);
  }
};

// Time-parameterise path[first..last] with one profile: at rest at both ends, within the path
// speed and acceleration bounds, and slow enough at each inner vertex that no joint's velocity
// changes there by more than its acceleration limit gives in one sample period dt (the
// direction change of the polyline is an instantaneous velocity change, which the samples spread
// over one period), nor faster than the curvature of the vertex allows (sd² |Δu_j| / ℓ <= a_j
// over the mean length ℓ of its two pieces, for vertices closer together than one period).
double one_profile(const std::vector<VecX>& path, std::size_t first, std::size_t last, const VecX& v_max,
                   const VecX& a_max, double t0, double dt, std::vector<TrajectoryPoint>& out) {
  const int n = static_cast<int>(path[first].size());
  // The pieces of positive length, with their unit directions.
  std::vector<std::size_t> from;  // start vertex of each piece (it ends at the next vertex)
  std::vector<double> len;
  std::vector<VecX> dir;
  double v = std::numeric_limits<double>::infinity(), a = v;
  for (std::size_t i = first; i < last; ++i) {
    const VecX d = path[i + 1] - path[i];
    const double l = d.norm();
    if (l <= 0) continue;
    from.push_back(i);
    len.push_back(l);
    dir.push_back(d / l);
    for (int k = 0; k < n; ++k) {
      const double u = std::abs(d(k)) / l;
      if (u > 1e-12) {
        v = std::min(v, v_max(k) / u);
        a = std::min(a, a_max(k) / u);
      }
    }
  }
  const std::size_t m = len.size();
  if (m == 0) return 0.0;
  // Vertex speeds: the caps, then the largest speeds reachable forward and backward.
  std::vector<double> w(m + 1, 0.0);  // at rest at both ends
  for (std::size_t k = 1; k < m; ++k) {
    w[k] = v;
    const double ell = 0.5 * (len[k - 1] + len[k]);
    for (int j = 0; j < n; ++j) {
      const double du = std::abs(dir[k](j) - dir[k - 1](j));
      if (du > 1e-12) w[k] = std::min({w[k], a_max(j) * dt / du, std::sqrt(a_max(j) * ell / du)});
    }
  }
  for (std::size_t k = 0; k < m; ++k) w[k + 1] = std::min(w[k + 1], std::sqrt(w[k] * w[k] + 2 * a * len[k]));
  for (std::size_t k = m; k-- > 0;) w[k] = std::min(w[k], std::sqrt(w[k + 1] * w[k + 1] + 2 * a * len[k]));
  std::vector<Piece> pieces;
  std::vector<double> start(m + 1, 0.0);  // start time of each piece; start[m]: the end
  for (std::size_t k = 0; k < m; ++k) {
    pieces.emplace_back(len[k], w[k], w[k + 1], v, a);
    start[k + 1] = start[k] + pieces.back().T;
  }
  const double T = start[m];
  const int steps = std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
  std::size_t k = 0;
  for (int i = 1; i <= steps; ++i) {
    const double t = std::min(T, i * dt);
    while (k + 1 < m && start[k + 1] <= t) ++k;
    double s = 0, sd = 0;
    pieces[k].at(t - start[k], s, sd);
    TrajectoryPoint p;
    p.t = t0 + t;
    p.q = i == steps ? path[last] : VecX(path[from[k]] + (s / len[k]) * (path[from[k] + 1] - path[from[k]]));
    p.qd = i == steps ? VecX::Zero(n) : VecX(dir[k] * sd);
    out.push_back(std::move(p));
  }
  return T;
}

}  // namespace

double time_parameterize(const std::vector<VecX>& path, const VecX& v_max, const VecX& a_max,
                         bool stop_at_vertices, double t0, double dt, std::vector<TrajectoryPoint>& out) {
  if (path.empty()) throw Error("time_parameterize: path is empty");
  const auto n = path.front().size();
  if (v_max.size() != n || a_max.size() != n) throw Error("time_parameterize: limits do not match the path's joints");
  if (!(v_max.minCoeff() > 0)) throw Error("time_parameterize: velocity limits must be > 0");
  if (!(a_max.minCoeff() > 0)) throw Error("time_parameterize: acceleration limits must be > 0");
  if (!(dt > 0)) throw Error("time_parameterize: dt must be > 0, got " + std::to_string(dt));
  if (out.empty() || std::abs(out.back().t - t0) > 1e-12) {
    out.push_back(TrajectoryPoint{t0, path.front(), VecX::Zero(n)});
  }
  double t = t0;
  if (stop_at_vertices) {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) t += one_profile(path, i, i + 1, v_max, a_max, t, dt, out);
  } else {
    t += one_profile(path, 0, path.size() - 1, v_max, a_max, t, dt, out);
  }
  return t - t0;
}

}  // namespace robopack::motion
