// The paper's terms and robopack's precise measures on hand-built arrangements, with
// hand-computed expected values.
#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

namespace robopack::arrange {
namespace {

using HT = HandlingType;

/// An order and a plan built together, item by item (sizes and centres in metres).
struct Scene {
  Order order;
  Plan plan;

  explicit Scene(const Vec3& container = Vec3(0.4, 0.4, 0.4)) { order.container.size = container; }

  int add(const Vec3& size, const Vec3& centre, double mass = 1.0,
          std::initializer_list<HT> types = {}, bool packed = true) {
    Item it;
    it.id = std::to_string(order.items.size());
    it.name = it.id;
    it.size = size;
    it.mass = mass;
    TypeSet t;
    for (HT h : types) t.insert(h);
    it.types = normalized_types(t);
    order.items.push_back(it);
    Placement p;
    p.packed = packed;
    p.position = centre;
    plan.placements.push_back(p);
    return static_cast<int>(order.items.size()) - 1;
  }
  int cube(const Vec3& centre, double mass = 1.0, std::initializer_list<HT> types = {}) {
    return add(Vec3(0.1, 0.1, 0.1), centre, mass, types);
  }
  Metrics metrics() const { return evaluate(order, plan); }
};

const PaperConstants kPaper{};

TEST(Metrics, EmptyPlan) {
  Scene sc;
  sc.add(Vec3(0.1, 0.1, 0.1), Vec3(0.05, 0.05, 0.05), 1.0, {}, /*packed=*/false);
  const Metrics m = sc.metrics();
  EXPECT_EQ(m.items_total, 1);
  EXPECT_EQ(m.items_packed, 0);
  EXPECT_TRUE(m.per_item.empty());
  EXPECT_EQ(m.cog, sc.order.container.floor_centre());
  EXPECT_EQ(m.paper.d_cog, 0.0);
  EXPECT_EQ(m.min_support_ratio, 1.0);
  EXPECT_EQ(m.utilization, 0.0);
  EXPECT_EQ(m.fill_height, 0.0);
  EXPECT_DOUBLE_EQ(m.paper.f, 1e7 / 1e-6 + 8e5 / 1e-3 + 5e5 / 1e-3 + 3e5 / 1.0);
  EXPECT_TRUE(m.valid(sc.order));
}

TEST(Metrics, OverlapPartial) {
  Scene sc;
  sc.cube({0.05, 0.05, 0.05});
  sc.cube({0.08, 0.06, 0.05});  // Overlap 0.07 x 0.09 x 0.1.
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.paper.v_overlap, 6.3e-4, 1e-15);
  EXPECT_NEAR(m.overlap_volume, 6.3e-4, 1e-15);
  EXPECT_NEAR(m.paper.f_overlap, 1.0 / (6.3e-4 + 1e-6), 1e-6);
  EXPECT_FALSE(m.valid(sc.order));
}

TEST(Metrics, OverlapContainedAndDisjoint) {
  Scene sc;
  sc.cube({0.05, 0.05, 0.05});
  sc.add(Vec3(0.04, 0.02, 0.06), Vec3(0.05, 0.04, 0.05));  // Inside the cube.
  sc.cube({0.25, 0.05, 0.05});                             // Disjoint from both.
  sc.cube({0.35, 0.05, 0.05});                             // Touches the previous face to face.
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.paper.v_overlap, 0.04 * 0.02 * 0.06, 1e-15);
  EXPECT_NEAR(m.overlap_volume, 0.04 * 0.02 * 0.06, 1e-15);
}

TEST(Metrics, RoundingIsNotOverlap) {
  Scene sc;
  sc.cube({0.05, 0.05, 0.05});
  sc.cube({0.05, 0.05, 0.15});       // 0.15 - 0.05 = 0.09999999999999999: a 1e-17 m sliver.
  sc.cube({0.1499995, 0.05, 0.05});  // Into the first by 0.5 µm: still touching.
  sc.cube({0.249998, 0.05, 0.05});   // Into the previous one by 1.5 µm: overlap.
  sc.cube({0.3500005, 0.05, 0.05});  // 0.5 µm through the wall x = 0.4.
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.overlap_volume, 1.5e-6 * 0.01, 1e-15);
  EXPECT_NEAR(m.paper.v_overlap, 1.5e-6 * 0.01, 1e-15);
  EXPECT_EQ(m.outside_volume, 0.0);
  EXPECT_EQ(m.per_item[1].supporters, std::vector<int>{0});
}

