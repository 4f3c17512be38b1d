// Properties of the metrics over seeded random arrangements.
#include "robopack/arrange/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>

namespace robopack::arrange {
namespace {

struct Scene {
  Order order;
  Plan plan;
};

/// A random arrangement of `n` items in a 0.32 x 0.27 x 0.36 box: some stacked exactly on
/// others (to exercise contact), some on the floor, some anywhere; random orientations,
/// types, a few unpacked.
Scene random_scene(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene sc;
  sc.order.container.size = Vec3(0.32, 0.27, 0.36);
  sc.order.rules = paper_rules();
  for (int i = 0; i < n; ++i) {
    Item it;
    it.id = "i";
    it.id += std::to_string(i);
    it.size = Vec3(0.03 + 0.1 * u(rng), 0.03 + 0.1 * u(rng), 0.03 + 0.1 * u(rng));
    it.mass = 0.05 + u(rng);
    it.types = normalized_types(TypeSet{static_cast<std::uint8_t>(rng() & 0x07U)});
    sc.order.items.push_back(it);
    Placement p;
    p.packed = u(rng) < 0.9;
    p.orientation = kAllOrientations[rng() % 6];
    const Vec3 s = oriented_size(it.size, p.orientation);
    p.position = Vec3(u(rng) * 0.32, u(rng) * 0.27, 0.5 * s.z());
    const double mode = u(rng);
    if (mode < 0.4 && i > 0) {
      // On top of an earlier item, near its centre.
      const int j = static_cast<int>(rng() % static_cast<unsigned>(i));
      const Aabb b = sc.plan.box(sc.order, j);
      p.position.x() = b.centre().x() + (u(rng) - 0.5) * b.size().x();
      p.position.y() = b.centre().y() + (u(rng) - 0.5) * b.size().y();
      p.position.z() = b.max.z() + 0.5 * s.z();
    } else if (mode > 0.8) {
      p.position.z() = 0.5 * s.z() + u(rng) * 0.25;  // Anywhere above the floor.
    }
    sc.plan.placements.push_back(p);
  }
  return sc;
}

class MetricsProperties : public ::testing::Test {
 protected:
  std::mt19937 rng{20240601};
  static constexpr int kScenes = 150;
};

TEST_F(MetricsProperties, PaperOverlapEqualsExactAndIsZeroIffDisjoint) {
  for (int k = 0; k < kScenes; ++k) {
    const Scene sc = random_scene(rng, 2 + k % 14);
    const Metrics m = evaluate(sc.order, sc.plan);
    ASSERT_NEAR(m.paper.v_overlap, m.overlap_volume, 1e-12);
    // Disjoint: no pair overlaps by more than the 1 µm touching tolerance along all axes.
    bool disjoint = true;
    for (std::size_t i = 0; i < sc.order.items.size(); ++i)
      for (std::size_t j = i + 1; j < sc.order.items.size(); ++j) {
        if (!sc.plan.placements[i].packed || !sc.plan.placements[j].packed) continue;
        const Aabb a = sc.plan.box(sc.order, static_cast<int>(i));
        const Aabb b = sc.plan.box(sc.order, static_cast<int>(j));
        bool all = true;
        for (int ax = 0; ax < 3; ++ax)
          all = all && interval_overlap(a.min[ax], a.max[ax], b.min[ax], b.max[ax]) > 1e-6;
        if (all) disjoint = false;
      }
    ASSERT_EQ(m.paper.v_overlap == 0.0, disjoint);
    ASSERT_EQ(m.overlap_volume == 0.0, disjoint);
  }
}

TEST_F(MetricsProperties, SupportBounds) {
  for (int k = 0; k < kScenes; ++k) {
    const Scene sc = random_scene(rng, 2 + k % 14);
    const Metrics m = evaluate(sc.order, sc.plan);
    ASSERT_EQ(static_cast<int>(m.per_item.size()), m.items_packed);
    double sum_union = 0.0, sum_paper = 0.0, min_ratio = 1.0;
    int unstable = 0;
    for (const ItemMetrics& im : m.per_item) {
      const Vec3 s = sc.plan.placed_size(sc.order, im.item);
      const double base = s.x() * s.y();
      ASSERT_GE(im.support_ratio, 0.0);
      ASSERT_LE(im.support_ratio, 1.0 + 1e-12);
      ASSERT_NEAR(im.unsupported_area, base * (1.0 - im.support_ratio), 1e-12);
      // The union of all patches covers at least the best single one.
      ASSERT_LE(im.unsupported_area, im.paper_unsupported_area + 1e-12);
      ASSERT_GE(im.paper_unsupported_area, 0.0);
      ASSERT_LE(im.paper_unsupported_area, base + 1e-12);
      if (im.on_floor) {
        ASSERT_EQ(im.support_ratio, 1.0);
      }
      if (im.stable) {
        ASSERT_GT(im.support_ratio, 0.0);
      }
      if (!im.on_floor && im.supporters.empty()) {
        ASSERT_FALSE(im.stable);
      }
      ASSERT_TRUE(std::is_sorted(im.supporters.begin(), im.supporters.end()));
      sum_union += im.unsupported_area;
      sum_paper += im.paper_unsupported_area;
      min_ratio = std::min(min_ratio, im.support_ratio);
      unstable += im.stable ? 0 : 1;
    }
    ASSERT_NEAR(m.unsupported_area, sum_union, 1e-12);
    ASSERT_NEAR(m.paper.s_contact, sum_paper, 1e-12);
    ASSERT_EQ(m.min_support_ratio, min_ratio);
    ASSERT_EQ(m.unstable_items, unstable);
  }
}

TEST_F(MetricsProperties, LiftingEverythingLeavesEverythingUnsupported) {
  for (int k = 0; k < kScenes; ++k) {
    Scene sc = random_scene(rng, 2 + k % 14);
    const Metrics before = evaluate(sc.order, sc.plan);
    // Lift everything by 5 mm (more than the 1 mm contact tolerance): nothing is on the
    // floor any more, contacts between items are kept, and items without a supporter are
    // wholly unsupported.
    for (Placement& p : sc.plan.placements) p.position.z() += 0.005;
    const Metrics m = evaluate(sc.order, sc.plan);
    ASSERT_EQ(m.per_item.size(), before.per_item.size());
    double expected_s = 0.0;
    for (std::size_t i = 0; i < m.per_item.size(); ++i) {
      const ItemMetrics& im = m.per_item[i];
      const Vec3 s = sc.plan.placed_size(sc.order, im.item);
      ASSERT_FALSE(im.on_floor);
      ASSERT_EQ(im.supporters, before.per_item[i].supporters);
      if (im.supporters.empty()) {
        ASSERT_EQ(im.support_ratio, 0.0);
        ASSERT_FALSE(im.stable);
        ASSERT_NEAR(im.paper_unsupported_area, s.x() * s.y(), 1e-12);
        expected_s += s.x() * s.y();
      } else {
        ASSERT_NEAR(im.paper_unsupported_area, before.per_item[i].paper_unsupported_area, 1e-9);
        expected_s += im.paper_unsupported_area;
      }
    }
    ASSERT_NEAR(m.paper.s_contact, expected_s, 1e-12);
    // Items standing only on the floor: all of them become unsupported.
    Scene flat = sc;
    for (std::size_t i = 0; i < flat.plan.placements.size(); ++i) {
      Placement& p = flat.plan.placements[i];
      p.position.x() = 0.2 * static_cast<double>(i);  // Apart from each other.
      p.position.z() = 0.5 * flat.plan.placed_size(flat.order, static_cast<int>(i)).z() + 0.005;
    }
    const Metrics f = evaluate(flat.order, flat.plan);
    ASSERT_EQ(f.unstable_items, f.items_packed);
    ASSERT_EQ(f.min_support_ratio, f.items_packed > 0 ? 0.0 : 1.0);
    double bases = 0.0;
    for (const ItemMetrics& im : f.per_item) {
      const Vec3 s = flat.plan.placed_size(flat.order, im.item);
      bases += s.x() * s.y();
    }
    ASSERT_NEAR(f.paper.s_contact, bases, 1e-12);
    ASSERT_NEAR(f.unsupported_area, bases, 1e-12);
  }
}

TEST_F(MetricsProperties, TranslationInvariance) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int k = 0; k < kScenes; ++k) {
    const Scene sc = random_scene(rng, 2 + k % 14);
    const Metrics a = evaluate(sc.order, sc.plan);
    // Any translation keeps the overlap; a horizontal one keeps support and rules too.
    Scene moved = sc;
    const Vec3 t(u(rng), u(rng), 0.0);
    for (Placement& p : moved.plan.placements) p.position += t;
    const Metrics b = evaluate(moved.order, moved.plan);
    ASSERT_NEAR(b.paper.v_overlap, a.paper.v_overlap, 1e-12);
    ASSERT_NEAR(b.paper.f_overlap, a.paper.f_overlap, 1e-6 * a.paper.f_overlap);
    ASSERT_NEAR(b.paper.s_contact, a.paper.s_contact, 1e-9);
    ASSERT_NEAR(b.unsupported_area, a.unsupported_area, 1e-9);
    ASSERT_EQ(b.violations, a.violations);
    ASSERT_NEAR(b.cog_height, a.cog_height, 1e-12);
    Scene up = sc;
    for (Placement& p : up.plan.placements) p.position.z() += 0.7;
    ASSERT_NEAR(evaluate(up.order, up.plan).paper.v_overlap, a.paper.v_overlap, 1e-12);
  }
}

