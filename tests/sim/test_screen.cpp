// Physics-screened candidates with feedback (sim::screen_candidates): a slender item that tips
// in the transport is restricted to its stable orientations in the next candidate.
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/sim/execute.hpp"
#include "robopack/sim/screen.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace robopack::sim {
namespace {

Item box_item(const std::string& id, const Vec3& size, double mass) {
  Item it;
  it.id = id;
  it.name = id;
  it.size = size;
  it.mass = mass;
  return it;
}

Placement at(const Vec3& p, Orientation o) {
  Placement pl;
  pl.packed = true;
  pl.position = p;
  pl.orientation = o;
  return pl;
}

/// A base block and a slender item (30 x 100 x 200 mm: half width over COM height 0.15, it
/// tips at 0.15 g = 1.5 m/s^2) on the floor beside it.
Order slender_order() {
  Order o;
  o.name = "slender";
  o.container.size = Vec3(0.4, 0.4, 0.3);
  o.items = {box_item("base", {0.2, 0.2, 0.05}, 1.0), box_item("slender", {0.03, 0.1, 0.2}, 0.1)};
  return o;
}

/// The physics check with the default 3 m/s^2 transport, shortened: fast under sanitizers too.
VerifyOptions quick() {
  VerifyOptions o;
  o.settle_max_time = 0.6;
  o.transport = {{Vec2(3.0, 0.0), 0.3}, {Vec2(-3.0, 0.0), 0.3}};
  o.final_settle_time = 0.4;
  return o;
}

/// A hand-made "planner": the base in one corner; the slender item free on the floor, standing
/// upright (WDH) when the order allows it, else in its first allowed orientation. Counts calls.
struct HandPlanner {
  std::vector<std::uint64_t> seeds;
  PlannedCandidate operator()(const Order& order, std::uint64_t seed) {
    seeds.push_back(seed);
    PlannedCandidate c;
    c.plan.placements.resize(2);
    c.plan.placements[0] = at({0.1, 0.1, 0.025}, Orientation::WDH);
    const Item& s = order.items[1];
    Orientation o = Orientation::WDH;
    if (!s.orientations.contains(o))
      for (Orientation q : kAllOrientations)
        if (s.orientations.contains(q)) {
          o = q;
          break;
        }
    const Vec3 size = oriented_size(s.size, o);
    c.plan.placements[1] = at({0.28, 0.28, 0.5 * size.z()}, o);
    c.plan.sequence = {0, 1};
    c.plan.summary.seed = seed;
    c.note = "hand " + std::to_string(seed);
    return c;
  }
};

TEST(Screen, StableOrientationsAreTheWideFootprints) {
  const Item s = box_item("slender", {0.03, 0.1, 0.2}, 0.1);
  // Only W vertical (DHW, HDW: 100 x 200 or 200 x 100 footprint, 30 mm high) has ratio >= 0.4;
  // D vertical (WHD, HWD: 30 x 200 footprint, 100 high) has 0.3; H vertical 0.15.
  OrientationSet expected = OrientationSet::none();
  expected.insert(Orientation::DHW);
  expected.insert(Orientation::HDW);
  EXPECT_EQ(stable_orientations(s, 0.4), expected);
  // Above 3.34 (W vertical: 0.1 / 0.03) none qualifies: the most stable ones are kept.
  EXPECT_EQ(stable_orientations(s, 5.0), expected);
  // Without W vertical allowed: the most stable left, D vertical (0.3).
  Item t = s;
  t.orientations = OrientationSet::keeping_vertical(1);
  t.orientations.insert(Orientation::WDH);
  EXPECT_EQ(stable_orientations(t, 0.4), OrientationSet::keeping_vertical(1));
}

TEST(Screen, FeedbackNamesTheFailedItemAndWhatItStandsOn) {
  const Order order = slender_order();
  Plan plan;
  plan.placements = {at({0.2, 0.2, 0.025}, Orientation::WDH), at({0.2, 0.2, 0.15}, Orientation::WDH)};
  plan.sequence = {0, 1};
  VerifyResult check;
  check.items.resize(2);
  check.items[0].order_index = 0;
  check.items[0].within_tolerance = true;
  check.items[1].order_index = 1;
  check.items[1].within_tolerance = false;
  EXPECT_EQ(feedback_items(order, plan, check, 0.003, 0.005), (std::vector<int>{0, 1}));
  // Beside it, 4 mm from the base's side (x 0.3 .. 0.315): its neighbour.
  plan.placements[1] = at({0.319, 0.2, 0.1}, Orientation::WDH);
  EXPECT_EQ(feedback_items(order, plan, check, 0.003, 0.005), (std::vector<int>{0, 1}));
  // 10 mm away, or diagonally off its corner: only the failed item.
  plan.placements[1] = at({0.325, 0.2, 0.1}, Orientation::WDH);
  EXPECT_EQ(feedback_items(order, plan, check, 0.003, 0.005), (std::vector<int>{1}));
  plan.placements[1] = at({0.35, 0.35, 0.1}, Orientation::WDH);
  EXPECT_EQ(feedback_items(order, plan, check, 0.003, 0.005), (std::vector<int>{1}));
  check.items[1].within_tolerance = true;
  EXPECT_TRUE(feedback_items(order, plan, check, 0.003, 0.005).empty());
}

TEST(Screen, FeedbackLaysTheTippingItemDownAndIsKept) {
  const Order order = slender_order();
  HandPlanner planner;
  ScreenOptions opt;
  opt.seeds = 2;
  opt.first_seed = 7;
  opt.feedback_rounds = 2;
  opt.verify = quick();
  std::vector<int> started, checked;
  ScreenProgress progress;
  progress.started = [&](const ScreenedCandidate& c, int index) {
    started.push_back(index);
    EXPECT_TRUE(c.planned.plan.placements.empty());  // not planned yet
  };
  progress.checked = [&](const ScreenedCandidate& c, int index) {
    checked.push_back(index);
    EXPECT_EQ(c.items_checked, 2);
  };
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt, progress);
  // Seeds 7 and 8 (both stand the item up: it tips), then one feedback candidate from the
  // best of them (seed 7: the earlier on a tie) with the item laid down: every item within
  // tolerance, so no second feedback round.
  ASSERT_EQ(r.candidates.size(), 3U);
  EXPECT_EQ(planner.seeds, (std::vector<std::uint64_t>{7, 8, 7}));
  EXPECT_EQ(started, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(checked, (std::vector<int>{0, 1, 2}));
  for (int k = 0; k < 2; ++k) {
    const ScreenedCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    EXPECT_EQ(c.feedback_round, 0);
    EXPECT_EQ(c.parent, -1);
    EXPECT_TRUE(c.restricted.empty());
    EXPECT_EQ(c.items_within_tolerance, 1);
    EXPECT_EQ(c.toppled_items, 1);
    EXPECT_EQ(c.failed, (std::vector<int>{1}));
  }
  const ScreenedCandidate& fb = r.candidates[2];
  EXPECT_EQ(fb.feedback_round, 1);
  EXPECT_EQ(fb.parent, 0);
  EXPECT_EQ(fb.seed, 7U);
  EXPECT_EQ(fb.restricted, (std::vector<int>{1}));
  EXPECT_EQ(vertical_dimension(fb.planned.plan.placements[1].orientation), 0);  // W vertical: lying
  EXPECT_EQ(fb.items_within_tolerance, 2);
  EXPECT_EQ(fb.toppled_items, 0);
  EXPECT_TRUE(fb.failed.empty());
  EXPECT_EQ(fb.planned.note, "hand 7");
  EXPECT_EQ(r.chosen, 2U);
  for (const ScreenedCandidate& c : r.candidates) EXPECT_FALSE(better(c, r.candidates[r.chosen]));
}

TEST(Screen, NoFeedbackRoundWhenNothingNewCanBeRestrictedAndFreshSeedsAreOff) {
  // The slender item may only stand (H vertical): the restriction changes nothing, so without
  // fresh seeds no feedback candidate is planned and the seed candidate is kept.
  Order order = slender_order();
  order.items[1].orientations = OrientationSet::keeping_vertical(2);
  HandPlanner planner;
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 3;
  opt.fresh_seeds = false;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt);
  ASSERT_EQ(r.candidates.size(), 1U);
  EXPECT_EQ(r.chosen, 0U);
  EXPECT_EQ(r.candidates[0].items_within_tolerance, 1);
}

