// Tests of PlannerOptions::clearance: the gap kept between items beside each other and to the
// container walls, in the item planner and in block building, with support still taken from
// the real footprints.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace robopack::arrange {
namespace {

/// Every packed item is at least `gap` (less 1e-9) from each wall in x and y, and from every
/// other packed item whose height range overlaps its own (items side by side, not one on the
/// other) in x or in y. Returns the smallest such gap seen.
double expect_gaps(const Order& order, const Plan& plan, double gap, const std::string& what) {
  SCOPED_TRACE(what);
  const Vec3 box = order.container.size;
  double smallest = 1.0;
  for (int i = 0; i < static_cast<int>(order.items.size()); ++i) {
    if (!plan.placements[static_cast<std::size_t>(i)].packed) continue;
    const Aabb a = plan.box(order, i);
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(a.min[k], gap - 1e-9) << "item " << i << " near wall " << k << "-";
      EXPECT_LE(a.max[k], box[k] - gap + 1e-9) << "item " << i << " near wall " << k << "+";
      smallest = std::min({smallest, a.min[k], box[k] - a.max[k]});
    }
    for (int j = i + 1; j < static_cast<int>(order.items.size()); ++j) {
      if (!plan.placements[static_cast<std::size_t>(j)].packed) continue;
      const Aabb b = plan.box(order, j);
      if (std::min(a.max.z(), b.max.z()) - std::max(a.min.z(), b.min.z()) <= 1e-9) continue;  // Stacked.
      const double gx = std::max(b.min.x() - a.max.x(), a.min.x() - b.max.x());
      const double gy = std::max(b.min.y() - a.max.y(), a.min.y() - b.max.y());
      EXPECT_GE(std::max(gx, gy), gap - 1e-9) << "items " << i << " and " << j;
      smallest = std::min(smallest, std::max(gx, gy));
    }
  }
  return smallest;
}

TEST(Clearance, PaperOrderKeepsTheGapAndStaysValid) {
  const Order order = paper_order();
  for (const double gap : {0.0005, 0.001, 0.003}) {
    PlannerOptions o = quick(1, 12, 10);
    o.clearance = gap;
    const Plan plan = plan_robopack(order, o);
    const std::string what = "paper, clearance " + std::to_string(gap);
    expect_valid(order, plan, o.min_support, what);
    EXPECT_EQ(plan.packed_count(), 11) << what;
    const double smallest = expect_gaps(order, plan, gap, what);
    // The extreme points include the +clearance offsets: items still pack tightly at the gap.
    EXPECT_LT(smallest, gap + 1e-6) << what;
    EXPECT_EQ(evaluate(order, plan).rule_violations, 0) << what;
  }
}

TEST(Clearance, GeneratedOrdersKeepTheGapAndStayValid) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 5 + static_cast<int>(seed % 21);
    const Order order = generate_order(g);
    PlannerOptions o = quick(seed, 6, 2, 4);
    o.clearance = seed % 2 ? 0.001 : 0.004;
    if (seed % 5 == 0) o.min_support = 1.0;
    if (seed % 7 == 0) o.max_grid_candidates = 1 << 20;  // The corner grid instead of the extreme points.
    const Plan plan = plan_robopack(order, o);
    const std::string what = "generated seed " + std::to_string(seed);
    expect_valid(order, plan, o.min_support, what);
    expect_gaps(order, plan, o.clearance, what);
  }
}

TEST(Clearance, BlocksKeepTheGapBetweenItemsAndToTheWalls) {
  // BR1 problem 1 (587 x 233 x 220 cm, 112 boxes), container loading with a 2 cm gap.
  const char* text =
      "1\n 1 2502505\n 587 233 220\n 3\n 1 108 0 76 0 30 1 40\n 2 110 0 43 1 25 1 33\n"
      " 3 92 1 81 1 55 1 39\n";
  const Order order = parse_br_text(text, "br1-1").front();
  PlannerOptions o;
  o.goal = PlannerGoal::MaxVolume;
  o.min_support = 0.9;
  o.time_limit_s = 0;
  o.population = 4;
  o.max_generations = 10;
  o.clearance = 0.02;
  const Plan plan = plan_robopack(order, o);
  EXPECT_NE(plan.summary.message.find("blocks"), std::string::npos) << plan.summary.message;
  expect_valid(order, plan, o.min_support, "BR1 problem 1, clearance 2 cm");
  const double smallest = expect_gaps(order, plan, o.clearance, "BR1 problem 1, clearance 2 cm");
  EXPECT_LT(smallest, o.clearance + 1e-6);
  EXPECT_GT(evaluate(order, plan).utilization, 0.7);
}

TEST(Clearance, IsValidated) {
  PlannerOptions o;
  o.clearance = -0.001;
  try {
    o.validate();
    FAIL() << "a negative clearance was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("clearance"), std::string::npos) << e.what();
  }
  o.clearance = 0.2;
  EXPECT_THROW(plan_robopack(paper_order(), o), Error);
  // An item that fits only without the gap is unpacked with a reason.
  Order one;
  one.container.size = Vec3(0.1, 0.1, 0.1);
  Item it;
  it.id = "snug";
  it.size = Vec3(0.1, 0.1, 0.05);
  it.mass = 0.1;
  one.items.push_back(it);
  PlannerOptions q = quick(1);
  q.clearance = 0.001;
  const Plan plan = plan_robopack(one, q);
  EXPECT_FALSE(plan.placements[0].packed);
  EXPECT_FALSE(plan.placements[0].reason.empty());
}

}  // namespace
}  // namespace robopack::arrange