TEST_F(MetricsProperties, PermutingItemsChangesNothing) {
  for (int k = 0; k < kScenes; ++k) {
    const Scene sc = random_scene(rng, 2 + k % 14);
    const int n = static_cast<int>(sc.order.items.size());
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Scene p = sc;
    for (int i = 0; i < n; ++i) {
      p.order.items[i] = sc.order.items[perm[i]];
      p.plan.placements[i] = sc.plan.placements[perm[i]];
    }
    const Metrics a = evaluate(sc.order, sc.plan);
    const Metrics b = evaluate(p.order, p.plan);
    ASSERT_NEAR(a.paper.v_overlap, b.paper.v_overlap, 1e-12);
    ASSERT_NEAR(a.paper.s_contact, b.paper.s_contact, 1e-12);
    ASSERT_NEAR(a.unsupported_area, b.unsupported_area, 1e-12);
    ASSERT_NEAR(a.paper.d_cog, b.paper.d_cog, 1e-12);
    ASSERT_DOUBLE_EQ(a.paper.c, b.paper.c);
    ASSERT_EQ(a.rule_violations, b.rule_violations);
    ASSERT_EQ(a.violations.size(), b.violations.size());
    ASSERT_EQ(a.unstable_items, b.unstable_items);
  }
}

TEST_F(MetricsProperties, UnpackedItemsDoNotCount) {
  for (int k = 0; k < kScenes; ++k) {
    Scene sc = random_scene(rng, 2 + k % 14);
    const Metrics a = evaluate(sc.order, sc.plan);
    // An unpacked item overlapping everything.
    Item big;
    big.id = "big";
    big.size = Vec3(0.3, 0.3, 0.3);
    big.mass = 100.0;
    big.types = TypeSet::of(HandlingType::Rigid);
    sc.order.items.push_back(big);
    Placement p;
    p.packed = false;
    p.position = Vec3(0.16, 0.135, 0.15);
    sc.plan.placements.push_back(p);
    const Metrics b = evaluate(sc.order, sc.plan);
    ASSERT_EQ(b.items_total, a.items_total + 1);
    ASSERT_EQ(b.items_packed, a.items_packed);
    ASSERT_EQ(b.paper.f, a.paper.f);
    ASSERT_EQ(b.unsupported_area, a.unsupported_area);
    ASSERT_EQ(b.violations, a.violations);
    ASSERT_EQ(b.cog, a.cog);
    // paper_terms agrees with evaluate on the paper's terms.
    const PaperTerms t = paper_terms(sc.order, sc.plan);
    ASSERT_DOUBLE_EQ(t.f, b.paper.f);
    ASSERT_DOUBLE_EQ(t.s_contact, b.paper.s_contact);
  }
}

