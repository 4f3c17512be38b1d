// Tests of robopack's arrangement planner: its invariants over many seeded generated
// orders, the paper order, determinism, orientation restrictions and unpacked reasons.
#include "robopack/arrange/complete.hpp"
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"
#include "robopack/rules/engine.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace robopack::arrange {
namespace {

TEST(Planner, PaperOrderAllPackedWithoutViolations) {
  const Order order = paper_order();
  PlannerOptions o;  // The defaults (seed 1), on an iteration budget only.
  o.time_limit_s = 0;
  const Plan plan = plan_robopack(order, o);
  expect_valid(order, plan, o.min_support, "paper");
  EXPECT_EQ(plan.packed_count(), 11);
  const Metrics m = evaluate(order, plan);
  EXPECT_EQ(m.rule_violations, 0);
  EXPECT_LE(m.unsupported_area, 0.005);
  EXPECT_EQ(plan.summary.planner, "robopack");
  EXPECT_GT(plan.summary.evaluations, 0);
}

// Polishing (PlannerOptions::polish_moves) on the paper order: the plan stays valid, the COG
// offset falls (measured with 150 moves: 0.0095 -> 0.0013 m over seeds 1-11), and with the
// tipping check on it never takes a move that raises the tipping risk (see test_tipping).
TEST(Planner, PolishingCentresTheCogAndKeepsTheTippingRisk) {
  const Order order = paper_order();
  double off_with = 0, off_without = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlannerOptions o;
    o.seed = seed;
    o.time_limit_s = 0;
    o.regroup = false;  // Polishing's own effect (regrouping alone: see test_regroup).
    o.polish_moves = 150;
    const Plan with = plan_robopack(order, o);
    expect_valid(order, with, o.min_support, "polished, seed " + std::to_string(seed));
    EXPECT_EQ(with.packed_count(), 11);
    EXPECT_EQ(evaluate(order, with).rule_violations, 0);
    o.polish_moves = 0;
    off_with += evaluate(order, with).cog_offset;
    off_without += evaluate(order, plan_robopack(order, o)).cog_offset;
  }
  EXPECT_LT(off_with, 0.5 * off_without) << "summed COG offset with polishing " << off_with << " m, without " << off_without;
  PlannerOptions bad;
  bad.polish_moves = -1;
  try {
    bad.validate();
    FAIL() << "a negative polish_moves was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("polish_moves"), std::string::npos) << e.what();
  }
}

// PlannerOptions::perfect_generations: with the tipping check on, once every item is packed
// without penalty the search runs at most that many more generations (2 by default); without
// the cap the tipping risk in the secondary cost keeps restarting the stall counter (on the
// paper order up to 20 generations, 340 decodes).
TEST(Planner, TippingCheckStopsPerfectGenerationsAfterTheCap) {
  const Order order = paper_order();
  std::int64_t sum_capped = 0, sum_free = 0;
  for (std::uint64_t seed = 1; seed <= 11; ++seed) {
    PlannerOptions o;
    o.seed = seed;
    o.time_limit_s = 0;
    o.clearance = 0.001;
    o.tip_acceleration = 3.0;
    const Plan capped = plan_robopack(order, o);
    expect_valid(order, capped, o.min_support, "capped, seed " + std::to_string(seed));
    EXPECT_EQ(capped.packed_count(), 11);
    o.perfect_generations = o.max_generations;
    const Plan free = plan_robopack(order, o);
    EXPECT_LE(capped.summary.iterations, free.summary.iterations) << "seed " << seed;
    sum_capped += capped.summary.iterations;
    sum_free += free.summary.iterations;
  }
  EXPECT_LT(sum_capped, sum_free) << "generations over seeds 1-11, capped " << sum_capped << ", free " << sum_free;
  PlannerOptions bad;
  bad.perfect_generations = -1;
  try {
    bad.validate();
    FAIL() << "a negative perfect_generations was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("perfect_generations"), std::string::npos) << e.what();
  }
}

