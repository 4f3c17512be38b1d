#include "robopack/pack/plan.hpp"

#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/sim/options.hpp"

#include <cmath>
#include <string>

namespace robopack::pack {

arrange::PlannerOptions planner_options(const PlanOptions& options, const std::vector<arrange::CupOptions>& cups) {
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
  o.cups = cups;
  if (options.brace) o.tip_last_push = sim::last_push(sim::default_transport());
  o.progress = options.progress;
  o.validate();
  return o;
}

std::vector<double> default_cups() { return {0.020, 0.030, 0.040, 0.060}; }

std::vector<double> cups(const PlanOptions& options, const std::vector<double>& cell_cups) {
  if (!options.cup_diameter) return cell_cups;
  if (!(*options.cup_diameter > 0)) return {};
  return {*options.cup_diameter};
}

arrange::CupFilter cup_filter(const Order& order, const PlanOptions& options, const std::vector<double>& cell_cups) {
  options.validate();
  const std::vector<double> ds = cups(options, cell_cups);
  if (ds.empty() || options.planner != Planner::robopack) {
    arrange::CupFilter off;
    off.order = order;
    off.reasons.assign(order.items.size(), std::string());
    return off;
  }
  // Grasp faces must hold the item's weight: the cup of the motion planner and the executor at
  // their default vacuum, within the motion planner's load limit (its margin).
  motion::SuctionModel suction;
  suction.max_load = options.max_suction_load;
  return arrange::filter_for_cups(order, motion::cup_options(ds, suction));
}

Plan plan(const Order& order, const PlanOptions& options, const std::vector<double>& cell_cups) {
  options.validate();
  if (options.planner == Planner::robopack) {
    const arrange::CupFilter f = cup_filter(order, options, cell_cups);
    Plan p = arrange::plan_robopack(f.order, planner_options(options, f.cups));
    arrange::apply_cup_filter(f, order, p);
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
              const std::vector<double>& cell_cups) {
  options.validate();
  if (options.planner != Planner::robopack)
    throw Error("planner: completing a partly packed box needs robopack's planner (got '" +
                std::string(to_string(options.planner)) + "')");
  const arrange::CupFilter f = cup_filter(order, options, cell_cups);
  Plan p = arrange::complete_plan(f.order, fixed, planner_options(options, f.cups));
  arrange::apply_cup_filter(f, order, p);
  return p;
}

}  // namespace robopack::pack