TEST(Screen, NothingNewToRestrictSpendsTheRoundsOnFreshSeeds) {
  // The same order with fresh seeds (the default): every round plans the same (empty)
  // restrictions with the next unused seed. The hand planner ignores the seed, so each one
  // fails alike and the first stays the best.
  Order order = slender_order();
  order.items[1].orientations = OrientationSet::keeping_vertical(2);
  HandPlanner planner;
  ScreenOptions opt;
  opt.seeds = 1;
  opt.first_seed = 4;
  opt.feedback_rounds = 3;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt);
  ASSERT_EQ(r.candidates.size(), 4U);
  EXPECT_EQ(planner.seeds, (std::vector<std::uint64_t>{4, 5, 6, 7}));
  for (int k = 1; k < 4; ++k) {
    const ScreenedCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    EXPECT_EQ(c.feedback_round, k);
    EXPECT_EQ(c.parent, 0);
    EXPECT_TRUE(c.restricted.empty());
    EXPECT_EQ(c.failed, (std::vector<int>{1}));
  }
  EXPECT_EQ(r.chosen, 0U);
}

/// Like HandPlanner, but from seed 2 on it stands the slender item with its 100 mm side along
/// the transport (x): half width / COM height 0.05 / 0.1 = 0.5, it tips only at 4.9 m/s^2.
struct SeedTurningPlanner {
  std::vector<std::uint64_t> seeds;
  PlannedCandidate operator()(const Order& order, std::uint64_t seed) {
    seeds.push_back(seed);
    HandPlanner hand;
    PlannedCandidate c = hand(order, seed);
    if (seed >= 2 && order.items[1].orientations.contains(Orientation::DWH))
      c.plan.placements[1] = at({0.28, 0.28, 0.1}, Orientation::DWH);
    return c;
  }
};

TEST(Screen, AFreshSeedRescuesAnItemAlreadyInItsMostStableOrientations) {
  // Standing is all the slender item may do, and both standing orientations are equally
  // "stable" by the footprint's smaller side, so the feedback has nothing to restrict; the
  // fresh seed stands it along the transport and that candidate is kept.
  Order order = slender_order();
  order.items[1].orientations = OrientationSet::keeping_vertical(2);
  SeedTurningPlanner planner;
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 3;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt);
  // Seed 1 tips; round 1 plans seed 2, which holds: no more rounds.
  ASSERT_EQ(r.candidates.size(), 2U);
  EXPECT_EQ(planner.seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(r.candidates[0].failed, (std::vector<int>{1}));
  EXPECT_EQ(r.candidates[1].feedback_round, 1);
  EXPECT_EQ(r.candidates[1].seed, 2U);
  EXPECT_TRUE(r.candidates[1].failed.empty());
  EXPECT_EQ(r.candidates[1].items_within_tolerance, 2);
  EXPECT_EQ(r.chosen, 1U);
  // Without fresh seeds the tipping candidate is all there is.
  opt.fresh_seeds = false;
  EXPECT_EQ(screen_candidates(order, SeedTurningPlanner{}, opt).candidates.size(), 1U);
}

