// Tests of the PSO baseline (src/arrange/pso.cpp): the fast objective against hand-computed
// values and a slow reference built from geometry.hpp and the rule engine, and the
// optimiser's contract (seeding, bounds, orientations, failures, options).

#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/rules/engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

namespace robopack::arrange {
namespace {

using H = HandlingType;

Item make_item(const std::string& id, Vec3 size, double mass, std::initializer_list<H> types = {}) {
  Item it;
  it.id = id;
  it.name = id;
  it.size = size;
  it.mass = mass;
  TypeSet t;
  for (H h : types) t.insert(h);
  it.types = normalized_types(t);
  return it;
}

/// The paper's 11 items, container and rules (examples/paper/order.json, in SI units).
Order paper_order() {
  Order o;
  o.name = "paper";
  o.container.size = Vec3(0.320, 0.270, 0.360);
  auto add = [&](const char* id, double w, double d, double h, double g,
                 std::initializer_list<H> ts) {
    o.items.push_back(make_item(id, Vec3(w, d, h) / 1000.0, g / 1000.0, ts));
  };
  add("canned-food", 77, 77, 196, 681, {H::Rigid});
  add("coffee-bottle", 90, 90, 175, 570, {H::Rigid});
  add("liquid-detergent", 155, 80, 235, 784, {H::Deformable});
  add("powder-pouch", 140, 70, 200, 485, {H::Deformable});
  add("snack-a", 150, 240, 42, 181, {H::Breakable});
  add("snack-b", 170, 52, 250, 138, {H::Breakable, H::Deformable});
  add("baby-wipes", 230, 115, 65, 373, {});
  add("expo-eraser", 135, 55, 35, 20, {});
  add("ball-container", 80, 80, 220, 220, {});
  add("speed-stick", 65, 60, 144, 272, {});
  add("tissue-box", 110, 110, 130, 168, {});
  o.rules = paper_rules();
  return o;
}

Plan plan_of(const std::vector<Vec3>& centres, const std::vector<Orientation>& orient) {
  Plan p;
  for (std::size_t i = 0; i < centres.size(); ++i)
    p.placements.push_back(Placement{true, centres[i], orient[i], ""});
  return p;
}

/// A slow, independent evaluation of the paper's terms (every item packed).
PaperTerms reference_terms(const Order& order, const Plan& plan, const MetricsOptions& mo,
                           bool contact_and_type) {
  const int n = static_cast<int>(order.items.size());
  PaperTerms t;
  std::vector<Aabb> box;
  for (int i = 0; i < n; ++i) box.push_back(plan.box(order, i));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double v = 1;
      for (int a = 0; a < 3; ++a) {
        const double l = paper_overlap_length(plan.placements[i].position[a], box[i].size()[a],
                                              plan.placements[j].position[a], box[j].size()[a]);
        v *= l > mo.min_overlap ? l : 0.0;  // slivers up to min_overlap are touching
      }
      t.v_overlap += v;
    }
  Vec3 g = Vec3::Zero();
  double m = 0;
  for (int i = 0; i < n; ++i) {
    g += order.items[i].mass * plan.placements[i].position;
    m += order.items[i].mass;
  }
  g /= m;
  t.d_cog = (g - order.container.floor_centre()).norm();
  for (int i = 0; i < n; ++i) {
    if (std::abs(box[i].min.z()) <= mo.contact_tolerance) continue;
    double best = 0;
    for (int j = 0; j < n; ++j) {
      const Rect f = footprint_intersection(box[i], box[j]);
      if (j != i && std::abs(box[i].min.z() - box[j].max.z()) <= mo.contact_tolerance &&
          f.max.x() - f.min.x() > mo.min_overlap && f.max.y() - f.min.y() > mo.min_overlap)
        best = std::max(best, f.area());
    }
    t.s_contact += footprint(box[i]).area() - best;
  }
  t.c = rules::penalty_sum(order, rules::find_violations(order, plan, mo.rule_options()));
  const PaperConstants& k = mo.paper;
  t.f_overlap = 1 / (t.v_overlap + k.eps_overlap);
  t.f_cog = 1 / (t.d_cog + k.eps_cog);
  t.f_contact = 1 / (t.s_contact + k.eps_contact);
  t.f_type = 1 / (t.c + k.eps_type);
  t.f = k.w_overlap * t.f_overlap + k.w_cog * t.f_cog;
  if (contact_and_type) t.f += k.w_contact * t.f_contact + k.w_type * t.f_type;
  return t;
}

void expect_terms_near(const PaperTerms& a, const PaperTerms& b) {
  EXPECT_NEAR(a.v_overlap, b.v_overlap, 1e-15);
  EXPECT_NEAR(a.d_cog, b.d_cog, 1e-14);
  EXPECT_NEAR(a.s_contact, b.s_contact, 1e-14);
  EXPECT_EQ(a.c, b.c);
  EXPECT_NEAR(a.f, b.f, 1e-12 * std::abs(b.f));
}

// ---------------------------------------------------------------------------------------
// The objective

// Four items, every term worked out by hand (see the comments).
TEST(PaperObjective, HandComputedTerms) {
  Order o;
  o.container.size = Vec3(0.4, 0.3, 0.3);
  o.items = {make_item("A", {0.2, 0.1, 0.1}, 1.0, {H::Deformable}),
             make_item("B", {0.1, 0.1, 0.1}, 1.0, {H::Rigid}),
             make_item("C", {0.1, 0.2, 0.1}, 2.0, {}),
             make_item("D", {0.1, 0.1, 0.1}, 1.0, {H::Breakable})};
  o.rules = paper_rules();
  const std::vector<Vec3> c = {{0.10, 0.05, 0.05},   // A on the floor, x [0, 0.2]
                               {0.15, 0.05, 0.15},   // B rests on A (and a sliver of D)
                               {0.35, 0.10, 0.10},   // C floats: bottom at 0.05
                               {0.24, 0.05, 0.05}};  // D on the floor, x [0.19, 0.29]
  const std::vector<Orientation> orient(4, Orientation::WDH);
  const PaperObjective obj(o, MetricsOptions{});
  auto ws = obj.make_workspace();
  const PaperTerms t = obj.evaluate(c, orient, ws);

  // Only A and D overlap: ol_x = (0.2 + 0.1)/2 − 0.14 = 0.01, ol_y = 0.1, ol_z = 0.1.
  EXPECT_NEAR(t.v_overlap, 1e-4, 1e-15);
  // G = (1.19, 0.35, 0.45) / 5; C = (0.2, 0.15, 0); G − C = (0.038, −0.08, 0.09).
  EXPECT_NEAR(t.d_cog, std::sqrt(0.038 * 0.038 + 0.08 * 0.08 + 0.09 * 0.09), 1e-14);
  // A, D on the floor; B fully on A (best supporter); C touches nothing: 0.1·0.2.
  EXPECT_NEAR(t.s_contact, 0.02, 1e-14);
  // Rule 1: A (and D) below rigid B: 3. Rule 2: B above deformable A: 1.
  // Rule 3: rigid B within the 10 mm margins of breakable D: 3.
  EXPECT_EQ(t.c, 7.0);
  const double f = 1e7 / (1e-4 + 1e-6) + 8e5 / (t.d_cog + 1e-3) + 5e5 / (0.02 + 1e-3) +
                   3e5 / (7.0 + 1.0);
  EXPECT_NEAR(t.f, f, 1e-9 * f);

  // The compared method sums only the first two terms.
  const PaperObjective cmp(o, MetricsOptions{}, false);
  const PaperTerms tc = cmp.evaluate(c, orient, ws);
  EXPECT_NEAR(tc.f, 1e7 / (1e-4 + 1e-6) + 8e5 / (t.d_cog + 1e-3), 1e-9 * f);
  EXPECT_EQ(tc.c, 7.0);  // still reported with all_terms
  const PaperTerms tf = cmp.evaluate(c, orient, ws, false);
  EXPECT_EQ(tf.c, 0.0);  // skipped for speed
  EXPECT_EQ(tf.f, tc.f);
}

// Random arrangements of the paper order, with many exact contacts (items dropped onto the
// floor or onto the top of another), against the slow reference.
TEST(PaperObjective, MatchesReferenceOnRandomArrangements) {
  const Order o = paper_order();
  const int n = static_cast<int>(o.items.size());
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (bool full : {true, false}) {
    const PaperObjective obj(o, MetricsOptions{}, full);
    auto ws = obj.make_workspace();
    int with_contact = 0, with_rules = 0, with_overlap = 0;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<Vec3> c(n);
      std::vector<Orientation> orient(n);
      for (int i = 0; i < n; ++i) {
        orient[i] = kAllOrientations[static_cast<int>(u(rng) * 6) % 6];
        const Vec3 s = oriented_size(o.items[i].size, orient[i]);
        for (int a = 0; a < 3; ++a) c[i][a] = 0.5 * s[a] + u(rng) * (o.container.size[a] - s[a]);
        const double r = u(rng);
        if (r < 0.3) {
          c[i].z() = 0.5 * s.z();  // on the floor
        } else if (r < 0.7 && i > 0) {  // on top of an earlier item
          const int j = static_cast<int>(u(rng) * i) % i;
          c[i].z() = c[j].z() + 0.5 * oriented_size(o.items[j].size, orient[j]).z() + 0.5 * s.z();
          c[i].x() = c[j].x() + (u(rng) - 0.5) * 0.1;
          c[i].y() = c[j].y() + (u(rng) - 0.5) * 0.1;
        }
      }
      const Plan plan = plan_of(c, orient);
      const PaperTerms fast = obj.evaluate(c, orient, ws);
      const PaperTerms ref = reference_terms(o, plan, MetricsOptions{}, full);
      expect_terms_near(fast, ref);
      expect_terms_near(fast, paper_terms(o, plan, MetricsOptions{}, full));  // metrics.cpp
      with_contact += ref.s_contact < 0.95 * 0.3 ? 1 : 0;
      with_rules += ref.c > 0 ? 1 : 0;
      with_overlap += ref.v_overlap > 0 ? 1 : 0;
    }
    // The sample exercises every branch.
    EXPECT_GT(with_contact, 50);
    EXPECT_GT(with_rules, 50);
    EXPECT_GT(with_overlap, 50);
  }
}

