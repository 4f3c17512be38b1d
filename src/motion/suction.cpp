#include "robopack/motion/suction.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace robopack::motion {

double SuctionModel::holding_force() const {
  return vacuum * std::numbers::pi * 0.25 * cup_diameter * cup_diameter;
}

void SuctionModel::validate() const {
  if (!(cup_diameter > 0)) throw Error("suction.cup_diameter: must be > 0, got " + std::to_string(cup_diameter));
  if (!(vacuum > 0)) throw Error("suction.vacuum: must be > 0, got " + std::to_string(vacuum));
  if (!(friction > 0)) throw Error("suction.friction: must be > 0, got " + std::to_string(friction));
  if (!(safety_factor >= 1)) throw Error("suction.safety_factor: must be >= 1, got " + std::to_string(safety_factor));
  if (!(max_load > 0 && max_load <= 1))
    throw Error("suction.max_load: must be in (0, 1], got " + std::to_string(max_load));
}

std::vector<double> cell_cups(const RobotCell& cell) {
  if (!cell.cell.rack.cups.empty()) return cell.cell.rack.cups;
  return {tool_cup_diameter(cell.model)};
}

std::vector<arrange::CupOptions> cup_options(const std::vector<double>& diameters, const SuctionModel& suction) {
  std::vector<arrange::CupOptions> out;
  for (const double d : diameters) {
    SuctionModel s = suction;
    s.cup_diameter = d;
    s.validate();
    arrange::CupOptions c;
    c.diameter = d;
    c.holding_force = s.holding_force();
    c.friction = s.friction;
    c.max_load = s.max_load;
    out.push_back(c);
  }
  return out;
}

double tool_cup_diameter(const robot::Model& model, double fallback) {
  for (const robot::Link& link : model.links) {
    for (const robot::Shape& s : link.shapes) {
      if (s.from_tool && s.name == "cup" && s.kind == robot::Shape::Kind::Cylinder) return 2.0 * s.size.x();
    }
  }
  return fallback;
}

double suction_load_ratio(const SuctionModel& suction, double mass, double lever, const Vec3& axis,
                          const Vec3& acceleration) {
  const double hold = suction.holding_force() / suction.safety_factor;
  const Vec3 F = mass * (acceleration + Vec3(0, 0, kGravity));  // the cup's force on the item
  const double along = F.dot(axis);
  const double pull = std::max(0.0, -along);
  const double shear = (F - along * axis).norm();
  const double bend = lever * shear;
  const double r = 0.5 * suction.cup_diameter;
  const double pull_ratio = (pull + 2.0 * bend / r) / hold;
  const double spare = suction.friction * (hold - pull);
  const double shear_ratio = spare > 0 ? shear / spare : std::numeric_limits<double>::infinity();
  return std::max(pull_ratio, shear_ratio);
}

double allowed_acceleration(const SuctionModel& suction, double mass, double lever) {
  const double spare = suction.holding_force() / suction.safety_factor - mass * kGravity;
  if (!(spare > 0) || !(mass > 0)) return 0.0;
  const double r = 0.5 * suction.cup_diameter;
  const double by_shear = suction.friction * spare / mass;
  const double by_bending = lever > 0 ? spare * r / (2.0 * mass * lever) : std::numeric_limits<double>::infinity();
  return std::min(by_shear, by_bending);
}

double item_tilt(const Pose& X_world_tip, const HeldPayload& payload) {
  const Vec3 up = X_world_tip.linear() * payload.X_tip_com.linear().col(2);
  return std::acos(std::clamp(up.z(), -1.0, 1.0));
}

double max_item_tilt(const robot::Model& model, const Pose& X_world_base, const std::vector<VecX>& path,
                     const HeldPayload& payload, double max_step) {
  robot::Data data = robot::make_data(model);
  double worst = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const int n = k + 1 < path.size()
                      ? std::max(1, static_cast<int>(std::ceil((path[k + 1] - path[k]).cwiseAbs().maxCoeff() / max_step)))
                      : 1;
    for (int i = 0; i < n; ++i) {
      const VecX q = k + 1 < path.size() ? VecX(path[k] + (static_cast<double>(i) / n) * (path[k + 1] - path[k])) : path[k];
      worst = std::max(worst, item_tilt(X_world_base * robot::forward_kinematics(model, data, q), payload));
    }
  }
  return worst;
}

