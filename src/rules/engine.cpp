#include "robopack/rules/engine.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace robopack::rules {

namespace {

/// Whether the footprints of `a` and `b` overlap with positive area (each side > min_overlap).
bool footprints_overlap(const Aabb& a, const Aabb& b, double min_overlap) {
  for (int k = 0; k < 2; ++k)
    if (interval_overlap(a.min[k], a.max[k], b.min[k], b.max[k]) <= min_overlap) return false;
  return true;
}

/// Whether `other` rests on `subject`: its bottom touches the subject's top.
bool rests_on(const Aabb& other, const Aabb& subject, const RuleOptions& o) {
  return std::abs(other.min.z() - subject.max.z()) <= o.contact_tolerance &&
         footprints_overlap(subject, other, o.min_overlap);
}

/// Whether `other` lies directly higher than `subject` with overlapping footprints.
bool directly_above(const Aabb& subject, const Aabb& other, const RuleOptions& o) {
  return other.min.z() >= subject.max.z() - o.contact_tolerance &&
         footprints_overlap(subject, other, o.min_overlap);
}

bool grown_intersect(const Aabb& a, const Aabb& b, double margin, double min_overlap) {
  const Aabb ga = a.inflated(margin), gb = b.inflated(margin);
  for (int k = 0; k < 3; ++k)
    if (interval_overlap(ga.min[k], ga.max[k], gb.min[k], gb.max[k]) <= min_overlap) return false;
  return true;
}

void check_plan(const Order& order, const Plan& plan) {
  if (plan.placements.size() != order.items.size())
    throw Error("plan.placements: has " + std::to_string(plan.placements.size()) +
                " entries, the order has " + std::to_string(order.items.size()) + " items");
  for (std::size_t i = 0; i < plan.placements.size(); ++i)
    if (static_cast<int>(plan.placements[i].orientation) >= kOrientationCount)
      throw Error("plan.placements[" + std::to_string(i) + "].orientation: invalid value " +
                  std::to_string(static_cast<int>(plan.placements[i].orientation)));
}

}  // namespace

bool relation_holds_directly(Relation relation, const Aabb& subject, const Aabb& other,
                             double margin, const RuleOptions& options) {
  switch (relation) {
    case Relation::OnTopOf:
      return rests_on(other, subject, options);
    case Relation::Under:
      return rests_on(subject, other, options);
    case Relation::Above:
      return directly_above(subject, other, options);
    case Relation::Below:
      return directly_above(other, subject, options);
    case Relation::Around:
      return grown_intersect(subject, other, margin, options.min_overlap);
  }
  throw Error("relation: unknown value " + std::to_string(static_cast<int>(relation)));
}

std::vector<Violation> find_violations(const Order& order, const Plan& plan,
                                       const RuleOptions& options) {
  check_plan(order, plan);
  const int n = static_cast<int>(order.items.size());
  std::vector<Violation> out;
  if (order.rules.empty()) return out;

  // Packed items, their boxes and normalised types.
  std::vector<int> packed;
  std::vector<Aabb> box(order.items.size());
  std::vector<TypeSet> types(order.items.size());
  for (int i = 0; i < n; ++i) {
    types[i] = normalized_types(order.items[i].types);
    if (!plan.placements[i].packed) continue;
    packed.push_back(i);
    box[i] = plan.box(order, i);
  }

  // The "directly above" graph, built only if some rule needs it: up[i] lists the items
  // directly above i, down[i] those directly below it.
  const bool need_stack = std::any_of(order.rules.begin(), order.rules.end(), [](const Rule& r) {
    return r.relation == Relation::Above || r.relation == Relation::Below;
  });
  std::vector<std::vector<int>> up, down;
  if (need_stack) {
    up.resize(order.items.size());
    down.resize(order.items.size());
    for (int i : packed)
      for (int j : packed)
        if (i != j && directly_above(box[i], box[j], options)) {
          up[i].push_back(j);
          down[j].push_back(i);
        }
  }

  // Items reachable from `start` along `graph` (excluding `start` itself unless on a cycle).
  std::vector<char> seen(order.items.size());
  std::vector<int> stack;
  auto reach = [&](int start, const std::vector<std::vector<int>>& graph) {
    std::fill(seen.begin(), seen.end(), 0);
    stack.assign(graph[start].begin(), graph[start].end());
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (seen[v]) continue;
      seen[v] = 1;
      for (int w : graph[v])
        if (!seen[w]) stack.push_back(w);
    }
  };

  for (int k = 0; k < static_cast<int>(order.rules.size()); ++k) {
    const Rule& rule = order.rules[k];
    for (int i : packed) {
      if (!types[i].intersects(rule.subject)) continue;
      const bool stacked = rule.relation == Relation::Above || rule.relation == Relation::Below;
      if (stacked) reach(i, rule.relation == Relation::Above ? up : down);
      for (int j : packed) {
        if (j == i || !types[j].intersects(rule.object)) continue;
        const bool holds =
            stacked ? seen[j] != 0
                    : relation_holds_directly(rule.relation, box[i], box[j], rule.margin, options);
        if (holds) out.push_back({k, i, j});
      }
    }
  }
  return out;  // Sorted by construction: rule, then item, then other.
}

double penalty_sum(const Order& order, const std::vector<Violation>& violations) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(violations.size());
  for (const Violation& v : violations) {
    if (v.rule < 0 || v.rule >= static_cast<int>(order.rules.size()))
      throw Error("violation.rule: index " + std::to_string(v.rule) + " outside the order's " +
                  std::to_string(order.rules.size()) + " rules");
    pairs.emplace_back(v.rule, v.item);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  double c = 0.0;
  for (const auto& [rule, item] : pairs) c += order.rules[rule].penalty;
  return c;
}

int violated_pairs(const std::vector<Violation>& violations) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(violations.size());
  for (const Violation& v : violations) pairs.emplace_back(v.rule, v.item);
  std::sort(pairs.begin(), pairs.end());
  return static_cast<int>(std::unique(pairs.begin(), pairs.end()) - pairs.begin());
}

}  // namespace robopack::rules