TEST(Screen, BetterFollowsTheDocumentedOrder) {
  ScreenedCandidate a, b;
  a.items_within_tolerance = 5;
  b.items_within_tolerance = 4;
  a.toppled_items = 3;  // more within tolerance wins over fewer toppled
  EXPECT_TRUE(better(a, b));
  b.items_within_tolerance = 5;
  a.items_packed = 6;
  b.items_packed = 7;
  EXPECT_TRUE(better(a, b));  // then fewer off target (6 - 5 < 7 - 5), before fewer toppled
  a.items_packed = 7;
  a.items_without_motion = 1;  // one of a's two off target has no motion, b's are checked
  b.toppled_items = 4;         // more than a's 3
  b.max_displacement = 0.02;
  EXPECT_TRUE(better(b, a));  // then fewer without a motion, before fewer toppled and the displacement
  a.items_without_motion = 0;
  b.toppled_items = 0;
  b.max_displacement = 0.0;
  EXPECT_TRUE(better(b, a));  // then fewer toppled
  a.toppled_items = 0;
  b.at_risk = {1};
  b.max_displacement = 0.004;
  EXPECT_TRUE(better(a, b));  // then fewer at risk (a: none), before the displacement
  b.at_risk.clear();
  b.max_displacement = 0.0;
  a.max_displacement = 0.004;
  b.max_displacement = 0.002;
  EXPECT_TRUE(better(b, a));  // then the smaller largest displacement
  a.max_displacement = 0.002;
  a.objective = 0.6;
  b.objective = 0.5;
  EXPECT_TRUE(better(a, b));  // then the larger F
  EXPECT_FALSE(better(a, a));
}

/// Two slender items (as in slender_order()) standing free beside the base and a cube: both tip.
/// When the feedback restricts the slender items, it lays them down and has no room left for
/// item `left_out` (the cube, or the second slender item), which it leaves out. Counts calls.
struct LeaveOutPlanner {
  int left_out = 3;
  std::vector<std::uint64_t> seeds;
  PlannedCandidate operator()(const Order& order, std::uint64_t seed) {
    seeds.push_back(seed);
    PlannedCandidate c;
    c.plan.placements.resize(4);
    c.plan.placements[0] = at({0.1, 0.1, 0.025}, Orientation::WDH);
    const bool restricted = !order.items[1].orientations.contains(Orientation::WDH);
    for (int k : {1, 2}) {
      if (restricted && k == left_out) continue;
      const Item& s = order.items[static_cast<std::size_t>(k)];
      Orientation o = Orientation::WDH;
      for (Orientation q : kAllOrientations)
        if (restricted && s.orientations.contains(q)) {
          o = q;
          break;
        }
      const Vec3 size = oriented_size(s.size, o);
      c.plan.placements[static_cast<std::size_t>(k)] = at({0.45, k == 1 ? 0.45 : 0.15, 0.5 * size.z()}, o);
    }
    if (!restricted || left_out != 3) c.plan.placements[3] = at({0.15, 0.45, 0.05}, Orientation::WDH);
    for (int k = 0; k < 4; ++k)
      if (c.plan.placements[static_cast<std::size_t>(k)].packed) c.plan.sequence.push_back(k);
    c.plan.summary.seed = seed;
    return c;
  }
};

TEST(Screen, AMarginCountsTheItemsWithinToleranceThatMovedMoreThanItAsAtRisk) {
  // The slender item lying flat (seed 2 of the turning planner): both items hold. Their
  // rating's position errors, from rate_candidate() itself, decide the count.
  Order order = slender_order();
  order.items[1].orientations = OrientationSet::keeping_vertical(2);
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 0;
  opt.first_seed = 2;
  opt.verify = quick();
  const auto screened = [&](double margin) {
    opt.rating_margin = margin;
    SeedTurningPlanner planner;
    return screen_candidates(order, std::ref(planner), opt).candidates.at(0);
  };
  EXPECT_EQ(screened(0.0).at_risk.size(), 0U);  // off
  SeedTurningPlanner planner;
  const VerifyResult rating = rate_candidate(order, planner(order, 2).plan, opt);
  ASSERT_EQ(rating.items_within_tolerance, 2);
  ASSERT_EQ(rating.items.size(), 2U);
  const double e0 = rating.items.front().position_error, e1 = rating.items.back().position_error;
  const double lo = std::min(e0, e1), hi = std::max(e0, e1);
  ASSERT_GT(hi, lo);
  ASSERT_GT(lo, 0.0);
  EXPECT_EQ(screened(0.5 * lo).at_risk.size(), 2U);
  EXPECT_EQ(screened(0.5 * (lo + hi)).at_risk.size(), 1U);
  EXPECT_EQ(screened(hi).at_risk.size(), 0U);  // moved more than the margin, not as much
  EXPECT_EQ(screened(0.004).at_risk.size(), 0U);
  const ScreenedCandidate one = screened(0.5 * (lo + hi));
  ASSERT_EQ(one.at_risk.size(), 1U);
  EXPECT_TRUE(one.failed.empty());

  // The feedback rounds run while the best candidate has items at risk: nothing new to
  // restrict (the slender item may only stand), so each round plans a fresh seed.
  opt.feedback_rounds = 2;
  for (const double margin : {0.0, 0.5 * lo}) {
    opt.rating_margin = margin;
    SeedTurningPlanner counting;
    const ScreenResult r = screen_candidates(order, std::ref(counting), opt);
    if (margin > 0) {
      EXPECT_EQ(counting.seeds, (std::vector<std::uint64_t>{2, 3, 4}));
      ASSERT_EQ(r.candidates.size(), 3U);
      EXPECT_EQ(r.candidates[1].feedback_round, 1);
      EXPECT_EQ(r.candidates[1].parent, 0);
    } else {
      EXPECT_EQ(counting.seeds, (std::vector<std::uint64_t>{2}));  // nothing off target: no round
    }
  }
}