TEST(Planner, InvariantsOverGeneratedOrders) {
  int fully = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 5 + static_cast<int>(seed % 21);
    Order order = generate_order(g);
    // Every third order makes the rules hard; every fifth asks for full support.
    if (seed % 3 == 0)
      for (Rule& r : order.rules) r.hard = true;
    PlannerOptions o = quick(seed, 6, 2, 4);
    if (seed % 5 == 0) o.min_support = 1.0;
    const Plan plan = plan_robopack(order, o);
    expect_valid(order, plan, o.min_support, "seed " + std::to_string(seed));
    fully += plan.packed_count() == static_cast<int>(order.items.size()) ? 1 : 0;
  }
  EXPECT_GE(fully, 60);  // The generator leaves room; most orders pack completely.
}

TEST(Planner, DeterministicForASeed) {
  GeneratorOptions g;
  g.seed = 7;
  g.items = 18;
  const Order order = generate_order(g);
  const Plan a = plan_robopack(order, quick(3, 10, 5));
  const Plan b = plan_robopack(order, quick(3, 10, 5));
  ASSERT_EQ(a.placements.size(), b.placements.size());
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].packed, b.placements[i].packed);
    EXPECT_EQ(a.placements[i].orientation, b.placements[i].orientation);
    EXPECT_EQ(a.placements[i].position, b.placements[i].position);
  }
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.summary.evaluations, b.summary.evaluations);
}

TEST(Planner, RespectsThisSideUp) {
  Order order = paper_order();
  for (Item& it : order.items) it.orientations = OrientationSet::keeping_vertical(2);
  const Plan plan = plan_robopack(order, quick(2));
  expect_valid(order, plan, 0.75, "upright");
  for (const Placement& p : plan.placements)
    if (p.packed) {
      EXPECT_EQ(vertical_dimension(p.orientation), 2);
    }
}

TEST(Planner, UnpackedItemsCarryTheirReason) {
  Order order;
  order.container.size = Vec3(0.3, 0.2, 0.2);
  Item big;
  big.id = "big";
  big.size = Vec3(0.4, 0.1, 0.1);  // Longer than every container side.
  big.mass = 1;
  order.items.push_back(big);
  for (int k = 0; k < 6; ++k) {
    Item it;
    it.id = "c" + std::to_string(k);
    it.size = Vec3(0.15, 0.2, 0.1);  // Four fill the box exactly; two are left over.
    it.mass = 1;
    order.items.push_back(it);
  }
  const Plan plan = plan_robopack(order, quick(1));
  expect_valid(order, plan, 0.75, "reasons");
  EXPECT_FALSE(plan.placements[0].packed);
  EXPECT_NE(plan.placements[0].reason.find("does not fit"), std::string::npos) << plan.placements[0].reason;
  EXPECT_EQ(plan.packed_count(), 4);
  for (std::size_t i = 1; i < plan.placements.size(); ++i)
    if (!plan.placements[i].packed) {
      EXPECT_NE(plan.placements[i].reason.find("no room"), std::string::npos) << plan.placements[i].reason;
    }
}

TEST(Planner, HardRuleKeepsRigidItemsOffOthers) {
  // Nothing under a rigid item, hard: rigid items go to the floor only; one 0.2 x 0.2 floor
  // holds four 0.1 x 0.1 bases, so of six rigid cubes two stay out, blamed on the rule.
  Order order;
  order.container.size = Vec3(0.2, 0.2, 0.3);
  Rule r = paper_rules()[0];
  r.hard = true;
  order.rules = {r};
  for (int k = 0; k < 6; ++k) {
    Item it;
    it.id = "r" + std::to_string(k);
    it.size = Vec3(0.1, 0.1, 0.1);
    it.mass = 1;
    it.types = TypeSet::of(HandlingType::Rigid);
    order.items.push_back(it);
  }
  const Plan plan = plan_robopack(order, quick(1));
  expect_valid(order, plan, 0.75, "hard rigid");
  EXPECT_EQ(plan.packed_count(), 4);
  for (const Placement& p : plan.placements) {
    if (p.packed) {
      EXPECT_NEAR(p.position.z(), 0.05, 1e-12);
    } else {
      EXPECT_NE(p.reason.find("nothing-under-rigid"), std::string::npos) << p.reason;
    }
  }
}

TEST(Planner, SoftRulesAvoidedWhenRoomAllows) {
  // A deformable and a rigid item: room on the floor for both, so neither is stacked.
  Order order = paper_order();
  const Plan plan = plan_robopack(order, quick(5, 20, 40, 300));
  EXPECT_EQ(rules::find_violations(order, plan).size(), 0U);
}

