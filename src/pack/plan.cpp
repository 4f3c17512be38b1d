#include "robopack/pack/plan.hpp"

#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/sim/options.hpp"

#include <cmath>
#include <string>

namespace robopack::pack {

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