TEST(Screen, ACandidatePackingFewerItemsIsKeptWhenMoreEndWithinTolerance) {
  // Seed 1 packs all 4 and loses both slender items (2 within tolerance); the feedback lays
  // them down and leaves the cube out: 3 packed, 3 within tolerance, kept. Before 21 Dec 2026
  // a feedback candidate packing fewer items than its parent was never kept.
  Order order;
  order.name = "leave-out";
  order.container.size = Vec3(0.6, 0.6, 0.3);
  order.items = {box_item("base", {0.2, 0.2, 0.05}, 1.0), box_item("slender-1", {0.03, 0.1, 0.2}, 0.1),
                 box_item("slender-2", {0.03, 0.1, 0.2}, 0.1), box_item("cube", {0.1, 0.1, 0.1}, 0.3)};
  LeaveOutPlanner planner;
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 1;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt);
  ASSERT_EQ(r.candidates.size(), 2U);
  EXPECT_EQ(r.candidates[0].items_packed, 4);
  EXPECT_EQ(r.candidates[0].items_within_tolerance, 2);
  EXPECT_EQ(r.candidates[0].failed, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.candidates[1].restricted, (std::vector<int>{1, 2}));
  EXPECT_EQ(r.candidates[1].items_packed, 3);
  EXPECT_EQ(r.candidates[1].items_within_tolerance, 3);
  EXPECT_EQ(r.chosen, 1U);
  // The cube was not restricted: its reason is the planner's own (none from the hand planner).
  EXPECT_EQ(r.candidates[1].planned.plan.placements[3].reason, "");
  // Left out instead: the second slender item, restricted; its reason says why.
  planner.left_out = 2;
  const ScreenResult q = screen_candidates(order, std::ref(planner), opt);
  ASSERT_EQ(q.candidates.size(), 2U);
  EXPECT_EQ(q.chosen, 1U);
  EXPECT_FALSE(q.candidates[1].planned.plan.placements[2].packed);
  EXPECT_NE(q.candidates[1].planned.plan.placements[2].reason.find("physics feedback allowed only its stable"),
            std::string::npos);
  // The same with the cube kept and one slender item still tipping: 3 within tolerance of 4
  // packed against 3 of 3; the tie goes to the candidate with no item off target, the one
  // that leaves the tipping item out.
  ScreenedCandidate all_packed = r.candidates[1];
  all_packed.items_packed = 4;
  EXPECT_TRUE(better(r.candidates[1], all_packed));
  EXPECT_FALSE(better(all_packed, r.candidates[1]));
}

TEST(Screen, AVariantIsScreenedOnlyWhileItemsStayOffTargetAndTheBestIsKept) {
  // The slender item may only stand and the hand planner ignores the seed: variant 0 tips
  // whatever the rounds do; variant 1 stands it along the transport (SeedTurningPlanner's
  // holding pose) and is kept.
  Order order = slender_order();
  order.items[1].orientations = OrientationSet::keeping_vertical(2);
  std::vector<std::pair<std::uint64_t, int>> calls;
  const VariantPlanner plan = [&](const Order& o, std::uint64_t seed, int variant) {
    calls.emplace_back(seed, variant);
    SeedTurningPlanner turning;
    return turning(o, variant == 1 ? 2 : 1);
  };
  ScreenOptions opt;
  opt.seeds = 2;
  opt.feedback_rounds = 1;
  opt.fresh_seeds = false;  // variant 0: its two seeds only
  opt.variants = 2;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, plan, opt);
  // Variant 0: seeds 1 and 2 (both tip; no round: nothing new to restrict); variant 1: its
  // seeds 1 and 2 (both hold: no round), the earlier kept.
  ASSERT_EQ(r.candidates.size(), 4U);
  EXPECT_EQ(calls, (std::vector<std::pair<std::uint64_t, int>>{{1, 0}, {2, 0}, {1, 1}, {2, 1}}));
  EXPECT_EQ(r.candidates[0].failed, (std::vector<int>{1}));
  EXPECT_EQ(r.candidates[2].variant, 1);
  EXPECT_EQ(r.candidates[2].seed, 1U);
  EXPECT_TRUE(r.candidates[2].failed.empty());
  EXPECT_EQ(r.chosen, 2U);
  // When variant 0 holds already, variant 1 is never planned.
  calls.clear();
  const VariantPlanner good_first = [&](const Order& o, std::uint64_t seed, int variant) {
    calls.emplace_back(seed, variant);
    SeedTurningPlanner turning;
    return turning(o, 2);
  };
  const ScreenResult g = screen_candidates(order, good_first, opt);
  EXPECT_EQ(calls, (std::vector<std::pair<std::uint64_t, int>>{{1, 0}, {2, 0}}));
  EXPECT_EQ(g.chosen, 0U);
  // A planner without variants offers one.
  EXPECT_THROW(screen_candidates(order, CandidatePlanner(HandPlanner{}), opt), Error);
  opt.variants = 0;
  EXPECT_THROW(screen_candidates(order, plan, opt), Error);
}

TEST(Screen, AnItemWithoutAMotionIsLeftOutOfTheCheckAndWhatStandsOnItFalls) {
  // A 100 mm cube on the base's corner; the base's motion "failed": the robot would place the
  // cube on nothing. The check leaves the base out, so the cube falls 50 mm and is off target.
  Order order;
  order.name = "no-motion";
  order.container.size = Vec3(0.4, 0.4, 0.3);
  order.items = {box_item("base", {0.2, 0.2, 0.05}, 1.0), box_item("cube", {0.1, 0.1, 0.1}, 0.3)};
  const auto plan = [](const Order&, std::uint64_t seed) {
    PlannedCandidate c;
    c.plan.placements = {at({0.1, 0.1, 0.025}, Orientation::WDH), at({0.15, 0.15, 0.1}, Orientation::WDH)};
    c.plan.sequence = {0, 1};
    c.plan.summary.seed = seed;
    c.motions.emplace();
    c.motions->items.resize(2);
    c.motions->items[0].item = 0;
    c.motions->items[0].status = motion::MotionStatus::NoIk;
    c.motions->items[0].message = "no IK at the pre-place pose";
    c.motions->items[1].item = 1;
    c.motions->items[1].status = motion::MotionStatus::Success;
    c.motions->succeeded = 1;
    c.motions->attempted = 2;
    return c;
  };
  const Plan placed = placed_by_robot(plan(order, 1));
  EXPECT_FALSE(placed.placements[0].packed);
  EXPECT_EQ(placed.placements[0].reason, "no motion: no IK at the pre-place pose");
  EXPECT_TRUE(placed.placements[1].packed);
  EXPECT_EQ(placed.sequence, (std::vector<int>{1}));
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 0;
  opt.rating_release_gaps.clear();
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, CandidatePlanner(plan), opt);
  ASSERT_EQ(r.candidates.size(), 1U);
  const ScreenedCandidate& c = r.candidates[0];
  EXPECT_EQ(c.items_packed, 2);
  EXPECT_EQ(c.items_without_motion, 1);
  EXPECT_EQ(c.items_checked, 1);
  EXPECT_EQ(c.items_within_tolerance, 0);
  EXPECT_EQ(c.failed, (std::vector<int>{1}));
  EXPECT_GT(c.max_displacement, 0.04);
  EXPECT_TRUE(c.planned.plan.placements[0].packed);  // the candidate's own plan is kept as planned
}

