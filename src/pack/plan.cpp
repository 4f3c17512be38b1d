#include "robopack/pack/plan.hpp"

#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/sim/options.hpp"

#include <cmath>
#include <string>

namespace robopack::pack {

std::string_view to_string(Planner p) {
  switch (p) {
    case Planner::robopack: return "robopack";
    case Planner::pso: return "pso";
    case Planner::pso_compared: return "pso-compared";
  }
  return "robopack";
}

Planner parse_planner(std::string_view name) {
  for (const Planner p : {Planner::robopack, Planner::pso, Planner::pso_compared})
    if (to_string(p) == name) return p;
  throw Error("planner: unknown planner '" + std::string(name) + "' (use robopack, pso or pso-compared)");
}

namespace {
[[noreturn]] void bad(const std::string& field, double value, const std::string& want) {
  throw Error("plan options: " + field + ": " + std::to_string(value) + " " + want);
}
}  // namespace

void PlanOptions::validate() const {
  if (time_limit_s && !(std::isfinite(*time_limit_s) && *time_limit_s >= 0)) bad("time_limit_s", *time_limit_s, "must be a finite number >= 0");
  if (particles && *particles < 2) bad("particles", *particles, "must be >= 2");
  if (iterations && *iterations < 1) bad("iterations", *iterations, "must be >= 1");
  if (!(min_support >= 0 && min_support <= 1)) bad("min_support", min_support, "must be in [0, 1]");
  if (!(deformable_min_support >= 0 && deformable_min_support <= 1))
    bad("deformable_min_support", deformable_min_support, "must be in [0, 1]");
  if (!(clearance >= 0 && clearance < 0.1)) bad("clearance", clearance, "must be in [0, 0.1) m");
  if (!(tip_acceleration >= 0 && tip_acceleration <= 50)) bad("tip_acceleration", tip_acceleration, "must be in [0, 50] m/s^2");
  if (cup_diameter && !(*cup_diameter >= 0 && *cup_diameter <= 1)) bad("cup_diameter", *cup_diameter, "must be in [0, 1] m");
  if (!(max_suction_load > 0 && max_suction_load <= 1)) bad("max_suction_load", max_suction_load, "must be in (0, 1]");
}

arrange::PlannerOptions planner_options(const PlanOptions& options) {
  options.validate();
  arrange::PlannerOptions o;
  o.seed = options.seed;
  // No wall-time cap unless asked for: the generation budget bounds the work, so a seed gives
  // the same plan on a loaded machine too (the algorithm's own default caps at 1 s of wall time).
  o.time_limit_s = options.time_limit_s.value_or(0.0);
  o.unpacked_generations = kUnpackedGenerations;
  o.min_support = options.min_support;
  o.deformable_min_support = options.deformable_min_support;
  o.clearance = options.clearance;
  o.tip_acceleration = options.tip_acceleration;
  o.side_grasp_access = true;
  if (options.brace) o.tip_last_push = sim::last_push(sim::default_transport());
  o.progress = options.progress;
  o.validate();
  return o;
}

double cup_diameter(const PlanOptions& options, double default_diameter) {
  return options.cup_diameter ? *options.cup_diameter : default_diameter;
}

arrange::CupFilter cup_filter(const Order& order, const PlanOptions& options, double default_diameter) {
  options.validate();
  const double d = cup_diameter(options, default_diameter);
  if (!(d > 0) || options.planner != Planner::robopack) {
    arrange::CupFilter off;
    off.order = order;
    off.reasons.assign(order.items.size(), std::string());
    return off;
  }
  arrange::CupOptions cup;
  cup.diameter = d;
  // Side faces must hold the item's weight: the cup of the motion planner and the executor at
  // their default vacuum, within the motion planner's load limit (its margin).
  motion::SuctionModel suction;
  suction.cup_diameter = d;
  suction.max_load = options.max_suction_load;
  cup.holding_force = suction.holding_force();
  cup.friction = suction.friction;
  cup.max_load = suction.max_load;
  return arrange::filter_for_cup(order, cup);
}

Plan plan(const Order& order, const PlanOptions& options, double default_cup_diameter) {
  options.validate();
  if (options.planner == Planner::robopack) {
    const arrange::CupFilter f = cup_filter(order, options, default_cup_diameter);
    Plan p = arrange::plan_robopack(f.order, planner_options(options));
    arrange::explain_cup_exclusions(f, p);
    return p;
  }
  arrange::PsoOptions o;
  o.seed = options.seed;
  o.compared = options.planner == Planner::pso_compared;
  if (options.time_limit_s) o.time_limit_s = *options.time_limit_s;
  if (options.particles) o.particles = *options.particles;
  if (options.iterations) o.iterations = *options.iterations;
  o.progress = options.progress;
  o.validate();
  return arrange::plan_pso(order, o);
}

Plan complete(const Order& order, const std::vector<arrange::FixedItem>& fixed, const PlanOptions& options,
              double default_cup_diameter) {
  options.validate();
  if (options.planner != Planner::robopack)
    throw Error("planner: completing a partly packed box needs robopack's planner (got '" +
                std::string(to_string(options.planner)) + "')");
  const arrange::CupFilter f = cup_filter(order, options, default_cup_diameter);
  Plan p = arrange::complete_plan(f.order, fixed, planner_options(options));
  arrange::explain_cup_exclusions(f, p);
  return p;
}

}  // namespace robopack::pack
