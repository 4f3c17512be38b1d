#include "robopack/rules/engine.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

  // "Above, directly or through a stack", built only if some rule needs it: bit j of row i
  // is set when item j is above item i. Direct relation first, then its transitive closure
  // (Warshall's algorithm on bit rows: O(n^3 / 64)).
  const bool need_stack = std::any_of(order.rules.begin(), order.rules.end(), [](const Rule& r) {
    return r.relation == Relation::Above || r.relation == Relation::Below;
  });
  const std::size_t words = (order.items.size() + 63) / 64;
  std::vector<std::uint64_t> above;
  auto row = [&](int i) { return above.data() + static_cast<std::size_t>(i) * words; };
  auto test = [&](int i, int j) { return ((row(i)[j / 64] >> (j % 64)) & 1U) != 0; };
  if (need_stack) {
    above.assign(order.items.size() * words, 0);
    for (int i : packed)
      for (int j : packed)
        if (i != j && directly_above(box[i], box[j], options))
          row(i)[j / 64] |= std::uint64_t{1} << (j % 64);
    for (int k : packed)
      for (int i : packed)
        if (test(i, k))
          for (std::size_t w = 0; w < words; ++w) row(i)[w] |= row(k)[w];
  }

  for (int k = 0; k < static_cast<int>(order.rules.size()); ++k) {
    const Rule& rule = order.rules[k];
    for (int i : packed) {
      if (!types[i].intersects(rule.subject)) continue;
      for (int j : packed) {
        if (j == i || !types[j].intersects(rule.object)) continue;
        bool holds = false;
        if (rule.relation == Relation::Above)
          holds = test(i, j);
        else if (rule.relation == Relation::Below)
          holds = test(j, i);
        else
          holds = relation_holds_directly(rule.relation, box[i], box[j], rule.margin, options);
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
