#include "robopack/motion/timing.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robopack::motion {
namespace {

// Trapezoidal profile over length S with speed limit v and acceleration limit a.
struct Profile {
  double S = 0, v = 0, a = 0, ta = 0, tc = 0, T = 0;
  Profile(double S_, double v_, double a_) : S(S_), v(v_), a(a_) {
    if (S <= 0) return;
    if (v * v / a >= S) {  // triangle
      v = std::sqrt(S * a);
      ta = v / a;
      tc = 0;
    } else {
      ta = v / a;
      tc = (S - v * v / a) / v;
    }
    T = 2 * ta + tc;
  }
  // Arc length and speed at time t in [0, T].
  void at(double t, double& s, double& sd) const {
    if (S <= 0) {
      s = 0;
      sd = 0;
      return;
    }
    t = std::clamp(t, 0.0, T);
    if (t < ta) {
      s = 0.5 * a * t * t;
      sd = a * t;
    } else if (t < ta + tc) {
      s = 0.5 * a * ta * ta + v * (t - ta);
      sd = v;
    } else {
      const double r = T - t;
      s = S - 0.5 * a * r * r;
      sd = a * r;
    }
  }
};

// Time-parameterise path[first..last] with one profile.
double one_profile(const std::vector<VecX>& path, std::size_t first, std::size_t last, const VecX& v_max,
                   const VecX& a_max, double t0, double dt, std::vector<TrajectoryPoint>& out) {
  const int n = static_cast<int>(path[first].size());
  std::vector<double> cum(last - first + 1, 0.0);
  double v = std::numeric_limits<double>::infinity(), a = v;
  for (std::size_t i = first; i < last; ++i) {
    const VecX d = path[i + 1] - path[i];
    const double len = d.norm();
    cum[i - first + 1] = cum[i - first] + len;
    if (len <= 0) continue;
    for (int k = 0; k < n; ++k) {
      const double u = std::abs(d(k)) / len;
      if (u > 1e-12) {
        v = std::min(v, v_max(k) / u);
        a = std::min(a, a_max(k) / u);
      }
    }
  }
  const double S = cum.back();
  if (S <= 0) return 0.0;
  const Profile prof(S, v, a);
  const int steps = std::max(1, static_cast<int>(std::ceil(prof.T / dt - 1e-9)));
  std::size_t piece = 0;
  for (int i = 1; i <= steps; ++i) {
    const double t = std::min(prof.T, i * dt);
    double s = 0, sd = 0;
    prof.at(t, s, sd);
    if (i == steps) s = S;
    while (piece + 1 < cum.size() - 1 && cum[piece + 1] < s) ++piece;
    const double len = cum[piece + 1] - cum[piece];
    const double f = len > 0 ? std::clamp((s - cum[piece]) / len, 0.0, 1.0) : 1.0;
    TrajectoryPoint p;
    p.t = t0 + t;
    p.q = path[first + piece] + f * (path[first + piece + 1] - path[first + piece]);
    p.qd = len > 0 ? VecX((path[first + piece + 1] - path[first + piece]) * (sd / len)) : VecX::Zero(n);
    out.push_back(std::move(p));
  }
  return prof.T;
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
