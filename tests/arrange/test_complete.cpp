// Tests of completing a partly packed box (arrange/complete.hpp): fixed items never move, the
// rest is planned around and on them and keeps the planner's invariants, and bad fixed items
// are refused with their index.
#include "robopack/arrange/complete.hpp"
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace robopack::arrange {
namespace {

/// The first `count` items of `plan`'s sequence, fixed where the plan puts them.
std::vector<FixedItem> first_placed(const Plan& plan, std::size_t count, double margin = 0.0) {
  std::vector<FixedItem> f = fixed_items(plan, margin);
  f.resize(std::min(count, f.size()));
  return f;
}

void expect_fixed_kept(const Plan& plan, const std::vector<FixedItem>& fixed) {
  ASSERT_GE(plan.sequence.size(), fixed.size());
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const Placement& p = plan.placements[fixed[k].item];
    EXPECT_TRUE(p.packed);
    EXPECT_EQ(p.position, fixed[k].position) << "fixed item " << fixed[k].item << " moved";
    EXPECT_EQ(p.orientation, fixed[k].orientation);
    EXPECT_EQ(plan.sequence[k], fixed[k].item) << "fixed items come first, in the order given";
  }
}

TEST(Complete, PaperOrderHalfPlacedIsCompletedWithoutMovingIt) {
  const Order order = paper_order();
  const Plan full = plan_robopack(order, cli_like(1));
  ASSERT_EQ(full.packed_count(), static_cast<int>(order.items.size()));
  const std::vector<FixedItem> fixed = first_placed(full, order.items.size() / 2);
  const Plan rest = complete_plan(order, fixed, cli_like(2));
  expect_fixed_kept(rest, fixed);
  expect_valid(order, rest, 0.75, "paper order, half fixed");
  EXPECT_EQ(rest.packed_count(), static_cast<int>(order.items.size()));
  EXPECT_NE(rest.summary.message.find(std::to_string(fixed.size()) + " fixed"), std::string::npos);
}

TEST(Complete, GeneratedOrdersKeepTheirFixedItemsAndStayValid) {
  int complete = 0, tried = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 6 + static_cast<int>(seed % 15);
    const Order order = generate_order(g);
    const Plan full = plan_robopack(order, quick(seed, 8, 3));
    const std::vector<FixedItem> fixed = first_placed(full, 1 + seed % 5);
    const Plan rest = complete_plan(order, fixed, quick(seed + 100, 8, 3));
    expect_fixed_kept(rest, fixed);
    expect_valid(order, rest, 0.75, "seed " + std::to_string(seed));
    for (const Placement& pl : rest.placements) EXPECT_TRUE(pl.packed || !pl.reason.empty());
    ++tried;
    complete += rest.packed_count() >= full.packed_count() - 1 ? 1 : 0;
  }
  // The fixed items are where a good plan put them: the rest mostly packs as well as before.
  EXPECT_GE(complete, tried * 8 / 10);
}

/// Two 20 cm cubes "a" and "b" of 1 kg in a 450 x 250 x 250 mm box: room for them side by side
/// along x, not on each other.
Order two_cubes() {
  Order order;
  order.container.size = Vec3(0.45, 0.25, 0.25);
  Item cube;
  cube.size = Vec3(0.2, 0.2, 0.2);
  cube.mass = 1.0;
  order.items = {cube, cube};
  order.items[0].id = "a";
  order.items[1].id = "b";
  return order;
}

TEST(Complete, AnItemLandedOffMovesTheNextTargets) {
  // Two 20 cm cubes planned side by side; the first lands 15 mm off towards the second.
  const Order order = two_cubes();
  PlannerOptions o = quick(1);
  o.clearance = 0.002;
  const Plan planned = plan_robopack(order, o);
  ASSERT_EQ(planned.packed_count(), 2);
  const int first = planned.sequence[0], second = planned.sequence[1];
  FixedItem seen{first, planned.placements[first].position, planned.placements[first].orientation, 0.001};
  const double towards = planned.placements[second].position.x() > seen.position.x() ? 1.0 : -1.0;
  seen.position.x() += towards * 0.015;
  const Plan rest = complete_plan(order, {seen}, o);
  ASSERT_TRUE(rest.placements[second].packed) << rest.placements[second].reason;
  const Aabb a = fixed_box(order, seen), b = rest.box(order, second);
  // Beside it with the clearance, not into it: the target moved by the error.
  const double gap = towards > 0 ? b.min.x() - a.max.x() : a.min.x() - b.max.x();
  EXPECT_GE(gap, o.clearance - 1e-9);
  EXPECT_LE(b.min.z(), 1e-9);  // Still on the floor, beside it.
  EXPECT_GT(std::abs(rest.placements[second].position.x() - planned.placements[second].position.x()), 0.01);
}