namespace {

// Centre-of-mass positions and cup axes of the samples.
void com_track(const ToolPoseFn& X_world_tool, const std::vector<TrajectoryPoint>& traj, const HeldPayload& payload,
               std::vector<Vec3>& com, std::vector<Vec3>& axis) {
  com.clear();
  axis.clear();
  for (const TrajectoryPoint& p : traj) {
    const Pose X = X_world_tool(p.q);
    com.push_back(X * payload.X_tip_com.translation());
    axis.push_back(X.linear().col(2));
  }
}

// The executor's joint reference between the samples (src/sim/execute.cpp): the cubic Hermite
// curve through every sample's q with its q̇, taken at `sub` points per sample period.
std::vector<TrajectoryPoint> hermite_reference(const std::vector<TrajectoryPoint>& traj, int sub) {
  std::vector<TrajectoryPoint> out;
  if (traj.empty()) return out;
  out.reserve((traj.size() - 1) * static_cast<std::size_t>(sub) + 1);
  for (std::size_t i = 0; i + 1 < traj.size(); ++i) {
    const double h = traj[i + 1].t - traj[i].t;
    const VecX& p0 = traj[i].q;
    const VecX& p1 = traj[i + 1].q;
    for (int k = 0; k < sub; ++k) {
      const double s = static_cast<double>(k) / sub, s2 = s * s, s3 = s2 * s;
      TrajectoryPoint p;
      p.t = traj[i].t + s * h;
      p.q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * traj[i].qd + (-2 * s3 + 3 * s2) * p1 +
            (s3 - s2) * h * traj[i + 1].qd;
      out.push_back(std::move(p));
    }
  }
  out.push_back(TrajectoryPoint{traj.back().t, traj.back().q, VecX()});
  return out;
}

// Points of the reference per sample period at which the load is measured.
constexpr int kReferencePoints = 4;

// Second differences (non-uniform spacing); zero at the ends (segments start and end at rest).
std::vector<Vec3> accelerations(const std::vector<TrajectoryPoint>& traj, const std::vector<Vec3>& com) {
  std::vector<Vec3> a(com.size(), Vec3::Zero());
  for (std::size_t i = 1; i + 1 < com.size(); ++i) {
    const double h1 = traj[i].t - traj[i - 1].t, h2 = traj[i + 1].t - traj[i].t;
    if (!(h1 > 1e-12) || !(h2 > 1e-12)) continue;
    a[i] = 2.0 * ((com[i + 1] - com[i]) / h2 - (com[i] - com[i - 1]) / h1) / (h1 + h2);
  }
  return a;
}

// The tool's world pose by `model`'s forward kinematics from `X_world_base` (the planner's
// model; the executor passes its own).
ToolPoseFn model_tool_pose(const robot::Model& model, const Pose& X_world_base) {
  return [&model, X_world_base, data = robot::make_data(model)](const VecX& q) mutable {
    return Pose(X_world_base * robot::forward_kinematics(model, data, q));
  };
}

// Peak load of the track played s times slower (s = ∞: the poses alone, at rest).
double peak_load_ratio_of(const HeldLoadTrack& track, const SuctionModel& suction, double s) {
  double worst = 0;
  for (std::size_t i = 0; i < track.acceleration.size(); ++i) {
    worst = std::max(worst, suction_load_ratio(suction, track.mass, track.lever, track.axis[i],
                                               track.acceleration[i] / (s * s)));
  }
  return worst;
}

}  // namespace

void measure_held_load(const robot::Model& model, const Pose& X_world_base, const std::vector<TrajectoryPoint>& traj,
                       const SuctionModel& suction, const HeldPayload& payload, double& peak_acceleration,
                       double& peak_load_ratio) {
  const HeldLoadTrack track = held_load_track(model_tool_pose(model, X_world_base), traj, payload);
  peak_acceleration = 0;
  for (const Vec3& a : track.acceleration) peak_acceleration = std::max(peak_acceleration, a.norm());
  peak_load_ratio = peak_load_ratio_of(track, suction, 1.0);
}

HeldLoadTrack held_load_track(const ToolPoseFn& X_world_tool, const std::vector<TrajectoryPoint>& traj,
                              const HeldPayload& payload) {
  const std::vector<TrajectoryPoint> ref = hermite_reference(traj, kReferencePoints);
  std::vector<Vec3> com, axis;
  com_track(X_world_tool, ref, payload, com, axis);
  HeldLoadTrack track;
  track.acceleration = accelerations(ref, com);
  track.axis = std::move(axis);
  track.mass = payload.mass;
  track.lever = payload.X_tip_com.translation().norm();
  return track;
}

double peak_load_ratio(const HeldLoadTrack& track, const SuctionModel& suction, double time_scale) {
  if (!(time_scale >= 1)) throw Error("peak_load_ratio: time_scale must be >= 1, got " + std::to_string(time_scale));
  return peak_load_ratio_of(track, suction, time_scale);
}