TEST(Screen, RealPlannerWithFeedbackIsNoWorseAndKeepsTheBest) {
  // robopack's planner (library defaults: no tipping check) on the slender order plus a few
  // boxes; whatever it does, the kept candidate is the best, and feedback never loses it.
  Order order = slender_order();
  order.items.push_back(box_item("c1", {0.1, 0.1, 0.1}, 0.3));
  order.items.push_back(box_item("c2", {0.12, 0.08, 0.06}, 0.2));
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 1;
  opt.verify = quick();
  const auto plan = [](const Order& o, std::uint64_t seed) {
    arrange::PlannerOptions po;
    po.seed = seed;
    po.time_limit_s = 0;
    PlannedCandidate c;
    c.plan = arrange::plan_robopack(o, po);
    return c;
  };
  const ScreenResult with = screen_candidates(order, plan, opt);
  opt.feedback_rounds = 0;
  const ScreenResult without = screen_candidates(order, plan, opt);
  ASSERT_EQ(without.candidates.size(), 1U);
  ASSERT_GE(with.candidates.size(), 1U);
  EXPECT_EQ(with.candidates[0].items_within_tolerance, without.candidates[0].items_within_tolerance);  // deterministic
  EXPECT_GE(with.candidates[with.chosen].items_within_tolerance, without.candidates[0].items_within_tolerance);
  for (const ScreenedCandidate& c : with.candidates) EXPECT_FALSE(better(c, with.candidates[with.chosen]));
}

ItemCheck item_check(int index, bool ok, double error, bool toppled) {
  ItemCheck c;
  c.order_index = index;
  c.within_tolerance = ok;
  c.settled_within_tolerance = true;
  c.at_rest = true;
  c.position_error = error;
  c.toppled = toppled;
  return c;
}

VerifyResult check_of(std::vector<ItemCheck> items, double wall_time) {
  VerifyResult r;
  r.items = std::move(items);
  r.items_checked = static_cast<int>(r.items.size());
  for (const ItemCheck& c : r.items) r.items_within_tolerance += c.within_tolerance ? 1 : 0;
  r.stable = true;
  r.wall_time = wall_time;
  return r;
}

TEST(Screen, WorstOfTakesEachItemsWorstCheck) {
  // Item 3 fails only in the first check, item 1 only in the second (listed in another order).
  const VerifyResult a = check_of({item_check(3, false, 0.006, false), item_check(1, true, 0.001, false)}, 1.0);
  const VerifyResult b = check_of({item_check(1, false, 0.040, true), item_check(3, true, 0.002, false)}, 2.0);
  const VerifyResult w = worst_of({a, b});
  ASSERT_EQ(w.items.size(), 2U);
  EXPECT_EQ(w.items[0].order_index, 3);  // the first check's order
  EXPECT_FALSE(w.items[0].within_tolerance);
  EXPECT_DOUBLE_EQ(w.items[0].position_error, 0.006);
  EXPECT_FALSE(w.items[1].within_tolerance);
  EXPECT_TRUE(w.items[1].toppled);
  EXPECT_DOUBLE_EQ(w.items[1].position_error, 0.040);
  EXPECT_EQ(w.items_checked, 2);
  EXPECT_EQ(w.items_within_tolerance, 0);
  EXPECT_EQ(w.toppled_items, 1);
  EXPECT_DOUBLE_EQ(w.max_displacement, 0.040);
  EXPECT_DOUBLE_EQ(w.wall_time, 3.0);
  // One check: as it is; none, or checks of different items: an error.
  EXPECT_EQ(worst_of({a}).items_within_tolerance, 1);
  EXPECT_THROW(worst_of({}), Error);
  EXPECT_THROW(worst_of({a, check_of({item_check(1, true, 0.0, false), item_check(4, true, 0.0, false)}, 0.0)}), Error);
}

TEST(Screen, AnExecutionIsACheckOfTheItemsWithATrajectory) {
  ExecutionResult e;
  ItemExecution placed, off, set_aside, no_motion;
  placed.order_index = 2;
  placed.has_trajectory = placed.picked = placed.placed_ok = true;
  placed.position_error = 0.001;
  placed.settled_position_error = 0.0005;
  placed.final_position = Vec3(0.1, 0.2, 0.05);
  off.order_index = 0;
  off.has_trajectory = off.picked = off.tipped = true;
  off.position_error = 0.05;
  off.tilt = 1.2;
  off.settled_position_error = 0.001;  // moved in the transport
  set_aside.order_index = 1;
  set_aside.has_trajectory = set_aside.picked = true;
  set_aside.position_error = std::numeric_limits<double>::infinity();  // lifted back, not placed
  no_motion.order_index = 3;
  e.items = {placed, off, set_aside, no_motion};
  e.items_total = 4;
  e.items_placed_ok = 1;
  const VerifyResult c = execution_check(e, VerifyOptions{});
  ASSERT_EQ(c.items.size(), 3U);  // not the item without a trajectory
  EXPECT_EQ(c.items_checked, 3);
  EXPECT_EQ(c.items[0].order_index, 2);
  EXPECT_TRUE(c.items[0].within_tolerance);
  EXPECT_TRUE(c.items[0].settled_within_tolerance);
  EXPECT_DOUBLE_EQ(c.items[0].final_position.y(), 0.2);
  EXPECT_FALSE(c.items[1].within_tolerance);
  EXPECT_TRUE(c.items[1].settled_within_tolerance);
  EXPECT_TRUE(c.items[1].toppled);
  EXPECT_FALSE(c.items[2].within_tolerance);
  EXPECT_FALSE(c.items[2].settled_within_tolerance);
  EXPECT_DOUBLE_EQ(c.items[2].position_error, 0.0);  // no pose to compare: finite figures
  EXPECT_EQ(c.items_within_tolerance, 1);
  EXPECT_EQ(c.toppled_items, 1);
  EXPECT_DOUBLE_EQ(c.max_displacement, 0.05);
  EXPECT_FALSE(c.stable);
}

