// Tests of the suction cup's orientation filter (arrange/grasp_filter.hpp): which orientations
// leave the cup a face to hold, the reasons for items left with none, and plans of filtered
// orders.
#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"

#include "planner_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace robopack::arrange {
namespace {

Item item(const char* id, Vec3 size_mm, bool from_top = true, OrientationSet os = OrientationSet::all()) {
  Item it;
  it.id = id;
  it.name = id;
  it.size = size_mm * 1e-3;
  it.mass = 0.1;
  it.graspable_from_top = from_top;
  it.orientations = os;
  return it;
}

OrientationSet set_of(std::initializer_list<Orientation> os) {
  OrientationSet s = OrientationSet::none();
  for (Orientation o : os) s.insert(o);
  return s;
}

TEST(GraspFilter, TopFacesMustHoldTheLipWithItsMargin) {
  const CupOptions cup;  // 40 mm, 1 mm margin: faces of 42 mm and more
  EXPECT_DOUBLE_EQ(cup.min_face(), 0.042);
  // The paper's eraser (135 x 55 x 35 mm): only lying flat (H vertical) is its top face 55 mm wide.
  EXPECT_EQ(cup_orientations(item("eraser", {135, 55, 35}), cup), set_of({Orientation::WDH, Orientation::DWH}));
  // Exactly 42 mm holds; 41.9 mm does not (then only the faces without the W side: W vertical).
  EXPECT_EQ(cup_orientations(item("a", {42, 100, 200}), cup), OrientationSet::all());
  EXPECT_EQ(cup_orientations(item("b", {41.9, 100, 200}), cup), set_of({Orientation::DHW, Orientation::HDW}));
  // Only the allowed orientations are kept.
  EXPECT_EQ(cup_orientations(item("c", {135, 55, 35}, true, set_of({Orientation::DWH, Orientation::WHD})), cup),
            set_of({Orientation::DWH}));
  // A larger margin needs a larger face.
  CupOptions wide = cup;
  wide.margin = 0.01;
  EXPECT_TRUE(cup_orientations(item("eraser", {135, 55, 35}), wide).empty());
}

TEST(GraspFilter, ItemsNotGraspableFromAboveNeedAVerticalFace) {
  const CupOptions cup;
  // 200 x 30 x 100 mm: an orientation is kept when one of its vertical faces (horizontal side
  // by height) is at least 42 mm on both sides, e.g. standing as listed (200 x 100 mm).
  const Item plate = item("plate", {200, 30, 100}, false);
  const OrientationSet s = cup_orientations(plate, cup);
  for (Orientation o : kAllOrientations) {
    const Vec3 d = oriented_size(plate.size, o);
    const bool face = std::min(d.x(), d.z()) >= 0.042 || std::min(d.y(), d.z()) >= 0.042;
    EXPECT_EQ(s.contains(o), face) << to_string(o);
  }
  EXPECT_TRUE(s.contains(Orientation::WDH));
  EXPECT_TRUE(s.contains(Orientation::DHW));   // 30 x 100 x 200 mm: its 100 x 200 mm face
  EXPECT_FALSE(s.contains(Orientation::WHD));  // lying flat, 30 mm high: no vertical face 42 mm high
  // A 30 x 30 x 300 mm stick has no face 42 mm wide on both sides at all.
  EXPECT_TRUE(cup_orientations(item("stick", {30, 30, 300}, false), cup).empty());
}

TEST(GraspFilter, ItemsWithNoOrientationLeftAreExplainedAndLeftUnpacked) {
  Order order;
  order.container.size = Vec3(0.3, 0.3, 0.3);
  order.items.push_back(item("deodorant", {60, 41, 150}, true, OrientationSet::keeping_vertical(2)));
  order.items.push_back(item("box", {100, 80, 60}));
  order.items.push_back(item("stick", {30, 30, 250}, false));
  order.items.push_back(item("eraser", {135, 55, 35}));
  const CupFilter f = filter_for_cup(order, CupOptions{});
  ASSERT_EQ(f.reasons.size(), 4U);
  EXPECT_EQ(f.excluded, 2);
  EXPECT_EQ(f.restricted, 3);  // the box's faces are all at least 60 mm: it keeps all six
  EXPECT_EQ(f.order.items[1].orientations, OrientationSet::all());
  EXPECT_TRUE(f.order.items[0].orientations.empty());
  EXPECT_NE(f.reasons[0].find("top face"), std::string::npos) << f.reasons[0];
  EXPECT_NE(f.reasons[0].find("40 mm suction cup"), std::string::npos) << f.reasons[0];
  EXPECT_NE(f.reasons[0].find("42 mm"), std::string::npos) << f.reasons[0];
  EXPECT_NE(f.reasons[0].find("41 x 60 mm"), std::string::npos) << f.reasons[0];
  EXPECT_TRUE(f.reasons[1].empty());
  EXPECT_NE(f.reasons[2].find("not graspable from above"), std::string::npos) << f.reasons[2];
  EXPECT_TRUE(f.order.items[2].orientations.empty());
  EXPECT_TRUE(f.reasons[3].empty());
  // The source order is untouched; ids, sizes and masses are kept.
  EXPECT_EQ(order.items[0].orientations, OrientationSet::keeping_vertical(2));
  for (std::size_t i = 0; i < order.items.size(); ++i) EXPECT_EQ(f.order.items[i].id, order.items[i].id);

  Plan plan = plan_robopack(f.order, quick(1));
  apply_cup_filter(f, order, plan);
  EXPECT_FALSE(plan.placements[0].packed);
  EXPECT_EQ(plan.placements[0].reason, f.reasons[0]);
  EXPECT_FALSE(plan.placements[2].packed);
  EXPECT_EQ(plan.placements[2].reason, f.reasons[2]);
  EXPECT_TRUE(plan.placements[1].packed);
  EXPECT_TRUE(plan.placements[3].packed);
  EXPECT_TRUE(plan.placements[3].orientation == Orientation::WDH || plan.placements[3].orientation == Orientation::DWH);
}

TEST(GraspFilter, PlansOfFilteredOrdersGiveEveryPackedItemAFaceForTheCup) {
  const CupOptions cup;
  // The paper order: every item keeps an orientation, all 11 are packed, each on a face >= 42 mm.
  {
    const Order order = paper_order();
    const CupFilter f = filter_for_cup(order, cup);
    EXPECT_EQ(f.excluded, 0);
    PlannerOptions o = quick(1, 12, 10);
    o.clearance = 0.001;
    const Plan plan = plan_robopack(f.order, o);
    expect_valid(f.order, plan, o.min_support, "paper");
    EXPECT_EQ(plan.packed_count(), 11);
    for (std::size_t i = 0; i < order.items.size(); ++i) {
      const Vec3 s = plan.placed_size(order, static_cast<int>(i));
      EXPECT_GE(std::min(s.x(), s.y()), cup.min_face() - 1e-9) << order.items[i].id;
    }
  }
  // Generated orders: the grasp face of every packed item holds the lip; every item left out by
  // the filter is unpacked with its reason.
  int excluded = 0, items = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 5 + static_cast<int>((7 * seed) % 21);
    const Order order = generate_order(g);
    const CupFilter f = filter_for_cup(order, cup);
    Plan plan = plan_robopack(f.order, quick(seed));
    apply_cup_filter(f, order, plan);
    items += static_cast<int>(order.items.size());
    excluded += f.excluded;
    for (std::size_t i = 0; i < order.items.size(); ++i) {
      const Item& it = order.items[i];
      const Placement& p = plan.placements[i];
      if (!f.reasons[i].empty()) {
        EXPECT_FALSE(p.packed);
        EXPECT_EQ(p.reason, f.reasons[i]);
        continue;
      }
      if (!p.packed) continue;
      EXPECT_TRUE(it.orientations.contains(p.orientation));
      const Vec3 s = oriented_size(it.size, p.orientation);
      const double face = it.graspable_from_top ? std::min(s.x(), s.y())
                                                : std::max(std::min(s.x(), s.z()), std::min(s.y(), s.z()));
      EXPECT_GE(face, cup.min_face() - 1e-9) << "seed " << seed << " " << it.id;
    }
  }
  EXPECT_GT(items, 100);
  EXPECT_LT(excluded, items / 10);  // the generator's products nearly all keep an orientation
}