TEST(Metrics, CentreOfGravity) {
  Scene sc(Vec3(0.4, 0.3, 0.3));
  sc.cube({0.05, 0.05, 0.05}, 1.0);
  sc.cube({0.35, 0.05, 0.05}, 3.0);
  // G = (0.05 + 3 * 0.35, 4 * 0.05, 4 * 0.05) / 4 = (0.275, 0.05, 0.05); C = (0.2, 0.15, 0).
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.cog.x(), 0.275, 1e-12);
  EXPECT_NEAR(m.cog.y(), 0.05, 1e-12);
  EXPECT_NEAR(m.cog_height, 0.05, 1e-12);
  EXPECT_NEAR(m.cog_offset, 0.125, 1e-12);  // sqrt(0.075² + 0.1²)
  EXPECT_NEAR(m.paper.d_cog, std::sqrt(0.018125), 1e-12);
  EXPECT_NEAR(m.paper.f_cog, 1.0 / (std::sqrt(0.018125) + 1e-3), 1e-9);
  EXPECT_NEAR(m.utilization, 0.002 / 0.036, 1e-12);
  EXPECT_NEAR(m.fill_height, 0.1, 1e-12);
}

TEST(Metrics, SupportOnFloorOnAnItemAndHovering) {
  Scene sc;
  const int base = sc.add(Vec3(0.2, 0.2, 0.1), Vec3(0.1, 0.1, 0.05));  // On the floor.
  const int part = sc.cube({0.18, 0.1, 0.15});  // On base, x 0.13..0.23: 70 % supported.
  const int hover = sc.cube({0.3, 0.3, 0.2});   // Nothing below.
  const Metrics m = sc.metrics();
  ASSERT_EQ(m.per_item.size(), 3U);
  const ItemMetrics& b = m.per_item[base];
  EXPECT_TRUE(b.on_floor);
  EXPECT_TRUE(b.supporters.empty());
  EXPECT_EQ(b.paper_unsupported_area, 0.0);
  EXPECT_EQ(b.support_ratio, 1.0);
  EXPECT_TRUE(b.stable);
  const ItemMetrics& p = m.per_item[part];
  EXPECT_FALSE(p.on_floor);
  EXPECT_EQ(p.supporters, std::vector<int>{base});
  EXPECT_NEAR(p.paper_unsupported_area, 0.01 - 0.007, 1e-12);
  EXPECT_NEAR(p.unsupported_area, 0.003, 1e-12);
  EXPECT_NEAR(p.support_ratio, 0.7, 1e-12);
  EXPECT_TRUE(p.stable);  // Centre x = 0.18 within the patch x 0.13..0.2.
  const ItemMetrics& h = m.per_item[hover];
  EXPECT_FALSE(h.on_floor);
  EXPECT_TRUE(h.supporters.empty());
  EXPECT_NEAR(h.paper_unsupported_area, 0.01, 1e-12);
  EXPECT_NEAR(h.unsupported_area, 0.01, 1e-12);
  EXPECT_EQ(h.support_ratio, 0.0);
  EXPECT_FALSE(h.stable);
  EXPECT_NEAR(m.paper.s_contact, 0.013, 1e-12);
  EXPECT_NEAR(m.paper_unsupported_area, 0.013, 1e-12);
  EXPECT_NEAR(m.unsupported_area, 0.013, 1e-12);
  EXPECT_NEAR(m.paper.f_contact, 1.0 / (0.013 + 1e-3), 1e-9);
  EXPECT_EQ(m.min_support_ratio, 0.0);
  EXPECT_EQ(m.unstable_items, 1);
  EXPECT_FALSE(m.valid(sc.order));
}

TEST(Metrics, OverhangBeyondTheCentreIsUnstable) {
  Scene sc;
  sc.add(Vec3(0.2, 0.2, 0.1), Vec3(0.1, 0.1, 0.05));
  sc.cube({0.22, 0.1, 0.15});  // x 0.17..0.27 on a top ending at 0.2: 30 % supported.
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.per_item[1].support_ratio, 0.3, 1e-12);
  EXPECT_NEAR(m.per_item[1].paper_unsupported_area, 0.007, 1e-12);
  EXPECT_FALSE(m.per_item[1].stable);
  EXPECT_EQ(m.unstable_items, 1);
  EXPECT_FALSE(m.valid(sc.order));
}