// Overlap lengths up to min_overlap (1 µm) are touching, as in metrics.cpp.
TEST(PaperObjective, SliversAreTouching) {
  Order o;
  o.container.size = Vec3(0.3, 0.1, 0.1);
  o.items = {make_item("a", {0.1, 0.1, 0.1}, 1.0), make_item("b", {0.1, 0.1, 0.1}, 1.0)};
  const PaperObjective obj(o, MetricsOptions{});
  auto ws = obj.make_workspace();
  const std::vector<Orientation> orient(2, Orientation::WDH);
  // 0.5 µm interpenetration along x: not overlap.
  std::vector<Vec3> c = {{0.05, 0.05, 0.05}, {0.15 - 0.5e-6, 0.05, 0.05}};
  EXPECT_EQ(obj.evaluate(c, orient, ws).v_overlap, 0.0);
  EXPECT_EQ(paper_terms(o, plan_of(c, orient)).v_overlap, 0.0);
  // 2 µm: overlap of 2e-6 · 0.1 · 0.1 m^3.
  c[1].x() = 0.15 - 2e-6;
  EXPECT_NEAR(obj.evaluate(c, orient, ws).v_overlap, 2e-8, 1e-15);
}

TEST(PaperObjective, RejectsMismatchedInput) {
  const Order o = paper_order();
  const PaperObjective obj(o, MetricsOptions{});
  auto ws = obj.make_workspace();
  const std::vector<Vec3> c(3, Vec3::Zero());
  const std::vector<Orientation> orient(3, Orientation::WDH);
  EXPECT_THROW(obj.evaluate(c, orient, ws), Error);
}