TEST_F(MetricsProperties, ExactColumnsAreValid) {
  // Columns of equal footprints stacked exactly on a grid: no overlap, all supported fully,
  // all stable, nothing outside.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    Scene sc;
    sc.order.container.size = Vec3(0.32, 0.27, 0.36);
    for (int cx = 0; cx < 3; ++cx)
      for (int cy = 0; cy < 2; ++cy) {
        const double w = 0.1, d = 0.12;
        double z = 0.0, prev_w = w, prev_d = d;
        const int layers = 1 + static_cast<int>(u(rng) * 3);
        for (int l = 0; l < layers; ++l) {
          Item it;
          it.id = "c";
          it.id += std::to_string(sc.order.items.size());
          it.size = Vec3(prev_w * (l == 0 ? 1.0 : 0.6 + 0.4 * u(rng)),
                         prev_d * (l == 0 ? 1.0 : 0.6 + 0.4 * u(rng)), 0.03 + 0.07 * u(rng));
          prev_w = it.size.x();
          prev_d = it.size.y();
          it.mass = 0.1 + u(rng);
          sc.order.items.push_back(it);
          Placement p;
          p.packed = true;
          // Upper layers are smaller and centred on the layer below.
          p.position = Vec3(0.005 + w * (cx + 0.5) + 0.005 * cx, 0.01 + d * (cy + 0.5) + 0.01 * cy,
                            z + 0.5 * it.size.z());
          z += it.size.z();
          sc.plan.placements.push_back(p);
        }
      }
    const Metrics m = evaluate(sc.order, sc.plan);
    ASSERT_EQ(m.overlap_volume, 0.0);  // Rounding of the stacked centres is not overlap.
    ASSERT_EQ(m.paper.v_overlap, 0.0);
    ASSERT_EQ(m.outside_volume, 0.0);
    ASSERT_EQ(m.unstable_items, 0);
    ASSERT_TRUE(m.valid(sc.order, 1.0));
  }
}

}  // namespace
}  // namespace robopack::arrange
