#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/planner.hpp"

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::build;
using testing::default_cell;

MotionOptions fast_options() {
  MotionOptions o;
  o.planning_time = 0.5;
  o.seed = 7;
  return o;
}

TEST(Planner, ThreeItemsSucceedAndValidate) {
  Order order;
  Plan plan;
  build({{"a", {0.10, 0.10, 0.15}, {0.06, 0.06, 0.075}},
         {"b", {0.15, 0.08, 0.20}, {0.20, 0.05, 0.10}},
         {"c", {0.20, 0.12, 0.05}, {0.16, 0.20, 0.025}}},
        order, plan);
  const MotionResult r = plan_motions(default_cell(), order, plan, fast_options());
  ASSERT_EQ(r.items.size(), 3U);
  for (const ItemMotion& m : r.items) {
    EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
    EXPECT_EQ(m.segments.size(), 6U);
    EXPECT_FALSE(m.trajectory.empty());
  }
  EXPECT_EQ(r.succeeded, 3);
  EXPECT_EQ(validate_motions(default_cell(), order, plan, r, fast_options()), "");
  const auto j = io::motion_to_json(order, default_cell(), r);
  EXPECT_EQ(j["items"].size(), 3U);
  EXPECT_EQ(j["items"][0]["status"], "success");
}

}  // namespace
}  // namespace robopack::motion