// ---------------------------------------------------------------------------------------
// The optimiser

PsoOptions small_budget(std::uint64_t seed = 1) {
  PsoOptions p;
  p.seed = seed;
  p.particles = 20;
  p.iterations = 100;
  return p;
}

TEST(PlanPso, SameSeedSamePlan) {
  const Order o = paper_order();
  const Plan a = plan_pso(o, small_budget(7));
  const Plan b = plan_pso(o, small_budget(7));
  const Plan c = plan_pso(o, small_budget(8));
  ASSERT_EQ(a.placements.size(), o.items.size());
  bool differs = false;
  for (std::size_t i = 0; i < o.items.size(); ++i) {
    EXPECT_EQ(a.placements[i].position, b.placements[i].position);
    EXPECT_EQ(a.placements[i].orientation, b.placements[i].orientation);
    differs = differs || a.placements[i].position != c.placements[i].position;
  }
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.summary.message, b.summary.message);
  EXPECT_TRUE(differs);
}

TEST(PlanPso, SummaryIsFilledIn) {
  const Order o = paper_order();
  PsoOptions p = small_budget(3);
  const Plan plan = plan_pso(o, p);
  EXPECT_EQ(plan.summary.planner, "pso");
  EXPECT_EQ(plan.summary.seed, 3U);
  EXPECT_EQ(plan.summary.iterations, 100);
  EXPECT_EQ(plan.summary.evaluations, 20 * 101);  // initial swarm + one per particle and iteration
  EXPECT_GE(plan.summary.time_s, 0.0);
  EXPECT_FALSE(plan.summary.message.empty());
  p.compared = true;
  EXPECT_EQ(plan_pso(o, p).summary.planner, "pso-compared");
  // Every item packed, the sequence a permutation of all items.
  EXPECT_EQ(plan.packed_count(), static_cast<int>(o.items.size()));
  std::vector<int> seq = plan.sequence;
  std::sort(seq.begin(), seq.end());
  for (int i = 0; i < static_cast<int>(seq.size()); ++i) EXPECT_EQ(seq[i], i);
  EXPECT_EQ(seq.size(), o.items.size());
}