TEST(Metrics, ContactTolerance) {
  Scene sc;
  sc.cube({0.05, 0.05, 0.0505});  // 0.5 mm above the floor: on it.
  sc.cube({0.25, 0.05, 0.052});   // 2 mm above the floor: hovering.
  sc.cube({0.05, 0.05, 0.151});   // Bottom 0.101, 0.5 mm above the first one's top.
  const Metrics m = sc.metrics();
  EXPECT_TRUE(m.per_item[0].on_floor);
  EXPECT_FALSE(m.per_item[1].on_floor);
  EXPECT_EQ(m.per_item[1].support_ratio, 0.0);
  EXPECT_EQ(m.per_item[2].supporters, std::vector<int>{0});
  EXPECT_NEAR(m.per_item[2].support_ratio, 1.0, 1e-12);
  MetricsOptions strict;
  strict.contact_tolerance = 1e-4;
  const Metrics s = evaluate(sc.order, sc.plan, strict);
  EXPECT_FALSE(s.per_item[0].on_floor);
  EXPECT_TRUE(s.per_item[2].supporters.empty());
}

TEST(Metrics, TwoSupportersUnionVersusSingleBest) {
  Scene sc;
  sc.add(Vec3(0.08, 0.2, 0.1), Vec3(0.04, 0.1, 0.05));  // x 0..0.08
  sc.add(Vec3(0.08, 0.2, 0.1), Vec3(0.16, 0.1, 0.05));  // x 0.12..0.2
  // x 0.015..0.165, y 0.05..0.15 resting on both: patches 0.065 x 0.1 and 0.045 x 0.1.
  const int top = sc.add(Vec3(0.15, 0.1, 0.05), Vec3(0.09, 0.1, 0.125));
  const Metrics m = sc.metrics();
  const ItemMetrics& t = m.per_item[top];
  EXPECT_EQ(t.supporters, (std::vector<int>{0, 1}));
  EXPECT_NEAR(t.paper_unsupported_area, 0.015 - 0.0065, 1e-12);  // Paper: best single one.
  EXPECT_NEAR(t.unsupported_area, 0.015 - 0.011, 1e-12);         // Union of both.
  EXPECT_NEAR(t.support_ratio, 0.011 / 0.015, 1e-12);
  EXPECT_TRUE(t.stable);  // Centre x = 0.09 lies in the gap, inside the hull of both patches.
  EXPECT_NEAR(m.paper.s_contact, 0.0085, 1e-12);
  EXPECT_NEAR(m.unsupported_area, 0.004, 1e-12);
  EXPECT_TRUE(m.valid(sc.order, 0.7));
  EXPECT_FALSE(m.valid(sc.order, 0.75));
}

TEST(Metrics, AdjacentSupportersCoverTheWholeBase) {
  Scene sc;
  sc.add(Vec3(0.1, 0.2, 0.1), Vec3(0.05, 0.1, 0.05));
  sc.add(Vec3(0.1, 0.2, 0.1), Vec3(0.15, 0.1, 0.05));
  sc.add(Vec3(0.15, 0.1, 0.05), Vec3(0.1, 0.1, 0.125));
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.per_item[2].paper_unsupported_area, 0.0075, 1e-12);
  EXPECT_NEAR(m.per_item[2].unsupported_area, 0.0, 1e-12);
  EXPECT_NEAR(m.per_item[2].support_ratio, 1.0, 1e-12);
  EXPECT_TRUE(m.valid(sc.order, 1.0));
}

TEST(Metrics, OutsideVolume) {
  Scene sc(Vec3(0.3, 0.2, 0.2));
  sc.cube({0.3, 0.1, 0.05});  // Half through the wall x = 0.3.
  const Metrics m = sc.metrics();
  EXPECT_NEAR(m.outside_volume, 0.0005, 1e-15);
  EXPECT_FALSE(m.valid(sc.order));
}

