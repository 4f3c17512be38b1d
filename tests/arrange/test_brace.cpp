// Tests of the bracing against the transport's last push (PlannerOptions::tip_last_push): an
// item that may tip gets a holder on the side the last push throws it to, by mirrors and
// slides of whole regions that keep every invariant; and the option is validated.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace robopack::arrange {
namespace {

TEST(Brace, ThinItemGetsAHolderOnThePushSide) {
  // 35 cm wide: about 10 cm are left free along x, so the thin item has a holder on one side only.
  const Order order = thin_and_cube(0.35);
  const double hold = 0.001 + 0.003;
  int unbraced = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    for (const double push : {1.0, -1.0}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", push " + std::to_string(push));
      PlannerOptions o = quick(seed);
      o.clearance = 0.001;
      o.tip_acceleration = 3.0;
      o.tip_last_push = Vec2(push, 0.0);
      const Plan plan = plan_robopack(order, o);
      expect_valid(order, plan, o.min_support, "braced");
      ASSERT_EQ(plan.packed_count(), 2);
      // Without bracing the search leaves the thin item at its -x wall on some seeds.
      o.tip_last_push = Vec2::Zero();
      unbraced += free_tipping_sides(order, plan_robopack(order, o), 3.0, hold, Vec2(push, 0.0));
      o.tip_last_push = Vec2(push, 0.0);
      EXPECT_EQ(free_tipping_sides(order, plan, 3.0, hold, o.tip_last_push), 0)
          << "thin x " << plan.box(order, 0).min.x() << ".." << plan.box(order, 0).max.x() << ", cube x "
          << plan.box(order, 1).min.x() << ".." << plan.box(order, 1).max.x();
    }
  RecordProperty("free_push_sides_unbraced", unbraced);
  EXPECT_GT(unbraced, 0) << "the case should need bracing";
}

// Over seeded generated orders at the CLI's settings: the braced plans stay valid, pack the
// same items with the same support, COG height and fill height (the moves only mirror or slide
// whole regions), keep the gaps and the rule violations, and leave clearly fewer sides free that
// face the push and could tip (measured: 8 against 28). Making brace() a no-op fails this test.
TEST(Brace, GeneratedOrdersStayValidAndFewerPushSidesAreFree) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    SCOPED_TRACE("order seed " + std::to_string(seed));
    GeneratorOptions g;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    g.seed = seed;
    const Order order = generate_order(g);
    PlannerOptions o = cli_like(1);
    const Plan off = plan_robopack(order, o);
    o.tip_last_push = Vec2(1.0, 1.0);
    const Plan on = plan_robopack(order, o);
    expect_valid(order, on, o.min_support, "braced");
    ASSERT_EQ(on.packed_count(), off.packed_count());
    const Metrics mon = evaluate(order, on), moff = evaluate(order, off);
    EXPECT_NEAR(mon.unsupported_area, moff.unsupported_area, 1e-9);
    EXPECT_NEAR(mon.cog_height, moff.cog_height, 1e-9);
    EXPECT_NEAR(mon.fill_height, moff.fill_height, 1e-9);
    EXPECT_LE(mon.rule_violations, moff.rule_violations);
    const double hold = o.clearance + 0.003;
    with += free_tipping_sides(order, on, 3.0, hold, o.tip_last_push);
    without += free_tipping_sides(order, off, 3.0, hold, o.tip_last_push);
  }
  RecordProperty("free_push_sides_braced", with);
  RecordProperty("free_push_sides_unbraced", without);
  EXPECT_GT(without, 0) << "the orders should need bracing";
  EXPECT_LE(2 * with, without) << "braced " << with << " free sides facing the push, unbraced " << without;
}

TEST(Brace, OptionIsValidated) {
  PlannerOptions o;
  o.tip_last_push = Vec2(0.5, 0.0);
  try {
    o.validate();
    FAIL() << "tip_last_push.x 0.5 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tip_last_push.x"), std::string::npos) << e.what();
  }
  o.tip_last_push = Vec2(1.0, -2.0);
  EXPECT_THROW(o.validate(), Error);
  o.tip_last_push = Vec2(-1.0, 1.0);
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace robopack::arrange