// The 40 mm cup at 60 kPa holds 75.4 N; a side-grasped item hangs from the horizontal cup and
// its weight's moment about the lip (half its depth behind the face) peels it off:
// load = max(2 (depth/2) m g / 0.02, m g / 0.5) / 75.4 N.
TEST(GraspFilter, SideFacesMustHoldTheItemsWeight) {
  CupOptions cup;
  cup.holding_force = 60e3 * 3.14159265358979 * 0.02 * 0.02;
  // The study's liquid detergent (seed 16): 141 x 71 x 275 mm, 1.733 kg. Upright (WDH) its
  // x faces are 141 mm deep (load 1.59: lifted by one, it dropped), its y faces 71 mm (0.80):
  // kept upright; lying on its 71 mm side (275 x 141 x 71) no face holds (3.1 and 1.59).
  Item detergent = item("detergent", {141, 71, 275}, false);
  detergent.mass = 1.733;
  const OrientationSet s = cup_orientations(detergent, cup);
  EXPECT_TRUE(s.contains(Orientation::WDH));
  for (Orientation o : kAllOrientations) {
    const Vec3 d = oriented_size(detergent.size, o);
    if (d.z() < 0.072 && d.z() > 0.07) {
      EXPECT_FALSE(s.contains(o)) << to_string(o);
    }
  }
  // 3.114 kg (seed 10): 1.68 on its thinnest side at best: no orientation; left out with the reason.
  Order order;
  order.container.size = Vec3(0.3, 0.3, 0.3);
  order.items.push_back(item("heavy detergent", {164, 83, 271}, false));
  order.items[0].mass = 3.114;
  order.items.push_back(detergent);
  const CupFilter f = filter_for_cup(order, cup);
  EXPECT_TRUE(f.order.items[0].orientations.empty());
  EXPECT_EQ(f.excluded, 1);
  EXPECT_NE(f.reasons[0].find("cannot hold its weight"), std::string::npos) << f.reasons[0];
  EXPECT_NE(f.reasons[0].find("1.68 x"), std::string::npos) << f.reasons[0];
  EXPECT_TRUE(f.reasons[1].empty());
  // Without the holding force (0, the default) the weight is not checked.
  EXPECT_FALSE(filter_for_cup(order, CupOptions{}).order.items[0].orientations.empty());
  // A powder pouch (seed 8, 223 x 140 x 76 mm, 1.235 kg) keeps only orientations with a face
  // at most ~ 93 mm deep and 42 mm high: lying flat it holds (76 mm deep: 0.61), upright on its
  // 76 mm side with the 223 mm depth it does not.
  Item pouch = item("pouch", {223, 140, 76}, false);
  pouch.mass = 1.235;
  const OrientationSet p = cup_orientations(pouch, cup);
  for (Orientation o : kAllOrientations) {
    const Vec3 d = oriented_size(pouch.size, o);
    const auto holds = [&](double width, double depth) {
      return std::min(width, d.z()) >= 0.042 && 2 * 0.5 * depth * 1.235 * 9.81 / 0.02 <= 0.85 * cup.holding_force;
    };
    EXPECT_EQ(p.contains(o), holds(d.y(), d.x()) || holds(d.x(), d.y())) << to_string(o);
  }
  EXPECT_FALSE(p.empty());
  cup.holding_force = -1;
  EXPECT_THROW(cup.validate(), Error);
}

