// Completing a partly packed box (complete.hpp): the fixed items are checked and put into the
// problem, the search of plan_robopack() plans the rest, and the plan lists the fixed items
// first, exactly where they were given.
#include "robopack/arrange/complete.hpp"

#include "planner_internal.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace robopack::arrange {

using namespace detail;

namespace {

std::string mm(double m) { return std::to_string(static_cast<long long>(std::lround(m * 1000.0))) + " mm"; }

/// Throws robopack::Error naming fixed[k] for the first fixed item that is not a real item in
/// the box.
void check_fixed(const Order& order, const std::vector<FixedItem>& fixed) {
  const int n = static_cast<int>(order.items.size());
  std::vector<int> seen(static_cast<std::size_t>(n), -1);
  const Vec3& box = order.container.size;
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const FixedItem& f = fixed[k];
    const std::string where = "fixed[" + std::to_string(k) + "]";
    if (f.item < 0 || f.item >= n)
      throw Error(where + ".item: " + std::to_string(f.item) + " is not an item of the order (0.." +
                  std::to_string(n - 1) + ")");
    if (seen[f.item] >= 0)
      throw Error(where + ".item: item " + std::to_string(f.item) + " is already fixed[" +
                  std::to_string(seen[f.item]) + "]");
    seen[f.item] = static_cast<int>(k);
    if (!f.position.allFinite()) throw Error(where + ".position: must be finite");
    if (!(f.margin >= 0.0 && f.margin <= 0.05))
      throw Error(where + ".margin: " + std::to_string(f.margin) + " must be in [0, 0.05] m");
    const Vec3 half = 0.5 * oriented_size(order.items[f.item].size, f.orientation);
    const Vec3 lo = f.position - half, hi = f.position + half;
    for (int a = 0; a < 3; ++a) {
      const double out = std::max(-lo[a], hi[a] - box[a]);
      if (out > kFixedSlack)
        throw Error(where + ": item " + std::to_string(f.item) + " ('" + order.items[f.item].id + "') reaches " +
                    mm(out) + " beyond the container in " + "xyz"[a] + " (at most " + mm(kFixedSlack) + ")");
    }
  }
}

}  // namespace

Aabb fixed_box(const Order& order, const FixedItem& f) {
  const Vec3 half = 0.5 * oriented_size(order.items[f.item].size, f.orientation) + Vec3::Constant(f.margin);
  return Aabb{f.position - half, f.position + half};
}

Plan complete_plan(const Order& order, const std::vector<FixedItem>& fixed, const PlannerOptions& options) {
  options.validate();
  if (options.side_grasp_access) return complete_plan(order, fixed, with_side_grasp_access(options, order));
  check_fixed(order, fixed);
  const auto t0 = Clock::now();
  Problem p = make_problem(order, options);
  // Lowest bottom first: what lies under a fixed item is in place before it.
  std::vector<Aabb> boxes;
  for (const FixedItem& f : fixed) boxes.push_back(fixed_box(order, f));
  std::vector<int> by_height(fixed.size());
  std::iota(by_height.begin(), by_height.end(), 0);
  std::stable_sort(by_height.begin(), by_height.end(),
                   [&](int a, int b) { return boxes[a].min.z() < boxes[b].min.z(); });
  for (int k : by_height) {
    p.fixed.push_back(fixed[k]);
    p.fixed_boxes.push_back(boxes[k]);
    p.is_fixed[fixed[k].item] = 1;
  }
  Plan plan = search_plan(order, options, p, t0);
  // Exactly as given, and first in the sequence, in the order given.
  std::vector<int> sequence;
  for (const FixedItem& f : fixed) {
    Placement& pl = plan.placements[f.item];
    pl.packed = true;
    pl.position = f.position;
    pl.orientation = f.orientation;
    pl.reason.clear();
    sequence.push_back(f.item);
  }
  for (int i : plan.sequence)
    if (!p.is_fixed[i]) sequence.push_back(i);
  plan.sequence = std::move(sequence);
  return plan;
}

std::vector<FixedItem> fixed_items(const Plan& plan, double margin) {
  std::vector<FixedItem> out;
  std::vector<char> listed(plan.placements.size(), 0);
  auto add = [&](int i) {
    if (i < 0 || i >= static_cast<int>(plan.placements.size()) || listed[i] || !plan.placements[i].packed) return;
    listed[i] = 1;
    out.push_back(FixedItem{i, plan.placements[i].position, plan.placements[i].orientation, margin});
  };
  for (int i : plan.sequence) add(i);
  for (int i = 0; i < static_cast<int>(plan.placements.size()); ++i) add(i);
  return out;
}

}  // namespace robopack::arrange