TEST(Planner, NotGraspableFromAbovePackedFirst) {
  Order order = paper_order();
  order.items[6].graspable_from_top = false;  // Baby wipes.
  const Plan plan = plan_robopack(order, quick(1));
  expect_valid(order, plan, 0.75, "grasp");
  ASSERT_FALSE(plan.sequence.empty());
  EXPECT_EQ(plan.sequence.front(), 6);
}

TEST(Planner, MaxVolumeFillsTheBoxBest) {
  // 0.3 x 0.2 x 0.2 box; items 0.2 x 0.2 x 0.2 (one fits) and 0.1 x 0.2 x 0.2 (two fit):
  // the most volume is the big one plus one small one, a full box.
  Order order;
  order.container.size = Vec3(0.3, 0.2, 0.2);
  for (int k = 0; k < 2; ++k) {
    Item it;
    it.id = "big" + std::to_string(k);
    it.size = Vec3(0.2, 0.2, 0.2);
    it.mass = 1;
    order.items.push_back(it);
  }
  for (int k = 0; k < 2; ++k) {
    Item it;
    it.id = "small" + std::to_string(k);
    it.size = Vec3(0.1, 0.2, 0.2);
    it.mass = 1;
    order.items.push_back(it);
  }
  PlannerOptions o = quick(1, 10, 10);
  o.goal = PlannerGoal::MaxVolume;
  o.min_support = 1.0;
  const Plan plan = plan_robopack(order, o);
  expect_valid(order, plan, 1.0, "max volume");
  EXPECT_NEAR(evaluate(order, plan).utilization, 1.0, 1e-9);
}

TEST(Planner, MultiBoxAndSmallestBox) {
  GeneratorOptions g;
  g.seed = 11;
  g.items = 25;
  g.paper_box = true;
  const Order order = generate_order(g);
  const MultiPlan mp = plan_multi(order, quick(1, 6, 2));
  ASSERT_GE(mp.plans.size(), 1U);
  std::size_t total = mp.unpacked.size();
  for (std::size_t k = 0; k < mp.plans.size(); ++k) {
    expect_valid(mp.orders[k], mp.plans[k], 0.75, "box " + std::to_string(k));
    total += static_cast<std::size_t>(mp.plans[k].packed_count());
  }
  EXPECT_EQ(total, order.items.size());

  const Order paper = paper_order();
  const BoxChoice c = plan_smallest_box(
      paper, {Vec3(0.6, 0.5, 0.5), Vec3(0.1, 0.1, 0.1), Vec3(0.32, 0.27, 0.36)}, quick(1, 12, 10));
  EXPECT_EQ(c.box, 2);
  EXPECT_EQ(c.plan.packed_count(), 11);
  EXPECT_THROW(plan_smallest_box(paper, {}, quick(1)), Error);
}

TEST(Planner, OptionsAreValidated) {
  PlannerOptions o;
  o.min_support = 1.5;
  EXPECT_THROW(o.validate(), Error);
  try {
    o.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("min_support"), std::string::npos);
  }
  o = PlannerOptions{};
  o.population = 2;
  EXPECT_THROW(plan_robopack(paper_order(), o), Error);
}

TEST(Planner, PlacementFilterKeepsItemsOutOfVetoedRegions) {
  const Order order = paper_order();
  // Forbid floor positions within 5 cm of the left wall for every item (as if the robot could
  // not reach them), and item 0 anywhere touching the right wall.
  const auto allowed = [&](int item, const Aabb& b) {
    if (b.min.z() < 1e-9 && b.min.x() < 0.05) return false;
    if (item == 0 && b.max.x() > order.container.size.x() - 1e-6) return false;
    return true;
  };
  PlannerOptions o = quick(1);
  int calls = 0;
  o.accept = [&](int item, const Aabb& b) {
    ++calls;
    return allowed(item, b);
  };
  const Plan plan = plan_robopack(order, o);
  expect_valid(order, plan, 0.75, "filtered");
  EXPECT_GT(calls, 0);
  for (int i = 0; i < static_cast<int>(order.items.size()); ++i)
    if (plan.placements[static_cast<std::size_t>(i)].packed) {
      EXPECT_TRUE(allowed(i, plan.box(order, i))) << "item " << i;
    }
}

