// prepare(): the job's fixed inputs.
#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/motion/cell_check.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/pack/run.hpp"

#include <cmath>
#include <string>

namespace robopack::pack {

int Setup::stages() const {
  return 1 + (options.motion ? 1 : 0) + (options.verify ? 1 : 0) + (options.execute ? 1 : 0) + (options.report ? 1 : 0);
}

int Setup::number(Stage stage) const {
  int n = 1;
  if (stage == Stage::arrange) return n;
  if (options.motion && ++n && stage == Stage::motion) return n;
  if (options.verify && ++n && stage == Stage::verify) return n;
  if (options.execute && ++n && stage == Stage::execute) return n;
  if (options.report && ++n && stage == Stage::report) return n;
  return n;
}

namespace {

/// robopack's planner variants: the clearance, then the fallback clearance, then braced.
std::vector<Variant> planner_variants(const PackOptions& o) {
  std::vector<Variant> variants;
  if (o.plan.planner != Planner::robopack) return variants;
  const double clearance = o.plan.clearance;
  variants.push_back(Variant{clearance, o.plan.brace, false});
  if (o.clearance_fallback) {
    std::optional<double> fallback = o.fallback_clearance;
    if (!fallback && clearance > 0) fallback = 0.75 * clearance;
    if (fallback) variants.push_back(Variant{*fallback, o.plan.brace, true});
  }
  if (o.brace_fallback && !o.plan.brace) variants.push_back(Variant{clearance, true, false});
  return variants;
}

/// The box of options.boxes the job packs into (see PackOptions::boxes): the smallest in which
/// robopack's planner packs every item of the cup-filtered order that has an orientation left.
ChosenBox choose_box(const arrange::CupFilter& filtered, const PackOptions& options) {
  PlanOptions plan = options.plan;
  plan.progress = {};  // the trial plans are not the arrange stage's
  const arrange::BoxChoice c = arrange::plan_smallest_box(filtered.order, options.boxes, planner_options(plan, filtered.cups));
  ChosenBox box;
  box.index = c.box;
  if (c.box >= 0) {
    box.size = options.boxes[static_cast<std::size_t>(c.box)];
  } else {  // none takes every item: the largest (the last of equal volume)
    for (const Vec3& b : options.boxes)
      if (b.prod() >= box.size.prod()) box.size = b;
  }
  return box;
}

}  // namespace

Setup prepare(const Order& order, const PackOptions& options) {
  options.validate();
  Setup s;
  s.order = order;
  s.options = options;
  const bool robopack = options.plan.planner == Planner::robopack;
  s.cell_path = options.cell.empty() ? io::default_cell_path() : options.cell;
  if (options.motion || robopack) s.robot_cell = motion::load_robot_cell(io::read_cell_file(s.cell_path));
  // The cups the arrangement leaves a face for: the cell's (its tool rack's, or its tool's own)
  // unless the options name one; none: no cup filter. Each packed item gets its cup
  // (Placement::cup), which the motion planner and the executor then use.
  s.cell_cups = s.robot_cell ? motion::cell_cups(*s.robot_cell) : default_cups();
  // robopack's planner plans the order with the cup filter applied, so that the feedback's
  // stable orientations are chosen among those the cup can hold.
  if (robopack) s.cup_filtered = cup_filter(order, options.plan, s.cell_cups);
  // The box, when boxes are offered: every stage packs the order in it.
  if (!options.boxes.empty()) {
    s.box = choose_box(*s.cup_filtered, options);
    s.order.container.size = s.box->size;
    s.cup_filtered->order.container.size = s.box->size;
  }
  // A cell that cannot work (box or pick station out of reach, the robot colliding at home, no
  // top-down pose over the box) is refused before any planning, saying why (motion/cell_check.hpp).
  if (options.motion) motion::refuse_unworkable_cell(*s.robot_cell, s.order.container.size, s.cell_path.string());
  s.variants = planner_variants(options);
  // The screening: seeds, feedback rounds, variants in turn.
  s.screen.variants = std::max<int>(1, static_cast<int>(s.variants.size()));
  s.screen.first_seed = options.plan.seed;
  s.screen.seeds = options.candidates;
  s.screen.feedback_rounds = options.feedback_rounds;
  s.screen.fresh_seeds = options.experiments.fresh_seeds;
  s.screen.rating_release_gaps = options.experiments.rating_release_gaps;
  s.screen.validate();
  if (options.motion) {
    const std::filesystem::path cache = options.reach_cache.empty()
                                            ? std::filesystem::temp_directory_path() / "robopack-reachability.bin"
                                            : options.reach_cache;
    s.reach = motion::ReachabilityMap::load_or_compute(
        *s.robot_cell, motion::default_reachability_grid(s.robot_cell->cell, s.order.container.size), cache);
  }
  return s;
}

}  // namespace robopack::pack
