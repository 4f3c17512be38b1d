// robopack's arrangement planner, its problem: the items' distinct oriented shapes that fit,
// the rule matches, the placement classes, the tipping and holding thresholds (planner_internal.hpp).
#include "planner_internal.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace robopack::arrange {

void PlannerOptions::validate() const {
  auto bad = [](const std::string& field, double v, const std::string& what) {
    throw Error("PlannerOptions." + field + ": " + std::to_string(v) + " " + what);
  };
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) bad("time_limit_s", time_limit_s, "must be >= 0");
  if (max_generations < 0) bad("max_generations", max_generations, "must be >= 0");
  if (stall_generations < 1) bad("stall_generations", stall_generations, "must be >= 1");
  if (population < 4) bad("population", population, "must be >= 4");
  if (!(elite_fraction > 0.0 && elite_fraction < 1.0)) bad("elite_fraction", elite_fraction, "must be in (0, 1)");
  if (!(mutant_fraction >= 0.0 && mutant_fraction < 1.0))
    bad("mutant_fraction", mutant_fraction, "must be in [0, 1)");
  if (!(elite_bias >= 0.0 && elite_bias <= 1.0)) bad("elite_bias", elite_bias, "must be in [0, 1]");
  if (!(min_support >= 0.0 && min_support <= 1.0)) bad("min_support", min_support, "must be in [0, 1]");
  if (!(deformable_min_support < 0.0 || deformable_min_support <= 1.0))
    bad("deformable_min_support", deformable_min_support, "must be in [0, 1] (or < 0: min_support)");
  if (!(contact_tolerance >= 0.0 && contact_tolerance < 0.1))
    bad("contact_tolerance", contact_tolerance, "must be in [0, 0.1) m");
  if (!(clearance >= 0.0 && clearance < 0.1)) bad("clearance", clearance, "must be in [0, 0.1) m");
  if (!(tip_acceleration >= 0.0 && tip_acceleration <= 50.0))
    bad("tip_acceleration", tip_acceleration, "must be in [0, 50] m/s^2");
  for (int ax = 0; ax < 2; ++ax)
    if (!(tip_last_push[ax] == 0.0 || tip_last_push[ax] == 1.0 || tip_last_push[ax] == -1.0))
      bad(ax == 0 ? "tip_last_push.x" : "tip_last_push.y", tip_last_push[ax], "must be -1, 0 or +1");
  if (max_local_moves < 0) bad("max_local_moves", max_local_moves, "must be >= 0");
  if (polish_moves < 0) bad("polish_moves", polish_moves, "must be >= 0");
  if (perfect_generations < 0) bad("perfect_generations", perfect_generations, "must be >= 0");
  if (unpacked_generations < 0) bad("unpacked_generations", unpacked_generations, "must be >= 0");
  if (max_grid_candidates < 1) bad("max_grid_candidates", max_grid_candidates, "must be >= 1");
}

namespace detail {

Problem make_problem(const Order& order, const PlannerOptions& opt) {
  Problem p;
  p.order = &order;
  p.opt = &opt;
  p.n = static_cast<int>(order.items.size());
  p.nrules = static_cast<int>(order.rules.size());
  p.box = order.container.size;
  if (!(p.box.array() > 0.0).all()) throw Error("order.container.size: must be > 0 in every axis");
  p.half_diag = 0.5 * std::hypot(p.box.x(), p.box.y());
  p.gap = opt.clearance;
  p.tip_ratio = kTipMargin * opt.tip_acceleration / kGravity;
  p.hold_gap = opt.clearance + kHoldGap;
  for (int s = 0; s < 4; ++s) {
    const double push = opt.tip_last_push[s / 2], sign = (s % 2 == 0) ? -1.0 : 1.0;
    if (push != 0.0 && push != sign) p.push_weight[s] = 0.0;
    p.push_known = p.push_known || push != 0.0;
  }
  p.is_fixed.assign(p.n, 0);
  p.min_support.assign(p.n, opt.min_support);
  if (opt.deformable_min_support >= 0)
    for (int i = 0; i < p.n; ++i)
      if (order.items[i].types.contains(HandlingType::Deformable))
        p.min_support[i] = std::min(opt.min_support, opt.deformable_min_support);
  p.shapes.resize(p.n);
  p.kind.assign(p.n, -1);
  for (int i = 0; i < p.n; ++i) {
    const Item& it = order.items[i];
    for (Orientation o : kAllOrientations) {
      if (!it.orientations.contains(o)) continue;
      const Vec3 s = oriented_size(it.size, o);
      if (!((s.array() <= p.box.array() + kGeomEps).all())) continue;
      if (s.x() + 2 * p.gap > p.box.x() + kGeomEps || s.y() + 2 * p.gap > p.box.y() + kGeomEps) continue;
      bool dup = false;
      for (const Shape& q : p.shapes[i]) dup = dup || (q.size - s).cwiseAbs().maxCoeff() < kGeomEps;
      if (!dup) p.shapes[i].push_back({s, o});
    }
    // Flattest first: the most promising shapes are tried first and prune the rest.
    std::stable_sort(p.shapes[i].begin(), p.shapes[i].end(),
                     [](const Shape& a, const Shape& b) { return a.size.z() < b.size.z(); });
    for (int j = 0; j < i && p.kind[i] < 0; ++j) {
      const Item& jt = order.items[j];
      if ((jt.size - it.size).cwiseAbs().maxCoeff() < kGeomEps && jt.types == it.types &&
          jt.orientations == it.orientations && jt.graspable_from_top == it.graspable_from_top &&
          std::abs(jt.mass - it.mass) < 1e-12)
        p.kind[i] = p.kind[j];
    }
    if (p.kind[i] < 0) p.kind[i] = i;
    if (p.shapes[i].empty()) ++p.unplaceable;
  }
  p.subj.assign(static_cast<std::size_t>(p.nrules) * p.n, 0);
  p.obj.assign(static_cast<std::size_t>(p.nrules) * p.n, 0);
  p.rule_active.assign(p.nrules, 0);
  for (int r = 0; r < p.nrules; ++r) {
    bool any_s = false, any_o = false;
    for (int i = 0; i < p.n; ++i) {
      const bool s = order.items[i].types.intersects(order.rules[r].subject);
      const bool o = order.items[i].types.intersects(order.rules[r].object);
      p.subj[static_cast<std::size_t>(r) * p.n + i] = s ? 1 : 0;
      p.obj[static_cast<std::size_t>(r) * p.n + i] = o ? 1 : 0;
      any_s = any_s || s;
      any_o = any_o || o;
    }
    p.rule_active[r] = (any_s && any_o) ? 1 : 0;
  }
  p.closed_top.assign(p.n, 0);
  for (int r = 0; r < p.nrules; ++r) {
    if (!p.rule_active[r]) continue;
    for (int i = 0; i < p.n; ++i)
      if (p.subj[static_cast<std::size_t>(r) * p.n + i]) p.closed_top[i] = 1;
  }
  p.klass.assign(p.n, 2);
  for (int i = 0; i < p.n; ++i) {
    if (!order.items[i].graspable_from_top) {
      p.klass[i] = 0;
      continue;
    }
    for (int r = 0; r < p.nrules; ++r) {
      const Relation rel = order.rules[r].relation;
      if (p.rule_active[r] && (rel == Relation::Below || rel == Relation::Under) &&
          p.subj[static_cast<std::size_t>(r) * p.n + i])
        p.klass[i] = 1;
    }
  }
  return p;
}

}  // namespace detail
}  // namespace robopack::arrange
