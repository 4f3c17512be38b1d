#include "backend.hpp"

#include "planning.hpp"  // apps/robopack: the CLI's planning (interim, until issue 25's API)

#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"

#include <cstdio>
#include <sstream>

namespace robopack::python {

namespace {
std::string metres(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

cli::PlanningArgs planning_args(const PlanOptions& o) {
  cli::PlanningArgs a;
  a.planner = o.planner;
  a.seed = o.seed;
  a.quiet = true;
  a.time_limit_s = o.time_limit_s.value_or(-1);
  a.particles = o.particles.value_or(-1);
  a.iterations = o.iterations.value_or(-1);
  const PlanOptions d;
  const bool robopack = o.planner == "robopack";
  // The CLI refuses robopack's options with another planner only when they are given.
  if (robopack || o.min_support != d.min_support) a.min_support = o.min_support;
  if (robopack || o.clearance != d.clearance) a.clearance = metres(o.clearance);
  if (robopack || o.tip_acceleration != d.tip_acceleration) a.tip_acceleration = o.tip_acceleration;
  if (o.cup_diameter) a.cup_diameter_mm = *o.cup_diameter * 1e3;
  a.max_suction_load = o.max_suction_load;
  a.brace = o.brace;
  return a;
}

}  // namespace

void validate(const PlanOptions& o) {
  const cli::PlanningArgs a = planning_args(o);
  std::ostringstream sink;
  cli::max_suction_load(a);
  cli::cup_diameter(a);
  if (o.planner == "robopack") {
    cli::robopack_options(a, sink);
    return;
  }
  if (o.planner != "pso" && o.planner != "pso-compared")
    throw Error("planner: unknown planner '" + o.planner + "' (robopack, pso or pso-compared)");
  arrange::PsoOptions p;
  if (a.time_limit_s >= 0) p.time_limit_s = a.time_limit_s;
  if (a.particles >= 0) p.particles = a.particles;
  if (a.iterations >= 0) p.iterations = a.iterations;
  p.validate();
}

Plan plan(const Order& order, const PlanOptions& o) {
  std::ostringstream sink;
  return cli::run_planner(order, planning_args(o), sink);
}

std::string status_of(const Order&, const arrange::Metrics& m) {
  constexpr double kVolume = 1e-9;  // as issue 25's arrange::status_of
  if (m.items_packed <= 0 || m.overlap_volume > kVolume || m.outside_volume > kVolume) return "failed";
  return m.items_packed >= m.items_total ? "ok" : "partial";
}

}  // namespace robopack::python