TEST(PlanPso, ProgressIsMonotoneAndEndsAtOne) {
  const Order o = paper_order();
  PsoOptions p = small_budget();
  std::vector<double> seen;
  p.progress = [&](double f) { seen.push_back(f); };
  plan_pso(o, p);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_GE(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(PlanPso, TimeLimitStopsEarly) {
  const Order o = paper_order();
  PsoOptions p = small_budget();
  p.iterations = 1'000'000;
  p.time_limit_s = 1e-9;  // already over at the first check
  const Plan plan = plan_pso(o, p);
  EXPECT_EQ(plan.summary.iterations, 0);
  EXPECT_NE(plan.summary.message.find("time limit"), std::string::npos);
  EXPECT_EQ(plan.packed_count(), static_cast<int>(o.items.size()));
}

// Random orders with random orientation restrictions: every plan lies inside the container
// and uses only allowed orientations.
TEST(PlanPso, InsideContainerAndOrientationsRespected) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    Order o;
    o.container.size = Vec3(0.2 + 0.2 * u(rng), 0.2 + 0.2 * u(rng), 0.2 + 0.2 * u(rng));
    const int n = 2 + trial % 5;
    for (int i = 0; i < n; ++i) {
      Item it = make_item("i" + std::to_string(i),
                          Vec3(0.02 + 0.15 * u(rng), 0.02 + 0.15 * u(rng), 0.02 + 0.15 * u(rng)),
                          0.1 + u(rng), {static_cast<H>(static_cast<int>(u(rng) * 4) % 4)});
      const int kind = static_cast<int>(u(rng) * 3);
      if (kind == 1) it.orientations = OrientationSet::keeping_vertical(static_cast<int>(u(rng) * 3) % 3);
      if (kind == 2) it.orientations = OrientationSet{static_cast<std::uint8_t>(1U << (trial % 6))};
      o.items.push_back(it);
    }
    o.rules = paper_rules();
    PsoOptions p = small_budget(static_cast<std::uint64_t>(trial));
    p.compared = trial % 2 == 1;
    const Plan plan = plan_pso(o, p);
    for (int i = 0; i < n; ++i) {
      const Placement& pl = plan.placements[i];
      EXPECT_TRUE(pl.packed);
      EXPECT_TRUE(o.items[i].orientations.contains(pl.orientation)) << "trial " << trial << " item " << i;
      const Aabb b = plan.box(o, i);
      EXPECT_TRUE((b.min.array() >= -1e-12).all()) << "trial " << trial << " item " << i;
      EXPECT_TRUE((b.max.array() <= o.container.size.array() + 1e-12).all())
          << "trial " << trial << " item " << i;
    }
  }
}

