// Tests of the side-grasp access veto (arrange/grasp_access.hpp): the column beside a vertical
// face of an item not graspable from above must be inside the walls and clear of placed items.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/grasp_access.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <string>

namespace robopack::arrange {
namespace {

const Vec3 kBox(0.32, 0.27, 0.36);

Aabb at(const Vec3& min, const Vec3& size) { return Aabb{min, min + size}; }

TEST(GraspAccess, AWallOnEverySideBlocksThatFace) {
  const Vec3 s(0.10, 0.08, 0.12);
  const GraspAccessOptions o;
  // Against each wall in turn, in the middle of the other axis: that face is blocked, the
  // opposite one is free.
  const double mx = 0.5 * (kBox.x() - s.x()), my = 0.5 * (kBox.y() - s.y());
  struct Case { Vec3 min; int blocked, open; };
  for (const Case& c : {Case{Vec3(kBox.x() - s.x(), my, 0), 0, 1}, Case{Vec3(0, my, 0), 1, 0},
                        Case{Vec3(mx, kBox.y() - s.y(), 0), 2, 3}, Case{Vec3(mx, 0, 0), 3, 2}}) {
    const Aabb b = at(c.min, s);
    EXPECT_FALSE(side_access_free(b, c.blocked, kBox, {}, o)) << kSideFaces[c.blocked];
    EXPECT_TRUE(side_access_free(b, c.open, kBox, {}, o)) << kSideFaces[c.open];
  }
  // A few millimetres from the wall is still too close for the cup and tube (5.5 cm).
  EXPECT_FALSE(side_access_free(at(Vec3(0.03, my, 0), s), 1, kBox, {}, o));
  EXPECT_FALSE(side_access_free(at(Vec3(0.08, my, 0), s), 1, kBox, {}, o));  // the housing's head room (0.09 m)
  EXPECT_TRUE(side_access_free(at(Vec3(0.10, my, 0), s), 1, kBox, {}, o));
  EXPECT_TRUE(side_access_free(at(Vec3(0.06, my, 0), Vec3(0.10, 0.08, 0.20)), 1, kBox, {}, o));  // head above the rim
  // In a box that leaves less than the column's depth on every side: no face at all.
  const Vec3 tight(s.x() + 0.08, s.y() + 0.08, 0.36);
  EXPECT_TRUE(free_side_faces(at(Vec3(0.04, 0.04, 0), s), tight, {}, o).empty());
}

TEST(GraspAccess, PlacedItemsBlockTheColumnTouchingOnesDoNot) {
  const Vec3 s(0.10, 0.08, 0.12);
  const Aabb b = at(Vec3(0.10, 0.10, 0), s);
  const GraspAccessOptions o;
  ASSERT_TRUE(side_access_free(b, 0, kBox, {}, o));
  // An item in the +x column, lower than the face centre's column start: free; reaching into it: blocked.
  EXPECT_TRUE(side_access_free(b, 0, kBox, {at(Vec3(0.20, 0.10, 0), Vec3(0.05, 0.08, 0.02))}, o));
  EXPECT_FALSE(side_access_free(b, 0, kBox, {at(Vec3(0.20, 0.10, 0), Vec3(0.05, 0.08, 0.05))}, o));
  // Beside the column (touching its side) is free.
  EXPECT_TRUE(side_access_free(b, 0, kBox, {at(Vec3(0.20, 0.17, 0), Vec3(0.05, 0.05, 0.20))}, o));
  // The head room: the camera side of the +x face is +y (−n × z).
  const Aabb flat = at(Vec3(0.10, 0.10, 0), Vec3(0.10, 0.08, 0.04));  // face centre 0.02 m up
  const auto col = access_column(flat, 0, kBox.z(), o);
  EXPECT_NEAR(col[1].min.z(), 0.30, 1e-12);
  EXPECT_NEAR(col[1].max.y() - flat.centre().y(), o.head_camera_side, 1e-12);
  EXPECT_NEAR(flat.centre().y() - col[1].min.y(), o.head_other_side, 1e-12);
  EXPECT_THROW(access_column(flat, 4, kBox.z(), o), Error);
  // A face smaller than the cup: too low (the cup would reach the floor) or too narrow.
  EXPECT_TRUE(side_access_free(at(Vec3(0.10, 0.10, 0), Vec3(0.10, 0.08, 0.05)), 0, kBox, {}, o));
  EXPECT_FALSE(side_access_free(at(Vec3(0.10, 0.10, 0), Vec3(0.10, 0.08, 0.049)), 0, kBox, {}, o));
  EXPECT_FALSE(side_access_free(at(Vec3(0.10, 0.10, 0), Vec3(0.10, 0.039, 0.12)), 0, kBox, {}, o));
  EXPECT_TRUE(side_access_free(at(Vec3(0.10, 0.10, 0), Vec3(0.039, 0.10, 0.12)), 0, kBox, {}, o));
  GraspAccessOptions bad;
  bad.depth = -1;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(GraspAccess, VetoComposesAndAppliesOnlyToSideGraspItems) {
  Order order = paper_order();
  order.items[0].graspable_from_top = false;
  PlannerOptions o = quick(1);
  int user_calls = 0;
  o.accept = [&user_calls](int, const Aabb&) {
    ++user_calls;
    return true;
  };
  add_side_grasp_access(o, order);
  const Vec3 s(0.10, 0.08, 0.20);  // tall enough for the housing to stay above the rim
  const Aabb corner = at(Vec3(0, 0, 0), s);  // two faces against walls, two free
  const Aabb boxed = at(Vec3(0.0, 0.0, 0), Vec3(kBox.x(), kBox.y(), 0.1));  // every face on a wall
  order.container.size = kBox;
  EXPECT_TRUE(o.accept(0, corner));
  EXPECT_FALSE(o.accept(0, boxed));
  EXPECT_TRUE(o.accept(1, boxed));  // graspable from above: no veto
  EXPECT_EQ(user_calls, 3);
  // The placed items close the corner item's two free faces.
  std::vector<Aabb> boxes(order.items.size());
  boxes[2] = at(Vec3(s.x(), 0, 0), Vec3(0.05, 0.2, 0.2));
  boxes[3] = at(Vec3(0, s.y(), 0), Vec3(0.2, 0.05, 0.2));
  EXPECT_TRUE(o.accept_placed(0, corner, {2}, boxes));
  EXPECT_FALSE(o.accept_placed(0, corner, {2, 3}, boxes));
  EXPECT_TRUE(o.accept_placed(1, corner, {2, 3}, boxes));
}

// At each side-grasp item's turn in the packing sequence, one face's column is free. Returns
// the number of side-grasp items checked.
int expect_free_columns(const Order& order, const Plan& plan, const std::string& what) {
  int side_items = 0;
  std::vector<Aabb> before;
  for (const int i : plan.sequence) {
    const Aabb b = plan.box(order, i);
    if (!order.items[static_cast<std::size_t>(i)].graspable_from_top) {
      ++side_items;
      EXPECT_FALSE(free_side_faces(b, order.container.size, {}).empty()) << what << " item " << i;
      EXPECT_FALSE(free_side_faces(b, order.container.size, before).empty()) << what << " item " << i;
    }
    before.push_back(b);
  }
  return side_items;
}

Order side_grasp_order(std::uint64_t seed) {
  GeneratorOptions g;
  g.items = 10;
  g.seed = seed;
  g.not_graspable_share = 0.3;
  return generate_order(g);
}

TEST(GraspAccess, PlannerKeepsAFreeColumnForEverySideGraspItem) {
  int side_items = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Order order = side_grasp_order(seed);
    PlannerOptions o = quick(seed);
    add_side_grasp_access(o, order);
    const Plan plan = plan_robopack(order, o);
    expect_valid(order, plan, o.min_support, "seed " + std::to_string(seed));
    side_items += expect_free_columns(order, plan, "seed " + std::to_string(seed));
  }
  EXPECT_GT(side_items, 5);
}

// PlannerOptions::side_grasp_access is the same veto, added by the planner for the order it
// plans: the same plan as add_side_grasp_access() for the order, and in plan_smallest_box() the
// veto of the box tried (the order's own container would be the wrong one).
TEST(GraspAccess, OptionAddsTheVetoForEachBoxPlanned) {
  int side_items = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Order order = side_grasp_order(seed);
    PlannerOptions manual = quick(seed);
    add_side_grasp_access(manual, order);
    PlannerOptions flag = quick(seed);
    flag.side_grasp_access = true;
    const Plan a = plan_robopack(order, manual), b = plan_robopack(order, flag);
    ASSERT_EQ(a.placements.size(), b.placements.size());
    for (std::size_t i = 0; i < a.placements.size(); ++i) {
      EXPECT_EQ(a.placements[i].packed, b.placements[i].packed) << "seed " << seed << " item " << i;
      EXPECT_EQ(a.placements[i].position, b.placements[i].position) << "seed " << seed << " item " << i;
    }
    // A box larger than the order's: with the order's container captured in the veto, the
    // free columns would be judged against the wrong walls.
    const Vec3 big = order.container.size + Vec3(0.06, 0.04, 0.0);
    const BoxChoice c = plan_smallest_box(order, {big}, flag);
    ASSERT_EQ(c.box, 0) << "seed " << seed;
    Order in_big = order;
    in_big.container.size = big;
    expect_valid(in_big, c.plan, flag.min_support, "big box, seed " + std::to_string(seed));
    side_items += expect_free_columns(in_big, c.plan, "big box, seed " + std::to_string(seed));
  }
  EXPECT_GT(side_items, 3);
}

}  // namespace
}  // namespace robopack::arrange