TEST(Complete, AnItemThatNoLongerFitsIsLeftOutWithTheReason) {
  // The first cube landed in the middle: the second no longer fits beside it, nor on it.
  const Order order = two_cubes();
  const FixedItem middle{0, Vec3(0.225, 0.125, 0.1), Orientation::WDH, 0.0};
  const Plan rest = complete_plan(order, {middle}, quick(1));
  expect_fixed_kept(rest, {middle});
  EXPECT_FALSE(rest.placements[1].packed);
  EXPECT_NE(rest.placements[1].reason.find("no room left"), std::string::npos) << rest.placements[1].reason;
}

TEST(Complete, EveryItemFixedIsThePlanAsGiven) {
  const Order order = paper_order();
  const Plan full = plan_robopack(order, quick(4));
  const std::vector<FixedItem> fixed = fixed_items(full);
  const Plan same = complete_plan(order, fixed, quick(5));
  expect_fixed_kept(same, fixed);
  EXPECT_EQ(same.sequence, full.sequence);
}

TEST(Complete, SameSeedSamePlan) {
  GeneratorOptions g;
  g.seed = 11;
  g.items = 16;
  const Order order = generate_order(g);
  const Plan full = plan_robopack(order, quick(2, 10, 4));
  const std::vector<FixedItem> fixed = first_placed(full, 4, 0.002);
  const Plan a = complete_plan(order, fixed, quick(9, 10, 4));
  const Plan b = complete_plan(order, fixed, quick(9, 10, 4));
  ASSERT_EQ(a.sequence, b.sequence);
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].packed, b.placements[i].packed);
    EXPECT_EQ(a.placements[i].position, b.placements[i].position);
  }
}

TEST(Complete, TheMarginIsKeptFree) {
  GeneratorOptions g;
  g.seed = 5;
  g.items = 12;
  const Order order = generate_order(g);
  const Plan full = plan_robopack(order, quick(1));
  const std::vector<FixedItem> fixed = first_placed(full, 3, 0.004);
  const Plan rest = complete_plan(order, fixed, quick(1));
  for (const FixedItem& f : fixed) {
    const Aabb grown = fixed_box(order, f);
    for (std::size_t i = 0; i < rest.placements.size(); ++i) {
      if (!rest.placements[i].packed || i == static_cast<std::size_t>(f.item)) continue;
      if (std::any_of(fixed.begin(), fixed.end(), [&](const FixedItem& o) { return o.item == static_cast<int>(i); }))
        continue;
      const Aabb b = rest.box(order, static_cast<int>(i));
      const Vec3 lo = grown.min.cwiseMax(b.min), hi = grown.max.cwiseMin(b.max);
      EXPECT_FALSE((hi - lo).minCoeff() > 1e-6) << "item " << i << " is inside the margin of " << f.item;
    }
  }
}

TEST(Complete, BadFixedItemsAreRefusedWithTheirIndex) {
  const Order order = paper_order();
  const Plan full = plan_robopack(order, quick(1));
  std::vector<FixedItem> fixed = first_placed(full, 2);
  auto refused = [&](std::vector<FixedItem> f, const std::string& want) {
    try {
      (void)complete_plan(order, f, quick(1));
      ADD_FAILURE() << "accepted; wanted: " << want;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  auto f = fixed;
  f[1].item = 99;
  refused(f, "fixed[1].item: 99 is not an item of the order");
  f = fixed;
  f[1].item = f[0].item;
  refused(f, "is already fixed[0]");
  f = fixed;
  f[0].position.x() = std::nan("");
  refused(f, "fixed[0].position: must be finite");
  f = fixed;
  f[0].margin = -0.001;
  refused(f, "fixed[0].margin");
  f = fixed;
  f[1].position.y() += order.container.size.y();
  refused(f, "beyond the container in y");
  f = fixed;
  f[0].position.z() -= 0.02;  // Into the floor.
  refused(f, "beyond the container in z");
}

}  // namespace
}  // namespace robopack::arrange
