// The rule engine on hand-built arrangements: every relation, type matching with an item of
// two types (Snack B), penalties counted once per (rule, item), unpacked items ignored.
#include "robopack/core/error.hpp"
#include "robopack/rules/engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <random>
#include <string>
#include <tuple>
#include <utility>

namespace robopack::rules {
namespace {

using HT = HandlingType;

/// An order and a plan built together, item by item (sizes and centres in metres).
struct Scene {
  Order order;
  Plan plan;

  Scene() { order.container.size = Vec3(0.4, 0.4, 0.4); }

  int add(const std::string& id, const Vec3& size, const Vec3& centre,
          std::initializer_list<HT> types = {}, bool packed = true) {
    Item it;
    it.id = id;
    it.name = id;
    it.size = size;
    it.mass = 1.0;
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
  /// A 0.1 m cube whose bottom face is at height `z0`, centred at (x, y).
  int cube(const std::string& id, double x, double y, double z0,
           std::initializer_list<HT> types = {}, bool packed = true) {
    return add(id, Vec3(0.1, 0.1, 0.1), Vec3(x, y, z0 + 0.05), types, packed);
  }
  int rule(const std::string& id, TypeSet subject, Relation r, TypeSet object, double penalty = 1.0,
           double margin = 0.01, bool hard = false) {
    order.rules.push_back(Rule{id, id, subject, r, object, penalty, hard, margin});
    return static_cast<int>(order.rules.size()) - 1;
  }
  std::vector<Violation> violations() const { return find_violations(order, plan); }
};

TypeSet of(HT t) { return TypeSet::of(t); }

TEST(RelationDirect, OnTopOfAndUnderNeedContact) {
  const Aabb s = Aabb::from_centre({0.05, 0.05, 0.05}, {0.1, 0.1, 0.1});
  const Aabb on = Aabb::from_centre({0.08, 0.05, 0.15}, {0.1, 0.1, 0.1});      // Resting on s.
  const Aabb near = Aabb::from_centre({0.08, 0.05, 0.1505}, {0.1, 0.1, 0.1});  // 0.5 mm gap.
  const Aabb gap = Aabb::from_centre({0.08, 0.05, 0.155}, {0.1, 0.1, 0.1});    // 5 mm gap.
  const Aabb beside = Aabb::from_centre({0.15, 0.05, 0.15}, {0.1, 0.1, 0.1});  // Edge contact only.
  EXPECT_TRUE(relation_holds_directly(Relation::OnTopOf, s, on, 0.0));
  EXPECT_TRUE(relation_holds_directly(Relation::OnTopOf, s, near, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::OnTopOf, s, gap, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::OnTopOf, s, beside, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::OnTopOf, on, s, 0.0));
  EXPECT_TRUE(relation_holds_directly(Relation::Under, on, s, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Under, s, on, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Under, gap, s, 0.0));
  // A larger tolerance accepts the 5 mm gap.
  EXPECT_TRUE(relation_holds_directly(Relation::OnTopOf, s, gap, 0.0, RuleOptions{0.006}));
}

TEST(RelationDirect, AboveAndBelowIgnoreTheGap) {
  const Aabb s = Aabb::from_centre({0.05, 0.05, 0.05}, {0.1, 0.1, 0.1});
  const Aabb high = Aabb::from_centre({0.09, 0.09, 0.3}, {0.1, 0.1, 0.1});  // Overlaps 1 x 1 cm.
  const Aabb aside = Aabb::from_centre({0.2, 0.05, 0.3}, {0.1, 0.1, 0.1});  // No footprint overlap.
  const Aabb level = Aabb::from_centre({0.09, 0.05, 0.12}, {0.1, 0.1, 0.1});  // Interpenetrating.
  EXPECT_TRUE(relation_holds_directly(Relation::Above, s, high, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Above, s, aside, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Above, s, level, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Above, high, s, 0.0));
  EXPECT_TRUE(relation_holds_directly(Relation::Below, high, s, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Below, s, high, 0.0));
}

TEST(RelationDirect, AroundUsesTheMarginOnBothBoxes) {
  const Aabb s = Aabb::from_centre({0.05, 0.05, 0.05}, {0.1, 0.1, 0.1});
  // Gaps of 15 mm and 25 mm along x; each box grown by 10 mm closes gaps below 20 mm.
  const Aabb g15 = Aabb::from_centre({0.165, 0.05, 0.05}, {0.1, 0.1, 0.1});
  const Aabb g25 = Aabb::from_centre({0.175, 0.05, 0.05}, {0.1, 0.1, 0.1});
  EXPECT_TRUE(relation_holds_directly(Relation::Around, s, g15, 0.01));
  EXPECT_FALSE(relation_holds_directly(Relation::Around, s, g25, 0.01));
  EXPECT_TRUE(relation_holds_directly(Relation::Around, s, g25, 0.013));
  EXPECT_TRUE(relation_holds_directly(Relation::Around, g15, s, 0.01));  // Symmetric.
  // Diagonal neighbour: 15 mm gaps along x and y; on top (contact) is also around.
  const Aabb diag = Aabb::from_centre({0.165, 0.165, 0.05}, {0.1, 0.1, 0.1});
  const Aabb top = Aabb::from_centre({0.05, 0.05, 0.15}, {0.1, 0.1, 0.1});
  EXPECT_TRUE(relation_holds_directly(Relation::Around, s, diag, 0.01));
  EXPECT_TRUE(relation_holds_directly(Relation::Around, s, top, 0.01));
  // Without a margin, touching faces (zero intersection volume) are not "around".
  EXPECT_FALSE(relation_holds_directly(Relation::Around, s, top, 0.0));
  EXPECT_FALSE(relation_holds_directly(Relation::Around, s, g15, 0.0));
}

TEST(FindViolations, AboveIsTransitiveThroughAStack) {
  Scene sc;
  const int s = sc.cube("soft", 0.05, 0.05, 0.0, {HT::Deformable});
  const int x = sc.cube("bridge", 0.12, 0.05, 0.1);  // Rests on soft (x 0.07..0.17).
  const int o = sc.cube("top", 0.2, 0.05, 0.2);      // Rests on bridge only (x 0.15..0.25).
  sc.cube("floor", 0.3, 0.3, 0.0);                   // Unrelated.
  sc.rule("nothing-above-soft", of(HT::Deformable), Relation::Above, TypeSet::any());
  EXPECT_FALSE(relation_holds_directly(Relation::Above, sc.plan.box(sc.order, s),
                                       sc.plan.box(sc.order, o), 0.0));
  const std::vector<Violation> expected = {{0, s, x}, {0, s, o}};
  EXPECT_EQ(sc.violations(), expected);
  EXPECT_DOUBLE_EQ(penalty_sum(sc.order, sc.violations()), 1.0);
  EXPECT_EQ(violated_pairs(sc.violations()), 1);
}

TEST(FindViolations, BelowIsTransitiveAndOnTopOfIsNot) {
  Scene sc;
  const int a = sc.cube("a", 0.05, 0.05, 0.0);
  const int b = sc.cube("b", 0.05, 0.05, 0.1);
  const int r = sc.cube("rigid", 0.05, 0.05, 0.2, {HT::Rigid});
  sc.rule("nothing-below-rigid", of(HT::Rigid), Relation::Below, TypeSet::any(), 3.0);
  sc.rule("nothing-under-rigid-directly", of(HT::Rigid), Relation::Under, TypeSet::any(), 2.0);
  sc.rule("nothing-on-a", of(HT::Other), Relation::OnTopOf, TypeSet::any(), 1.0);
  // Rule 2 sees b only; rule 3 ("other" subjects a and b) sees b on a and rigid on b.
  const std::vector<Violation> expected = {{0, r, a}, {0, r, b}, {1, r, b}, {2, a, b}, {2, b, r}};
  const auto v = sc.violations();
  EXPECT_EQ(v, expected);
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end(), [](const Violation& p, const Violation& q) {
    return std::tie(p.rule, p.item, p.other) < std::tie(q.rule, q.item, q.other);
  }));
  // C counts a_k once per (rule, subject): 3 + 2 + 1 (a) + 1 (b).
  EXPECT_DOUBLE_EQ(penalty_sum(sc.order, v), 7.0);
  EXPECT_EQ(violated_pairs(v), 4);
}

TEST(FindViolations, AboveWithAGapButNotOnTopOf) {
  Scene sc;
  const int s = sc.cube("s", 0.05, 0.05, 0.0, {HT::Deformable});
  const int o = sc.cube("o", 0.06, 0.06, 0.15);  // 5 cm above, hovering.
  sc.rule("above", of(HT::Deformable), Relation::Above, TypeSet::any());
  sc.rule("on-top", of(HT::Deformable), Relation::OnTopOf, TypeSet::any());
  EXPECT_EQ(sc.violations(), (std::vector<Violation>{{0, s, o}}));
}

TEST(FindViolations, UnpackedItemsTakePartInNothing) {
  Scene sc;
  sc.cube("r", 0.05, 0.05, 0.1, {HT::Rigid});
  sc.cube("under", 0.05, 0.05, 0.0, {}, /*packed=*/false);
  sc.cube("beside", 0.16, 0.05, 0.1, {HT::Breakable}, /*packed=*/false);
  sc.order.rules = paper_rules();
  EXPECT_TRUE(sc.violations().empty());
  sc.plan.placements[1].packed = true;
  EXPECT_EQ(sc.violations(), (std::vector<Violation>{{0, 0, 1}}));
}

TEST(FindViolations, SnackBMatchesBothOfItsTypes) {
  // Snack B (breakable + deformable) lying on the floor, a rigid can 5 mm beside it and an
  // eraser (other) on top of it.
  Scene sc;
  const int snack = sc.add("snack-b", Vec3(0.17, 0.052, 0.25), Vec3(0.085, 0.026, 0.125),
                           {HT::Breakable, HT::Deformable});
  const int can =
      sc.add("can", Vec3(0.077, 0.077, 0.196), Vec3(0.0385, 0.057 + 0.0385, 0.098), {HT::Rigid});
  const int eraser = sc.add("eraser", Vec3(0.135, 0.055, 0.035), Vec3(0.0675, 0.0275, 0.2675), {});
  sc.order.rules = paper_rules();
  ASSERT_TRUE(sc.order.items[snack].types.contains(HT::Breakable));
  ASSERT_TRUE(sc.order.items[snack].types.contains(HT::Deformable));
  ASSERT_FALSE(sc.order.items[snack].types.contains(HT::Other));
  // Rule 1 (nothing under rigid): the can stands on the floor: nothing.
  // Rule 2 (nothing above deformable): the eraser above Snack B.
  // Rule 3 (no rigid around breakable): the can, 5 mm from Snack B.
  const std::vector<Violation> expected = {{1, snack, eraser}, {2, snack, can}};
  EXPECT_EQ(sc.violations(), expected);
  EXPECT_DOUBLE_EQ(penalty_sum(sc.order, expected), 1.0 + 3.0);
  // As an object: "no deformable on top of a rigid" matches Snack B through one of its types.
  Scene st;
  const int base = st.cube("rigid-base", 0.05, 0.05, 0.0, {HT::Rigid});
  const int top = st.cube("snack", 0.05, 0.05, 0.1, {HT::Breakable, HT::Deformable});
  st.cube("other-top", 0.25, 0.25, 0.0);
  st.rule("no-deformable-on-rigid", of(HT::Rigid), Relation::OnTopOf, of(HT::Deformable));
  st.rule("no-breakable-on-rigid", of(HT::Rigid), Relation::OnTopOf, of(HT::Breakable));
  st.rule("no-other-on-rigid", of(HT::Rigid), Relation::OnTopOf, of(HT::Other));
  EXPECT_EQ(st.violations(), (std::vector<Violation>{{0, base, top}, {1, base, top}}));
}

TEST(FindViolations, PaperRulesOnASmallScene) {
  Scene sc;
  const int pouch = sc.cube("pouch", 0.05, 0.05, 0.0, {HT::Deformable});
  const int can = sc.cube("can", 0.05, 0.05, 0.1, {HT::Rigid});  // On the pouch.
  const int snack = sc.cube("snack", 0.3, 0.3, 0.0, {HT::Breakable});
  sc.cube("wipes", 0.3, 0.15, 0.0);  // 5 cm from the snack: not around.
  sc.order.rules = paper_rules();
  // Can: pouch below it (rule 1, a = 3). Pouch: can above it (rule 2, a = 1). Snack alone.
  const std::vector<Violation> expected = {{0, can, pouch}, {1, pouch, can}};
  EXPECT_EQ(sc.violations(), expected);
  EXPECT_DOUBLE_EQ(penalty_sum(sc.order, expected), 4.0);
  (void)snack;
}

TEST(FindViolations, RulesMirrorEachOther) {
  // On random scenes, "O above S" violations equal "S below O" violations with roles swapped,
  // and on_top_of equals under swapped.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.3);
  std::uniform_int_distribution<int> level(0, 3);
  for (int trial = 0; trial < 50; ++trial) {
    Scene sc;
    for (int i = 0; i < 12; ++i) sc.cube(std::to_string(i), u(rng), u(rng), 0.1 * level(rng));
    sc.rule("above", TypeSet::any(), Relation::Above, TypeSet::any());
    sc.rule("below", TypeSet::any(), Relation::Below, TypeSet::any());
    sc.rule("on", TypeSet::any(), Relation::OnTopOf, TypeSet::any());
    sc.rule("under", TypeSet::any(), Relation::Under, TypeSet::any());
    sc.rule("around", TypeSet::any(), Relation::Around, TypeSet::any());
    std::vector<std::pair<int, int>> rel[5];
    for (const Violation& v : sc.violations()) rel[v.rule].emplace_back(v.item, v.other);
    for (int k : {1, 3, 4}) {
      for (auto& p : rel[k]) std::swap(p.first, p.second);
      std::sort(rel[k].begin(), rel[k].end());
    }
    ASSERT_EQ(rel[0], rel[1]);
    ASSERT_EQ(rel[2], rel[3]);
    // Around is symmetric: the swapped list equals the list itself.
    std::vector<std::pair<int, int>> around;
    for (const Violation& v : sc.violations())
      if (v.rule == 4) around.emplace_back(v.item, v.other);
    ASSERT_EQ(around, rel[4]);
    // Every direct on_top_of pair is also an above pair.
    for (const auto& p : rel[2]) ASSERT_TRUE(std::binary_search(rel[0].begin(), rel[0].end(), p));
  }
}

TEST(FindViolations, MisuseThrows) {
  Scene sc;
  sc.cube("a", 0.05, 0.05, 0.0);
  sc.plan.placements.pop_back();
  EXPECT_THROW(find_violations(sc.order, sc.plan), Error);
  Order o;
  o.rules = paper_rules();
  EXPECT_THROW(penalty_sum(o, {{5, 0, 1}}), Error);
}

}  // namespace
}  // namespace robopack::rules