TEST(Planner, PlacementFilterRejectingEverythingGivesAReason) {
  const Order order = paper_order();
  PlannerOptions o = quick(1);
  o.accept = [](int item, const Aabb&) { return item != 3; };
  const Plan plan = plan_robopack(order, o);
  EXPECT_FALSE(plan.placements[3].packed);
  EXPECT_NE(plan.placements[3].reason.find("placement filter"), std::string::npos) << plan.placements[3].reason;
  EXPECT_EQ(plan.packed_count(), 10);
}

// BR1 problem 1 (Bischoff & Ratcliff thpack1.txt): 587 x 233 x 220 cm, 3 box types, 112 boxes.
const char* kBr1Problem1 =
    "1\n 1 2502505\n 587 233 220\n 3\n 1 108 0 76 0 30 1 40\n 2 110 0 43 1 25 1 33\n"
    " 3 92 1 81 1 55 1 39\n";

PlannerOptions loading(std::uint64_t seed, int constructions) {
  PlannerOptions o;
  o.goal = PlannerGoal::MaxVolume;
  o.min_support = 1.0;
  o.center_cog = false;
  o.time_limit_s = 0;  // The construction budget only: reproducible.
  o.population = 4;
  o.max_generations = constructions / 4;
  o.seed = seed;
  return o;
}

TEST(Blocks, ContainerLoadingIsFullySupportedAndDense) {
  const Order order = parse_br_text(kBr1Problem1, "br1-1").front();
  const Plan plan = plan_robopack(order, loading(1, 200));  // MaxVolume without rules: blocks.
  EXPECT_NE(plan.summary.message.find("blocks"), std::string::npos) << plan.summary.message;
  expect_valid(order, plan, 1.0, "BR1 problem 1");
  const Metrics m = evaluate(order, plan);
  EXPECT_NEAR(m.min_support_ratio, 1.0, 1e-9);
  EXPECT_GT(m.utilization, 0.85);  // Greedy plus a few pilot steps; BR1's mean is ~92 % at 1 s.
  for (std::size_t i = 0; i < plan.placements.size(); ++i) {
    const Placement& p = plan.placements[i];
    // Vertical flags: only the dimensions flagged may stand vertical.
    EXPECT_TRUE(order.items[i].orientations.contains(p.orientation));
  }
  // Same seed and budget, same plan.
  const Plan again = plan_robopack(order, loading(1, 200));
  for (std::size_t i = 0; i < plan.placements.size(); ++i) {
    EXPECT_EQ(plan.placements[i].packed, again.placements[i].packed);
    EXPECT_TRUE(plan.placements[i].position.isApprox(again.placements[i].position)) << i;
  }
}

TEST(Blocks, RulesUseTheItemPlannerAndFilterIsHonoured) {
  // With an active rule MaxVolume keeps to the item-by-item planner.
  GeneratorOptions g;
  g.seed = 5;
  g.items = 12;
  const Order rules_order = generate_order(g);
  PlannerOptions o = quick(1);
  o.goal = PlannerGoal::MaxVolume;
  EXPECT_EQ(plan_robopack(rules_order, o).summary.message.find("blocks"), std::string::npos);

  // The veto holds in block building: nothing in the left 30 cm of the container.
  const Order order = parse_br_text(kBr1Problem1, "br1-1").front();
  PlannerOptions f = loading(2, 40);
  f.center_cog = true;
  int calls = 0;
  f.accept = [&](int, const Aabb& b) {
    ++calls;
    return b.min.x() >= 0.3 - 1e-9;
  };
  const Plan plan = plan_blocks(order, f);
  expect_valid(order, plan, 1.0, "filtered blocks");
  EXPECT_GT(calls, 0);
  EXPECT_GT(plan.packed_count(), 0);
  for (int i = 0; i < static_cast<int>(order.items.size()); ++i)
    if (plan.placements[static_cast<std::size_t>(i)].packed) {
      EXPECT_GE(plan.box(order, i).min.x(), 0.3 - 1e-6) << "item " << i;
    } else {
      EXPECT_FALSE(plan.placements[static_cast<std::size_t>(i)].reason.empty());
    }
}