TEST(Screen, ExecutionsJoinTheRatingItemByItem) {
  const VerifyResult rating = check_of({item_check(0, true, 0.001, false), item_check(1, true, 0.002, false),
                                        item_check(2, true, 0.001, false)}, 1.0);
  // The robot loses item 1 in one execution; another execution has no item 2 (not placed).
  const VerifyResult lost = check_of({item_check(1, false, 0.012, false), item_check(0, true, 0.003, false),
                                      item_check(2, true, 0.0, false), item_check(7, false, 0.5, true)}, 2.0);
  const VerifyResult short_of_one = check_of({item_check(0, true, 0.0, false), item_check(1, true, 0.0, false)}, 3.0);
  EXPECT_EQ(with_executions(rating, {}).items_within_tolerance, 3);
  const VerifyResult w = with_executions(rating, {lost, short_of_one});
  ASSERT_EQ(w.items.size(), 3U);  // the rating's items: item 7 of an execution is ignored
  EXPECT_TRUE(w.items[0].within_tolerance);
  EXPECT_DOUBLE_EQ(w.items[0].position_error, 0.003);
  EXPECT_FALSE(w.items[1].within_tolerance);
  EXPECT_DOUBLE_EQ(w.items[1].position_error, 0.012);
  EXPECT_FALSE(w.items[2].within_tolerance);  // the second execution did not place it
  EXPECT_EQ(w.items_within_tolerance, 1);
  EXPECT_EQ(w.toppled_items, 0);
  EXPECT_DOUBLE_EQ(w.max_displacement, 0.012);
  EXPECT_DOUBLE_EQ(w.wall_time, 6.0);
}

/// A fake robot for screen_candidates(): every item placed ok except the slender item (index 1)
/// when it stands (its height vertical), which the robot tips. Counts calls.
struct StandingTipsExecutor {
  std::vector<std::uint64_t> seeds;
  std::vector<VerifyResult> operator()(const Order&, const PlannedCandidate& c) {
    seeds.push_back(c.plan.summary.seed);
    const bool standing = vertical_dimension(c.plan.placements[1].orientation) == 2;
    return {check_of({item_check(0, true, 0.001, false), item_check(1, !standing, standing ? 0.3 : 0.001, standing)},
                     0.5)};
  }
};

TEST(Screen, TheBestCandidateIsExecutedAndTheRobotsLossFeedsTheRounds) {
  // Seed 2 stands the slender item along the transport: the physics check keeps it (tips only
  // at 4.9 m/s^2), but the robot tips it. Executed, the candidate has an item off target, so
  // the feedback round lays it down; that candidate is executed too, places both and is kept.
  const Order order = slender_order();
  SeedTurningPlanner planner;
  StandingTipsExecutor robot;
  ScreenOptions opt;
  opt.seeds = 1;
  opt.first_seed = 2;
  opt.feedback_rounds = 3;
  opt.verify = quick();
  std::vector<int> executed;
  ScreenProgress progress;
  progress.executed = [&](const ScreenedCandidate& c, int index) {
    executed.push_back(index);
    EXPECT_TRUE(c.executed);
  };
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt, progress, std::ref(robot));
  ASSERT_EQ(r.candidates.size(), 2U);
  EXPECT_EQ(executed, (std::vector<int>{0, 1}));
  const ScreenedCandidate& standing = r.candidates[0];
  EXPECT_TRUE(standing.executed);
  EXPECT_EQ(standing.executions_within_tolerance, (std::vector<int>{1}));
  EXPECT_EQ(standing.items_within_tolerance, 1);  // 2 of 2 in the physics check
  EXPECT_EQ(standing.toppled_items, 1);
  EXPECT_EQ(standing.failed, (std::vector<int>{1}));
  const ScreenedCandidate& lying = r.candidates[1];
  EXPECT_EQ(lying.feedback_round, 1);
  EXPECT_EQ(lying.restricted, (std::vector<int>{1}));
  EXPECT_TRUE(lying.executed);
  EXPECT_EQ(lying.executions_within_tolerance, (std::vector<int>{2}));
  EXPECT_EQ(lying.items_within_tolerance, 2);
  EXPECT_EQ(r.chosen, 1U);
  // Without the robot the standing candidate passes and no round runs.
  const ScreenResult unexecuted = screen_candidates(order, std::ref(planner), opt);
  ASSERT_EQ(unexecuted.candidates.size(), 1U);
  EXPECT_FALSE(unexecuted.candidates[0].executed);
  EXPECT_EQ(unexecuted.candidates[0].items_within_tolerance, 2);
}