// The motion planner refuses a side face whose static load is over its margin, 0.85 × the
// holding force (motion::SuctionModel::max_load): so does the filter. A 1.75 kg item 80 x 80 x
// 150 mm loads the cup 4 m g / 75.4 N = 0.91 × on every vertical face: no orientation; with
// max_load 1 (no margin) it keeps them all.
TEST(GraspFilter, SideFacesOverTheMotionPlannersLoadLimitAreNotKept) {
  CupOptions cup;
  cup.holding_force = 60e3 * 3.14159265358979 * 0.02 * 0.02;
  EXPECT_NEAR(cup.max_load, 0.85, 1e-12);
  Order order;
  order.container.size = Vec3(0.3, 0.3, 0.3);
  order.items.push_back(item("heavy", {80, 80, 150}, false, set_of({Orientation::WDH})));
  order.items[0].mass = 1.75;
  const CupFilter f = filter_for_cup(order, cup);
  EXPECT_TRUE(f.order.items[0].orientations.empty());
  EXPECT_NE(f.reasons[0].find("0.91 x the cup's holding force (a held motion may load it up to 0.85 x)"),
            std::string::npos)
      << f.reasons[0];
  cup.max_load = 1.0;
  EXPECT_TRUE(filter_for_cup(order, cup).order.items[0].orientations.contains(Orientation::WDH));
  for (const double bad : {0.0, 1.2}) {
    cup.max_load = bad;
    try {
      cup.validate();
      ADD_FAILURE() << "no error for max_load " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cup.max_load"), std::string::npos) << e.what();
    }
  }
}

