// Tests of the regrouping polish (PlannerOptions::regroup): mirrors of the items of a floor
// region that holds every footprint (grown by half the clearance) wholly or not at all. It
// must keep every invariant and the gaps, never move the COG offset away from the centre,
// never change the support, and on the paper order at the CLI's settings (1 mm clearance,
// tipping check at 3 m/s^2) bring the COG offset to PSO's 0.0104 m or below.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace robopack::arrange {
namespace {

/// Smallest gap between items side by side (height ranges overlapping) and to the walls.
double smallest_gap(const Order& order, const Plan& plan) {
  double smallest = 1.0;
  const int n = static_cast<int>(order.items.size());
  for (int i = 0; i < n; ++i) {
    if (!plan.placements[static_cast<std::size_t>(i)].packed) continue;
    const Aabb a = plan.box(order, i);
    for (int k = 0; k < 2; ++k) smallest = std::min({smallest, a.min[k], order.container.size[k] - a.max[k]});
    for (int j = i + 1; j < n; ++j) {
      if (!plan.placements[static_cast<std::size_t>(j)].packed) continue;
      const Aabb b = plan.box(order, j);
      if (std::min(a.max.z(), b.max.z()) - std::max(a.min.z(), b.min.z()) <= 1e-9) continue;
      smallest = std::min(smallest, std::max(std::max(b.min.x() - a.max.x(), a.min.x() - b.max.x()),
                                             std::max(b.min.y() - a.max.y(), a.min.y() - b.max.y())));
    }
  }
  return smallest;
}

/// Compares the plan with regrouping against the one without, for the same options: both
/// valid, the same items packed, the support and the COG height unchanged (the moves only
/// mirror whole regions), the gaps kept, no more rule violations, the COG offset not higher.
void expect_regrouped_no_worse(const Order& order, PlannerOptions o, const std::string& what, double& off_on,
                               double& off_off) {
  SCOPED_TRACE(what);
  o.regroup = false;
  const Plan off = plan_robopack(order, o);
  o.regroup = true;
  const Plan on = plan_robopack(order, o);
  expect_valid(order, on, o.min_support, "regrouped");
  EXPECT_EQ(on.packed_count(), off.packed_count());
  const Metrics mon = evaluate(order, on), moff = evaluate(order, off);
  EXPECT_NEAR(mon.unsupported_area, moff.unsupported_area, 1e-9);
  EXPECT_NEAR(mon.cog_height, moff.cog_height, 1e-9);
  EXPECT_NEAR(mon.fill_height, moff.fill_height, 1e-9);
  EXPECT_LE(mon.rule_violations, moff.rule_violations);
  EXPECT_LE(mon.cog_offset, moff.cog_offset + 1e-9);
  EXPECT_GE(smallest_gap(order, on), o.clearance - 1e-9);
  off_on += mon.cog_offset;
  off_off += moff.cog_offset;
}

TEST(Regroup, PaperOrderAtTheCliSettingsReachesPsosCogOffset) {
  const Order order = paper_order();
  double on = 0, off = 0;
  for (std::uint64_t seed = 1; seed <= 11; ++seed) {
    expect_regrouped_no_worse(order, cli_like(seed), "paper seed " + std::to_string(seed), on, off);
  }
  // PSO at its default budget: 0.0104 m over the same seeds (docs/planner.md, "Figures").
  EXPECT_LE(on / 11, 0.0104) << "mean COG offset with regrouping " << on / 11 << " m, without " << off / 11;
  EXPECT_LT(on, 0.8 * off);
}

TEST(Regroup, GeneratedOrdersStayValidAndTheCogNeverMovesOut) {
  double on = 0, off = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    Order order = generate_order(g);
    PlannerOptions o = seed % 2 ? cli_like(seed) : quick(seed, 6, 2, 4);
    if (seed % 5 == 0) o.min_support = 1.0;
    if (seed % 3 == 0)  // Hard rules: a move must not break them.
      for (Rule& r : order.rules) r.hard = true;
    expect_regrouped_no_worse(order, o, "generated seed " + std::to_string(seed), on, off);
  }
  EXPECT_LT(on, off);
}

TEST(Regroup, SameSeedSamePlan) {
  const Order order = paper_order();
  const Plan a = plan_robopack(order, cli_like(4)), b = plan_robopack(order, cli_like(4));
  ASSERT_EQ(a.placements.size(), b.placements.size());
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].position, b.placements[i].position) << "item " << i;
    EXPECT_EQ(a.placements[i].orientation, b.placements[i].orientation) << "item " << i;
  }
  EXPECT_EQ(a.sequence, b.sequence);
}

}  // namespace
}  // namespace robopack::arrange
