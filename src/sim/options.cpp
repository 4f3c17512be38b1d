#include "robopack/sim/options.hpp"

#include "robopack/core/error.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace robopack::sim {

std::vector<TransportPhase> default_transport() {
  return {{Vec2(3.0, 0.0), 0.3}, {Vec2(-3.0, 0.0), 0.3}, {Vec2(0.0, 3.0), 0.3}, {Vec2(0.0, -3.0), 0.3}};
}

Vec2 last_push(const std::vector<TransportPhase>& profile) {
  Vec2 push = Vec2::Zero();
  for (const TransportPhase& ph : profile)
    for (int ax = 0; ax < 2; ++ax)
      if (ph.acceleration[ax] != 0.0) push[ax] = ph.acceleration[ax] > 0.0 ? -1.0 : 1.0;
  return push;
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& field, double value, const std::string& what) {
  if (!ok || !std::isfinite(value)) throw Error("verify options: " + field + " = " + num(value) + ": " + what);
}

}  // namespace

void VerifyOptions::validate() const {
  require(timestep > 0.0 && timestep <= 0.01, "timestep", timestep, "must be in (0, 0.01] s");
  require(friction > 0.0, "friction", friction, "must be > 0");
  require(impratio >= 1.0 && impratio <= 1000.0, "impratio", impratio, "must be in [1, 1000]");
  if (wall_thickness) require(*wall_thickness > 0.0, "wall_thickness", *wall_thickness, "must be > 0 m");
  require(container_mass > 0.0, "container_mass", container_mass, "must be > 0 kg");
  require(release_gap >= 0.0, "release_gap", release_gap, "must be >= 0 m");
  require(settle_min_time >= 0.0, "settle_min_time", settle_min_time, "must be >= 0 s");
  require(settle_max_time >= settle_min_time, "settle_max_time", settle_max_time, "must be >= settle_min_time");
  require(rest_linear_speed > 0.0, "rest_linear_speed", rest_linear_speed, "must be > 0 m/s");
  require(rest_angular_speed > 0.0, "rest_angular_speed", rest_angular_speed, "must be > 0 rad/s");
  Vec2 dv = Vec2::Zero();
  double peak = 0.0;
  for (std::size_t k = 0; k < transport.size(); ++k) {
    const std::string f = "transport[" + std::to_string(k) + "]";
    require(transport[k].duration > 0.0, f + ".duration", transport[k].duration, "must be > 0 s");
    require(transport[k].acceleration.allFinite(), f + ".acceleration", transport[k].acceleration.norm(), "must be finite");
    require(transport[k].acceleration.norm() <= 100.0, f + ".acceleration", transport[k].acceleration.norm(),
            "magnitude must be <= 100 m/s^2");
    dv += transport[k].acceleration * transport[k].duration;
    peak = std::max(peak, dv.norm());
  }
  require(dv.norm() <= 1e-6 * std::max(1.0, peak), "transport (final velocity)", dv.norm(),
          "the profile must bring the container back to rest (sum of acceleration * duration = 0)");
  require(final_settle_time >= 0.0, "final_settle_time", final_settle_time, "must be >= 0 s");
  require(position_tolerance > 0.0, "position_tolerance", position_tolerance, "must be > 0 m");
  require(orientation_tolerance > 0.0, "orientation_tolerance", orientation_tolerance, "must be > 0 rad");
  require(topple_tilt > 0.0, "topple_tilt", topple_tilt, "must be > 0 rad");
  require(stable_displacement > 0.0, "stable_displacement", stable_displacement, "must be > 0 m");
  require(render.width >= 16 && render.width <= 4096, "render.width", render.width, "must be in [16, 4096] px");
  require(render.height >= 16 && render.height <= 4096, "render.height", render.height, "must be in [16, 4096] px");
}

double verify_steps(std::size_t items, const VerifyOptions& o) {
  double transport = 0.0;
  for (const TransportPhase& p : o.transport) transport += p.duration;
  const double simulated =
      static_cast<double>(items) * o.settle_max_time + transport + o.final_settle_time + o.settle_max_time;
  const double steps = simulated / o.timestep;
  if (!(steps <= kMaxVerifySteps))
    throw Error("verify options: up to " + num(simulated) + " s simulated in steps of " + num(o.timestep) + " s: " +
                num(steps) + " steps, more than the " + num(kMaxVerifySteps) + " allowed (a larger timestep)");
  return steps;
}

}  // namespace robopack::sim