double time_scale_for_load(const HeldLoadTrack& track, const SuctionModel& suction, double target,
                           double max_time_scale) {
  if (!(max_time_scale >= 1))
    throw Error("time_scale_for_load: max_time_scale must be >= 1, got " + std::to_string(max_time_scale));
  if (peak_load_ratio_of(track, suction, 1.0) <= target) return 1.0;
  if (peak_load_ratio_of(track, suction, max_time_scale) > target) return max_time_scale;
  double lo = 1.0, hi = max_time_scale;
  for (int it = 0; it < 40 && hi - lo > 1e-3; ++it) {
    const double mid = 0.5 * (lo + hi);
    (peak_load_ratio_of(track, suction, mid) > target ? lo : hi) = mid;
  }
  return hi;
}

HeldTiming time_parameterize_held(const robot::Model& model, const Pose& X_world_base, const std::vector<VecX>& path,
                                  const std::vector<std::size_t>& stops, const VecX& v_max, const VecX& a_max,
                                  bool stop_at_vertices, double t0, double dt,
                                  const SuctionModel& suction, const HeldPayload& payload, double max_time_scale,
                                  std::vector<TrajectoryPoint>& out) {
  suction.validate();
  if (!(max_time_scale >= 1)) throw Error("time_parameterize_held: max_time_scale must be >= 1");
  if (!(payload.mass > 0)) throw Error("time_parameterize_held: payload mass must be > 0");
  for (std::size_t k = 0; k < stops.size(); ++k) {
    if (stops[k] == 0 || stops[k] + 1 >= path.size() || (k > 0 && stops[k] <= stops[k - 1])) {
      throw Error("time_parameterize_held: stops must be increasing vertices inside the path");
    }
  }
  // The stretches between the stops, one after another.
  auto timed = [&](const VecX& v, const VecX& acc, double t_start, std::vector<TrajectoryPoint>& o) {
    double t = t_start;
    std::size_t from = 0;
    for (std::size_t k = 0; k <= stops.size(); ++k) {
      const std::size_t to = k < stops.size() ? stops[k] : path.size() - 1;
      const std::vector<VecX> piece(path.begin() + static_cast<std::ptrdiff_t>(from),
                                    path.begin() + static_cast<std::ptrdiff_t>(to) + 1);
      t += time_parameterize(piece, v, acc, stop_at_vertices, t, dt, o);
      from = to;
    }
    return t - t_start;
  };
  HeldTiming r;
  std::vector<TrajectoryPoint> probe;
  timed(v_max, a_max, 0.0, probe);
  const HeldLoadTrack track = held_load_track(model_tool_pose(model, X_world_base), probe, payload);
  r.static_load_ratio = peak_load_ratio_of(track, suction, std::numeric_limits<double>::infinity());
  // The target: the capacity; or, where the poses alone overload it, 10 % over their static
  // load, but never over the load limit (the margin below F_hold) while the poses allow it.
  const double limit = suction.load_limit();
  double target = r.static_load_ratio <= 1.0 ? 1.0 : 1.1 * r.static_load_ratio;
  if (r.static_load_ratio < limit) target = std::min(target, limit);
  const double accept = r.static_load_ratio < limit ? std::min(1.01 * target, limit) : 1.01 * target;
  double s = time_scale_for_load(track, suction, target, max_time_scale);
  // Time with the scale and measure what was appended (with the point before it, where the
  // segment starts at rest). The 1/s² law holds where the speed changes smoothly; where the
  // path's joint velocity turns at a vertex, the sampled acceleration falls only as 1/s, so
  // the measured load may still be over the target: then slower again, in steps of 15 %.
  const std::size_t first = out.size();
  const bool joined = first > 0 && std::abs(out[first - 1].t - t0) <= 1e-12;
  for (int it = 0;; ++it) {
    r.time_scale = s;
    r.duration = timed(VecX(v_max / s), VecX(a_max / (s * s)), t0, out);
    const std::vector<TrajectoryPoint> seg(out.begin() + static_cast<std::ptrdiff_t>(joined ? first - 1 : first),
                                           out.end());
    measure_held_load(model, X_world_base, seg, suction, payload, r.peak_acceleration, r.peak_load_ratio);
    if (r.peak_load_ratio <= accept || s >= max_time_scale || it >= 20) break;
    s = std::min(max_time_scale, 1.15 * s);
    out.resize(first);
  }
  return r;
}

}  // namespace robopack::motion
