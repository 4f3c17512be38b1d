// The independent check over the paper order and generated orders: every trajectory the
// planner outputs is re-validated densely (5 mm / 0.005 rad steps, no safety margins) for
// collisions and limits.
#include "fixtures.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/motion/planner.hpp"

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;

arrange::PlannerOptions quick_arrangement() {
  arrange::PlannerOptions o;
  o.time_limit_s = 0;  // deterministic
  o.max_generations = 8;
  return o;
}

TEST(Orders, PaperOrderAllElevenItemsHaveValidMotions) {
  const Order order = arrange::paper_order();
  const Plan plan = arrange::plan_robopack(order, quick_arrangement());
  ASSERT_EQ(plan.packed_count(), 11);
  MotionOptions o;
  o.seed = 3;
  const MotionResult r = plan_motions(default_cell(), order, plan, o);
  for (const ItemMotion& m : r.items) EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
  EXPECT_EQ(r.succeeded, 11);
  EXPECT_EQ(validate_motions(default_cell(), order, plan, r, o), "");
}

// 100 orders of 2 items; fewer under AddressSanitizer to keep the CI budget.
#if defined(__SANITIZE_ADDRESS__)
constexpr std::uint64_t kOrders = 30;
#else
constexpr std::uint64_t kOrders = 100;
#endif

TEST(Orders, GeneratedOrdersHaveValidMotions) {
  int attempted = 0, succeeded = 0;
  for (std::uint64_t seed = 1; seed <= kOrders; ++seed) {
    arrange::GeneratorOptions g;
    g.items = 2;
    g.seed = seed;
    g.paper_box = true;
    const Order order = arrange::generate_order(g);
    const Plan plan = arrange::plan_robopack(order, quick_arrangement());
    MotionOptions o;
    o.seed = seed;
    o.planning_time = 0.2;
    const MotionResult r = plan_motions(default_cell(), order, plan, o);
    attempted += r.attempted;
    succeeded += r.succeeded;
    for (const ItemMotion& m : r.items) {
      // Failures must say why.
      if (m.status != MotionStatus::Success && m.status != MotionStatus::NotPacked) {
        EXPECT_FALSE(m.message.empty());
      }
    }
    EXPECT_EQ(validate_motions(default_cell(), order, plan, r, o), "") << "order seed " << seed;
  }
  EXPECT_GT(attempted, static_cast<int>(kOrders));
  EXPECT_GE(succeeded, attempted * 95 / 100) << succeeded << " of " << attempted;
}

}  // namespace
}  // namespace robopack::motion