TEST(Screen, ACandidateTheExecutionRatesWorseGivesWayAndTheNextIsExecuted) {
  // Seeds 1 and 2: the check tips seed 1's upright item (1 of 2) and keeps seed 2's standing
  // along the transport (2 of 2), which the robot tips. Executed, seed 2 ties seed 1 on the
  // counts and loses on the displacement (0.3 m against the check's tipped item), so seed 1 is
  // the best and is executed in turn; the rounds start from it. Each candidate is executed once.
  const Order order = slender_order();
  SeedTurningPlanner planner;
  StandingTipsExecutor robot;
  ScreenOptions opt;
  opt.seeds = 2;
  opt.first_seed = 1;
  opt.feedback_rounds = 1;
  opt.verify = quick();
  const ScreenResult r = screen_candidates(order, std::ref(planner), opt, {}, std::ref(robot));
  ASSERT_EQ(r.candidates.size(), 3U);
  EXPECT_EQ(robot.seeds, (std::vector<std::uint64_t>{2, 1, 1}));  // seed 2, seed 1, then the round's (seed 1's)
  for (const ScreenedCandidate& c : r.candidates) EXPECT_TRUE(c.executed);
  EXPECT_EQ(r.candidates[2].parent, 0);
  EXPECT_EQ(r.candidates[2].items_within_tolerance, 2);  // laid down
  EXPECT_EQ(r.chosen, 2U);
}

// Generated order 86 of the 100-order study (robopack generate --items 18 --seed 86) and the plan
// pack kept for it at 8ab0c85: the robot's execution tips item-15 (a wine glass box; 74.8 mm,
// 34 deg off), and so do the checks released from 5 and 10 mm (73-76 mm). Until 22 Dec 2026 the
// plain check (2 mm) found it 1.5 mm off, within tolerance: one of MuJoCo 2.2.2's box-box
// phantom contacts (sim/mujoco_support.hpp, drop_phantom_contacts()) kept it up. Without the
// phantom the plain check tips it as well, and the rating of every check agrees.
TEST(Screen, EveryReleaseGapRatesTheItemTheRobotTipsOnceThePhantomIsGone) {
  const std::filesystem::path data = std::filesystem::path(ROBOPACK_SOURCE_DIR) / "tests/sim/data";
  const Order order = io::read_order_file(data / "order-086.json");
  const Plan plan = io::read_plan_file(data / "order-086-plan.json", order);
  int wine = -1;
  for (std::size_t i = 0; i < order.items.size(); ++i)
    if (order.items[i].id == "item-15") wine = static_cast<int>(i);
  ASSERT_GE(wine, 0);
  const auto fixed = [&](const Order&, std::uint64_t) {
    PlannedCandidate c;
    c.plan = plan;
    return c;
  };
  ScreenOptions opt;
  opt.seeds = 1;
  opt.feedback_rounds = 0;
  opt.rating_release_gaps.clear();  // the plain check alone (the default adds 5 and 10 mm)
  const ScreenResult plain = screen_candidates(order, fixed, opt);
  ASSERT_EQ(plain.candidates.size(), 1U);
  EXPECT_EQ(plain.candidates[0].items_checked, 18);
  EXPECT_EQ(plain.candidates[0].items_within_tolerance, 17);
  EXPECT_EQ(plain.candidates[0].failed, std::vector<int>{wine});
  const VerifyResult v = verify(order, plan, opt.verify);
  EXPECT_GT(v.phantom_contacts, 0);  // the phantom is there, and taken out

  opt.rating_release_gaps = {0.005, 0.01};
  const ScreenResult rated = screen_candidates(order, fixed, opt);
  ASSERT_EQ(rated.candidates.size(), 1U);
  const ScreenedCandidate& c = rated.candidates[0];
  EXPECT_EQ(c.items_checked, 18);
  EXPECT_EQ(c.items_within_tolerance, 17);
  EXPECT_EQ(c.failed, std::vector<int>{wine});
  EXPECT_GT(c.max_displacement, 0.05);
  // The default rating's gaps are these; without gaps and size draws rate_candidate() is verify().
  EXPECT_EQ(ScreenOptions{}.rating_release_gaps, opt.rating_release_gaps);
  ScreenOptions none = opt;
  none.rating_release_gaps.clear();
  const VerifyResult r = rate_candidate(order, plan, none);
  EXPECT_EQ(r.items_within_tolerance, v.items_within_tolerance);
  EXPECT_DOUBLE_EQ(r.max_displacement, v.max_displacement);
  EXPECT_EQ(r.phantom_contacts, v.phantom_contacts);
}

TEST(Screen, SizeNoiseDrawsEachDimensionAroundTheOrdersSize) {
  Order order;
  order.container.size = Vec3(0.5, 0.4, 0.4);
  for (int k = 0; k < 200; ++k)
    order.items.push_back(box_item("i" + std::to_string(k), {0.1, 0.06, 0.2}, 0.3));
  Plan none;
  none.placements.resize(order.items.size());  // nothing packed: only the sizes are drawn
  const Order a = draw_sizes(order, none, 0.001, 7).order;
  ASSERT_EQ(a.items.size(), order.items.size());
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    EXPECT_EQ(a.items[i].id, order.items[i].id);
    EXPECT_DOUBLE_EQ(a.items[i].mass, order.items[i].mass);
    for (int d = 0; d < 3; ++d) {
      const double e = a.items[i].size(d) - order.items[i].size(d);
      sum += e;
      sum2 += e * e;
    }
  }
  const double n = 3.0 * static_cast<double>(a.items.size());
  EXPECT_LT(std::abs(sum / n), 0.0002);              // zero mean (600 draws: about 5 standard errors)
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.001, 0.00015);  // sigma 1 mm
  // Same seed, same sizes; another seed, other sizes; sigma 0: the order's own.
  EXPECT_EQ(draw_sizes(order, none, 0.001, 7).order.items[5].size, a.items[5].size);
  EXPECT_NE(draw_sizes(order, none, 0.001, 8).order.items[5].size, a.items[5].size);
  EXPECT_EQ(draw_sizes(order, none, 0.0, 7).order.items[5].size, order.items[5].size);
  // A draw never shrinks an item below half its size.
  for (const Item& it : draw_sizes(order, none, 0.5, 3).order.items)
    for (int d = 0; d < 3; ++d) EXPECT_GE(it.size(d), 0.5 * order.items[0].size(d));
}