// An item long enough to fit only lying along the container's x axis.
TEST(PlanPso, UsesOnlyOrientationsThatFit) {
  Order o;
  o.container.size = Vec3(0.5, 0.2, 0.2);
  o.items = {make_item("long", {0.1, 0.1, 0.4}, 1.0)};  // H = 0.4 must lie along x
  const Plan plan = plan_pso(o, small_budget());
  const Orientation r = plan.placements[0].orientation;
  EXPECT_TRUE(r == Orientation::HWD || r == Orientation::HDW) << to_string(r);
  EXPECT_TRUE(plan.summary.success);

  o.items[0].orientations = OrientationSet::keeping_vertical(2);  // H vertical: never fits
  try {
    plan_pso(o, small_budget());
    FAIL() << "expected robopack::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("items[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("long"), std::string::npos) << e.what();
  }
}

// Two cubes of equal mass in a shaft one cube wide: they must stack, and either order
// gives the same F_COG. Swapping two stacked cubes means passing through overlap, which
// the overlap term forbids, so both methods restart on stagnation (every 20 iterations)
// and keep their best. The full objective then always puts the deformable cube on top
// (rule 2: C = 0); the compared method, blind to rules, picks either.
TEST(PlanPso, FullObjectiveHonoursRulesCompared) {
  Order o;
  o.container.size = Vec3(0.1, 0.1, 0.5);
  o.items = {make_item("soft", {0.1, 0.1, 0.1}, 1.0, {H::Deformable}),
             make_item("box", {0.1, 0.1, 0.1}, 1.0)};
  o.rules = paper_rules();
  int compared_violations = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PsoOptions p = small_budget(seed);
    p.particles = 30;
    p.iterations = 300;
    p.stall_iterations = 20;
    const Plan full = plan_pso(o, p);
    ASSERT_TRUE(full.summary.success) << full.summary.message;
    const PaperTerms tf = reference_terms(o, full, p.metrics, true);
    EXPECT_LE(tf.v_overlap, 1e-9);
    EXPECT_EQ(tf.c, 0.0) << "seed " << seed;
    EXPECT_LT(tf.s_contact, 1e-12) << "seed " << seed;  // the upper cube rests on the lower
    EXPECT_GT(full.placements[0].position.z(), full.placements[1].position.z());
    EXPECT_EQ(full.sequence, (std::vector<int>{1, 0}));  // the upper one goes in last

    p.compared = true;
    const Plan cmp = plan_pso(o, p);
    ASSERT_TRUE(cmp.summary.success) << cmp.summary.message;
    const PaperTerms tc = reference_terms(o, cmp, p.metrics, false);
    EXPECT_LE(tc.v_overlap, 1e-9);
    compared_violations += tc.c > 0 ? 1 : 0;
  }
  EXPECT_GE(compared_violations, 2);
}