TEST(Planner, SearchesOnWhileAnItemThatFitsIsLeftOut) {
  // Tight generated orders at the CLI's settings: where 3 generations leave items out, up to 30
  // go on, and pack more items over all (per order the local search after it can end lower).
  int base_packed = 0, more_packed = 0, extended = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 20 + static_cast<int>(seed % 6);
    Order order = generate_order(g);
    order.container.size *= 0.85;  // tighter than the generator's 40-60 % fill
    PlannerOptions o = cli_like(seed);
    o.max_generations = 3;
    o.population = 8;
    const Plan base = plan_robopack(order, o);
    o.unpacked_generations = 30;
    const Plan more = plan_robopack(order, o);
    expect_valid(order, more, o.min_support, "seed " + std::to_string(seed));
    EXPECT_LE(more.summary.iterations, 30);
    extended += more.summary.iterations > 3 ? 1 : 0;
    base_packed += base.packed_count();
    more_packed += more.packed_count();
  }
  EXPECT_GE(extended, 3);
  EXPECT_GT(more_packed, base_packed);
  // An order whose items all fit at once spends nothing more.
  const Order paper = paper_order();
  PlannerOptions o = cli_like(1);
  const Plan a = plan_robopack(paper, o);
  ASSERT_EQ(a.packed_count(), static_cast<int>(paper.items.size()));
  o.unpacked_generations = 400;
  const Plan b = plan_robopack(paper, o);
  EXPECT_EQ(b.summary.iterations, a.summary.iterations);
  EXPECT_EQ(b.summary.evaluations, a.summary.evaluations);
}

TEST(Planner, AnItemThatFitsNowhereDoesNotExtendTheSearch) {
  Order order = paper_order();
  Item huge = order.items[0];
  huge.id = "huge";
  huge.size = Vec3(1.0, 1.0, 1.0);  // larger than the box in every orientation
  order.items.push_back(huge);
  PlannerOptions o = quick(1, 8, 3);
  o.unpacked_generations = 400;
  const Plan p = plan_robopack(order, o);
  EXPECT_FALSE(p.placements.back().packed);
  EXPECT_EQ(p.packed_count(), static_cast<int>(order.items.size()) - 1);
  EXPECT_LT(p.summary.iterations, 400);  // it stopped once every item that fits was packed
}

TEST(Planner, ADeformableItemRestsOnLessSupportThanARigidOne) {
  // A 300 x 200 x 50 mm bag over a 180 mm wide block and a lower 120 mm one beside it (both
  // already in the box): it rests on the block alone, 60 % of its base.
  Order order;
  order.container.size = Vec3(0.30, 0.20, 0.20);
  Item block;
  block.id = "block";
  block.size = Vec3(0.18, 0.20, 0.10);
  block.mass = 1.0;
  Item low = block;
  low.id = "low";
  low.size = Vec3(0.12, 0.20, 0.08);
  Item bag;
  bag.id = "bag";
  bag.size = Vec3(0.30, 0.20, 0.05);
  bag.mass = 0.3;
  bag.types = TypeSet::of(HandlingType::Deformable);
  bag.orientations = OrientationSet::none();
  bag.orientations.insert(Orientation::WDH);
  order.items = {block, low, bag};
  const std::vector<FixedItem> floor = {{0, Vec3(0.09, 0.10, 0.05), Orientation::WDH, 0.0},
                                        {1, Vec3(0.24, 0.10, 0.04), Orientation::WDH, 0.0}};
  PlannerOptions o = quick(1);
  const Plan strict = complete_plan(order, floor, o);
  EXPECT_FALSE(strict.placements[2].packed);
  EXPECT_NE(strict.placements[2].reason.find("at least 75 %"), std::string::npos) << strict.placements[2].reason;
  o.deformable_min_support = 0.5;
  const Plan soft = complete_plan(order, floor, o);
  ASSERT_TRUE(soft.placements[2].packed) << soft.placements[2].reason;
  const Metrics m = evaluate(order, soft);
  EXPECT_EQ(m.unstable_items, 0);
  EXPECT_NEAR(m.min_support_ratio, 0.6, 1e-6);
  // A rigid item of the bag's size keeps the 75 %, with the reason saying so.
  order.items[2].types = TypeSet::of(HandlingType::Rigid);
  const Plan rigid = complete_plan(order, floor, o);
  EXPECT_FALSE(rigid.placements[2].packed);
  o.min_support = 0.4;  // the lower of the two applies
  order.items[2].types = TypeSet::of(HandlingType::Deformable);
  EXPECT_TRUE(complete_plan(order, floor, o).placements[2].packed);
  o.deformable_min_support = 1.5;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace robopack::arrange
