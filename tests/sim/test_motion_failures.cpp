// The motion planner's reasons in the executor's "was not handled" sentences (execute_io.hpp).
#include "robopack/sim/execute_io.hpp"

#include "robopack/core/error.hpp"

#include <gtest/gtest.h>

namespace robopack::sim {
namespace {

Order three_items() {
  Order o;
  o.name = "three";
  o.container.size = Vec3(0.30, 0.25, 0.20);
  for (const char* id : {"a", "b", "c"}) {
    Item it;
    it.id = id;
    it.name = std::string("item ") + id;
    it.size = Vec3(0.10, 0.08, 0.06);
    it.mass = 0.2;
    o.items.push_back(it);
  }
  return o;
}

TEST(MotionFailures, ReadsTheFailedItemsReasonsNotTheLeftOutOnes) {
  const Order order = three_items();
  const std::string traj = R"({"format": "robopack.trajectory/1", "items": [
    {"id": "a", "index": 0, "success": true},
    {"id": "b", "index": 1, "success": false, "status": "collision-in-descent",
     "message": "θz 315°: descent to the place: collision at step 62 of 77: tool iiwa_link_7/cup vs container wall x+"},
    {"id": "c", "index": 2, "success": false, "status": "not-packed", "message": "the plan leaves it out"}]})";
  const std::map<int, std::string> why = parse_motion_failures(traj, order);
  ASSERT_EQ(why.size(), 1U);
  EXPECT_EQ(why.at(1), "collision-in-descent: θz 315°: descent to the place: collision at step 62 of 77: tool "
                       "iiwa_link_7/cup vs container wall x+");
  EXPECT_THROW(parse_motion_failures(R"({"format": "robopack.trajectory/1", "items": [{"success": false, "index": 7}]})",
                                     order),
               Error);
  EXPECT_THROW(parse_motion_failures(R"({"format": "other", "items": []})", order), Error);
}

TEST(MotionFailures, TheNotHandledSentenceSaysWhy) {
  ExecutionResult r;
  ItemExecution handled;
  handled.order_index = 0;
  handled.has_trajectory = true;
  handled.explanation = "item 1 (item a) was not picked: the cup did not seal (the cup is tilted 9°)";
  ItemExecution missing;
  missing.order_index = 1;
  missing.explanation = "item 2 (item b) was not handled: the motion planner gave no trajectory";
  r.items = {handled, missing};
  r.failures = {handled.explanation, missing.explanation, "the tool (cup_link) touched item 1 (item a)"};
  explain_missing_motions(r, {{0, "should not be used"}, {1, "no-ik: no IK at the pre-place pose"}});
  const std::string said = "item 2 (item b) was not handled: the motion planner gave no trajectory (no-ik: no IK at "
                           "the pre-place pose)";
  EXPECT_EQ(r.items[1].explanation, said);
  EXPECT_EQ(r.items[0].explanation, handled.explanation);
  ASSERT_EQ(r.failures.size(), 3U);
  EXPECT_EQ(r.failures[0], handled.explanation);
  EXPECT_EQ(r.failures[1], said);
  EXPECT_EQ(r.failures[2], "the tool (cup_link) touched item 1 (item a)");
}

}  // namespace
}  // namespace robopack::sim