TEST(GraspFilter, InvalidCupNamesTheField) {
  CupOptions c;
  c.diameter = 0;
  try {
    filter_for_cup(paper_order(), c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cup.diameter"), std::string::npos);
  }
  c = CupOptions{};
  c.margin = -0.001;
  EXPECT_THROW(filter_for_cup(paper_order(), c), Error);
}

// A rack of cups (20, 30, 40, 60 mm, each with its holding force): an orientation stays when
// some cup holds its grasp face; each packed item gets the largest cup its orientation leaves
// a face for; an item no cup holds is explained with the smallest cup's reason.
TEST(GraspFilter, ARackOfCupsKeepsWhatSomeCupHoldsAndGivesEachItemTheLargest) {
  const auto cup = [](double d) {
    CupOptions c;
    c.diameter = d;
    c.holding_force = 60e3 * 3.14159265358979 * d * d / 4;  // vacuum x lip area
    return c;
  };
  const std::vector<CupOptions> rack{cup(0.060), cup(0.020), cup(0.040), cup(0.030)};  // any order
  Order order;
  order.container.size = Vec3(0.3, 0.3, 0.3);
  order.items.push_back(item("toothpaste", {36, 190, 45}, true, OrientationSet::keeping_vertical(2)));
  order.items.push_back(item("box", {100, 80, 70}, true, OrientationSet::keeping_vertical(2)));
  order.items.push_back(item("pin", {15, 15, 100}, true, OrientationSet::keeping_vertical(2)));
  order.items.push_back(item("weight", {25, 25, 40}, true, OrientationSet::keeping_vertical(2)));
  order.items[3].mass = 2.0;  // 19.6 N: over 0.85 x the 20 mm cup's 18.8 N
  const CupFilter f = filter_for_cups(order, rack);
  ASSERT_EQ(f.cups.size(), 4U);
  EXPECT_DOUBLE_EQ(f.cups.front().diameter, 0.020);  // smallest first
  EXPECT_DOUBLE_EQ(f.cups.back().diameter, 0.060);
  // The 36 mm wide top face: too narrow for the 40 mm cup alone, held by the 30 mm one.
  EXPECT_TRUE(filter_for_cup(order, cup(0.040)).order.items[0].orientations.empty());
  EXPECT_FALSE(f.order.items[0].orientations.empty());
  EXPECT_EQ(f.excluded, 2);
  EXPECT_TRUE(f.order.items[2].orientations.empty());
  EXPECT_NE(f.reasons[2].find("none of the cell's cups (20, 30, 40 and 60 mm)"), std::string::npos) << f.reasons[2];
  EXPECT_NE(f.reasons[2].find("20 mm suction cup needs a face of at least 22 mm"), std::string::npos) << f.reasons[2];
  EXPECT_TRUE(f.order.items[3].orientations.empty());  // fits the 20 mm cup, too heavy for it
  EXPECT_NE(f.reasons[3].find("cannot hold its weight from above"), std::string::npos) << f.reasons[3];
  // Each packed item's cup: the largest whose face the placed orientation leaves.
  EXPECT_DOUBLE_EQ(cup_for(order.items[0], Orientation::WDH, rack), 0.030);
  EXPECT_DOUBLE_EQ(cup_for(order.items[1], Orientation::WDH, rack), 0.060);  // 100 x 80 mm top
  EXPECT_DOUBLE_EQ(cup_for(order.items[2], Orientation::WDH, rack), 0.0);
  Plan plan = plan_robopack(f.order, quick(1));
  apply_cup_filter(f, order, plan);
  ASSERT_TRUE(plan.placements[0].packed);
  ASSERT_TRUE(plan.placements[1].packed);
  EXPECT_DOUBLE_EQ(plan.placements[0].cup, 0.030);
  EXPECT_DOUBLE_EQ(plan.placements[1].cup, 0.060);
  EXPECT_FALSE(plan.placements[2].packed);
  EXPECT_EQ(plan.placements[2].reason, f.reasons[2]);
  EXPECT_DOUBLE_EQ(plan.placements[2].cup, 0.0);
  EXPECT_THROW(filter_for_cups(order, {}), Error);
}

}  // namespace
}  // namespace robopack::arrange