TEST(Metrics, RulesAndHardRules) {
  Scene sc;
  const int pouch = sc.cube({0.05, 0.05, 0.05}, 1.0, {HT::Deformable});
  const int can = sc.cube({0.05, 0.05, 0.15}, 1.0, {HT::Rigid});
  sc.order.rules = paper_rules();
  const Metrics m = sc.metrics();
  const std::vector<rules::Violation> expected = {{0, can, pouch}, {1, pouch, can}};
  EXPECT_EQ(m.violations, expected);
  EXPECT_EQ(m.rule_violations, 2);
  EXPECT_DOUBLE_EQ(m.paper.c, 4.0);
  EXPECT_DOUBLE_EQ(m.paper.f_type, 1.0 / 5.0);
  EXPECT_TRUE(m.valid(sc.order));  // All soft.
  sc.order.rules[1].hard = true;
  EXPECT_FALSE(m.valid(sc.order));
}

TEST(Metrics, ObjectiveAndComparedMethod) {
  Scene sc(Vec3(0.4, 0.3, 0.3));
  sc.cube({0.05, 0.05, 0.05}, 1.0, {HT::Deformable});
  sc.cube({0.05, 0.05, 0.15}, 1.0, {HT::Rigid});
  sc.cube({0.3, 0.2, 0.25}, 2.0);
  sc.order.rules = paper_rules();
  const Metrics m = sc.metrics();
  const PaperTerms& t = m.paper;
  EXPECT_DOUBLE_EQ(t.f, kPaper.w_overlap * t.f_overlap + kPaper.w_cog * t.f_cog +
                            kPaper.w_contact * t.f_contact + kPaper.w_type * t.f_type);
  EXPECT_NEAR(t.s_contact, 0.01, 1e-12);  // The third cube hovers.
  EXPECT_DOUBLE_EQ(t.c, 4.0);
  const PaperTerms full = paper_terms(sc.order, sc.plan);
  EXPECT_DOUBLE_EQ(full.f, t.f);
  EXPECT_DOUBLE_EQ(full.v_overlap, t.v_overlap);
  EXPECT_DOUBLE_EQ(full.d_cog, t.d_cog);
  EXPECT_DOUBLE_EQ(full.s_contact, t.s_contact);
  EXPECT_DOUBLE_EQ(full.c, t.c);
  const PaperTerms compared = paper_terms(sc.order, sc.plan, {}, false);
  EXPECT_DOUBLE_EQ(compared.f, kPaper.w_overlap * t.f_overlap + kPaper.w_cog * t.f_cog);
  EXPECT_DOUBLE_EQ(compared.f_contact, t.f_contact);  // Reported, not summed.
  EXPECT_DOUBLE_EQ(compared.f_type, t.f_type);
  // Custom weights.
  MetricsOptions o;
  o.paper.w_overlap = 0.0;
  o.paper.w_cog = 0.0;
  o.paper.w_contact = 0.0;
  o.paper.w_type = 2.0;
  EXPECT_DOUBLE_EQ(paper_terms(sc.order, sc.plan, o).f, 2.0 / 5.0);
}

TEST(Metrics, OrientationChangesTheBox) {
  Scene sc;
  // 0.2 x 0.1 x 0.05 turned 90° about z (DWH): 0.1 x 0.2 x 0.05 on the floor.
  const int i = sc.add(Vec3(0.2, 0.1, 0.05), Vec3(0.05, 0.1, 0.025));
  sc.plan.placements[i].orientation = Orientation::DWH;
  Metrics m = sc.metrics();
  EXPECT_EQ(m.outside_volume, 0.0);
  EXPECT_TRUE(m.per_item[0].on_floor);
  sc.plan.placements[i].orientation = Orientation::WDH;  // Now sticks out at x < 0.
  m = sc.metrics();
  EXPECT_NEAR(m.outside_volume, 0.05 * 0.1 * 0.05, 1e-15);
}

TEST(Metrics, MisuseThrows) {
  Scene sc;
  sc.cube({0.05, 0.05, 0.05});
  sc.plan.placements.emplace_back();
  EXPECT_THROW(evaluate(sc.order, sc.plan), Error);
  EXPECT_THROW(paper_terms(sc.order, sc.plan), Error);
}

}  // namespace
}  // namespace robopack::arrange