// Three items that fit side by side on the floor: zero overlap with a small budget.
TEST(PlanPso, FindsZeroOverlapOnATinyOrder) {
  Order o;
  o.container.size = Vec3(0.3, 0.2, 0.2);
  o.items = {make_item("a", {0.1, 0.1, 0.1}, 1.0), make_item("b", {0.12, 0.08, 0.1}, 0.5),
             make_item("c", {0.05, 0.15, 0.1}, 0.3, {H::Rigid})};
  o.rules = paper_rules();
  for (bool compared : {false, true})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      PsoOptions p = small_budget(seed);
      p.compared = compared;
      p.particles = 30;
      p.iterations = 300;
      const Plan plan = plan_pso(o, p);
      EXPECT_TRUE(plan.summary.success) << plan.summary.message;
      EXPECT_LE(reference_terms(o, plan, p.metrics, true).v_overlap, 1e-9);
    }
}

// Two items that cannot both fit: a failure, reported, with positions still filled in.
TEST(PlanPso, OverlapIsReportedAsFailure) {
  Order o;
  o.container.size = Vec3(0.2, 0.2, 0.2);
  o.items = {make_item("a", {0.15, 0.15, 0.15}, 1.0), make_item("b", {0.15, 0.15, 0.15}, 1.0)};
  const Plan plan = plan_pso(o, small_budget());
  EXPECT_FALSE(plan.summary.success);
  EXPECT_NE(plan.summary.message.find("overlap"), std::string::npos) << plan.summary.message;
  EXPECT_EQ(plan.packed_count(), 2);
  for (int i = 0; i < 2; ++i) {
    const Aabb b = plan.box(o, i);
    EXPECT_TRUE((b.min.array() >= -1e-12).all());
    EXPECT_TRUE((b.max.array() <= o.container.size.array() + 1e-12).all());
  }
}

TEST(PlanPso, RestartsKeepTheBestAndStayDeterministic) {
  const Order o = paper_order();
  PsoOptions p = small_budget(11);
  p.stall_iterations = 5;
  const Plan a = plan_pso(o, p);
  const Plan b = plan_pso(o, p);
  EXPECT_EQ(a.summary.message, b.summary.message);
  EXPECT_EQ(a.summary.iterations, 100);
  EXPECT_GT(a.summary.evaluations, 20 * 101);  // restarts re-evaluate a fresh swarm
}

TEST(PlanPso, EmptyOrder) {
  Order o;
  o.container.size = Vec3(0.2, 0.2, 0.2);
  const Plan plan = plan_pso(o, small_budget());
  EXPECT_TRUE(plan.summary.success);
  EXPECT_TRUE(plan.placements.empty());
}

TEST(PsoOptions, ValidateNamesTheBadField) {
  auto message = [](PsoOptions p) -> std::string {
    try {
      p.validate();
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(PsoOptions{}), "");
  PsoOptions p;
  p.particles = 1;
  EXPECT_EQ(message(p), "pso.particles: must be >= 2, got 1");
  p = {};
  p.iterations = 0;
  EXPECT_EQ(message(p), "pso.iterations: must be >= 1, got 0");
  p = {};
  p.time_limit_s = -1;
  EXPECT_EQ(message(p), "pso.time_limit_s: must be >= 0 (0: no limit), got -1");
  p = {};
  p.inertia = 1.5;
  EXPECT_EQ(message(p), "pso.inertia: must be in [0, 1), got 1.5");
  p = {};
  p.max_velocity = 0;
  EXPECT_EQ(message(p), "pso.max_velocity: must be in (0, 1], got 0");
  p = {};
  p.social = std::nan("");
  EXPECT_EQ(message(p), "pso.social: must be >= 0, got nan");
  p = {};
  p.metrics.paper.eps_overlap = 0;
  EXPECT_EQ(message(p), "pso.metrics.paper.eps_overlap: must be > 0, got 0");
  p = {};
  p.stall_iterations = -2;
  EXPECT_EQ(message(p), "pso.stall_iterations: must be >= 0 (0: never restart), got -2");
  // plan_pso() validates too.
  p = {};
  p.particles = 0;
  EXPECT_THROW(plan_pso(paper_order(), p), Error);
}

}  // namespace
}  // namespace robopack::arrange