/// A base slab, a box on it 1 mm above its top, a cube on that box, and a column on the floor
/// beside them.
std::pair<Order, Plan> stacked_order() {
  Order order;
  order.container.size = Vec3(0.4, 0.4, 0.3);
  order.items = {box_item("base", {0.2, 0.2, 0.05}, 1.0), box_item("box", {0.1, 0.1, 0.1}, 0.5),
                 box_item("cube", {0.05, 0.05, 0.05}, 0.2), box_item("column", {0.08, 0.08, 0.15}, 0.6)};
  Plan plan;
  plan.placements = {at({0.1, 0.1, 0.025}, Orientation::WDH), at({0.1, 0.1, 0.101}, Orientation::WDH),
                     at({0.1, 0.1, 0.176}, Orientation::WDH), at({0.3, 0.3, 0.075}, Orientation::WDH)};
  plan.sequence = {0, 3, 1, 2};
  return {order, plan};
}

TEST(Screen, DrawnSizesAreRestackedBottomUp) {
  const auto [order, plan] = stacked_order();
  const SizeDraw d = draw_sizes(order, plan, 0.003, 11);
  const auto h = [&](int i) { return d.order.items[static_cast<std::size_t>(i)].size.z(); };
  const auto p = [&](int i) { return d.plan.placements[static_cast<std::size_t>(i)].position; };
  EXPECT_NE(h(0), 0.05);
  // On the floor: on the floor; on a support: on its drawn top, with the planned gap (1 mm).
  EXPECT_DOUBLE_EQ(p(0).z(), 0.5 * h(0));
  EXPECT_DOUBLE_EQ(p(3).z(), 0.5 * h(3));
  EXPECT_NEAR(p(1).z(), h(0) + 0.001 + 0.5 * h(1), 1e-12);
  EXPECT_NEAR(p(2).z(), h(0) + 0.001 + h(1) + 0.5 * h(2), 1e-12);
  // Horizontal centres and everything else of the plan as planned.
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(p(i).x(), plan.placements[static_cast<std::size_t>(i)].position.x());
    EXPECT_DOUBLE_EQ(p(i).y(), plan.placements[static_cast<std::size_t>(i)].position.y());
  }
  EXPECT_EQ(d.plan.sequence, plan.sequence);
  // Sigma 0: the plan as it is.
  const SizeDraw same = draw_sizes(order, plan, 0.0, 11);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR((same.plan.placements[static_cast<std::size_t>(i)].position -
                 plan.placements[static_cast<std::size_t>(i)].position).norm(), 0.0, 1e-12);
}

TEST(Screen, TheRatingAddsOneCheckPerSizeDrawMeasuredOnTheRestackedPlan) {
  const auto [order, plan] = stacked_order();
  ScreenOptions opt;
  opt.verify = quick();
  opt.rating_release_gaps.clear();
  opt.rating_size_samples = 0;
  const VerifyResult plain = rate_candidate(order, plan, opt);
  EXPECT_EQ(plain.items_within_tolerance, 4);
  // Two draws: three checks; at sigma 0 each is the plain check.
  opt.rating_size_samples = 2;
  opt.rating_size_noise = 0.0;
  const VerifyResult same_size = rate_candidate(order, plan, opt);
  EXPECT_NE(same_size.message.find("worst of 3 checks"), std::string::npos) << same_size.message;
  ASSERT_EQ(same_size.items.size(), plain.items.size());
  for (std::size_t i = 0; i < plain.items.size(); ++i)
    EXPECT_DOUBLE_EQ(same_size.items[i].position_error, plain.items[i].position_error) << i;
  // Drawn with sigma 3 mm the cube sits millimetres higher or lower than planned, yet it is
  // measured against the restacked plan: nothing moves, every item stays within tolerance.
  opt.rating_size_noise = 0.003;
  const SizeDraw d1 = draw_sizes(order, plan, 0.003, 1);
  ASSERT_GT(std::abs(d1.plan.placements[2].position.z() - plan.placements[2].position.z()), 0.002);
  const VerifyResult drawn = rate_candidate(order, plan, opt);
  EXPECT_EQ(drawn.items_checked, 4);
  EXPECT_EQ(drawn.items_within_tolerance, 4);
  EXPECT_LT(drawn.max_displacement, 0.002);
}

TEST(Screen, BadOptionsThrowNamingTheField) {
  const Order order = slender_order();
  HandPlanner planner;
  ScreenOptions opt;
  opt.seeds = 0;
  try {
    screen_candidates(order, std::ref(planner), opt);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seeds"), std::string::npos) << e.what();
  }
  opt = ScreenOptions{};
  opt.feedback_rounds = -1;
  EXPECT_THROW(screen_candidates(order, std::ref(planner), opt), Error);
  opt = ScreenOptions{};
  opt.stable_ratio = 0;
  EXPECT_THROW(screen_candidates(order, std::ref(planner), opt), Error);
  opt = ScreenOptions{};
  opt.rating_release_gaps = {0.005, -0.001};
  try {
    screen_candidates(order, std::ref(planner), opt);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rating_release_gaps[1]"), std::string::npos) << e.what();
  }
  for (const auto& [field, bad] : std::vector<std::pair<std::string, std::function<void(ScreenOptions&)>>>{
           {"rating_size_samples", [](ScreenOptions& o) { o.rating_size_samples = -1; }},
           {"rating_margin", [](ScreenOptions& o) { o.rating_margin = -0.001; }},
           {"rating_size_noise", [](ScreenOptions& o) { o.rating_size_noise = std::nan(""); }}}) {
    opt = ScreenOptions{};
    bad(opt);
    try {
      screen_candidates(order, std::ref(planner), opt);
      FAIL() << field << ": no throw";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ScreenOptions::" + field + ":"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(planner.seeds.empty());
}

}  // namespace
}  // namespace robopack::sim
