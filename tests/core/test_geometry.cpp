// Tests of the geometry helpers the metrics rely on: the paper's overlap length (Eq. 2),
// union area, convex-hull containment, volume outside the container.
#include "robopack/core/geometry.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace robopack {
namespace {

TEST(PaperOverlapLength, DisjointIsZero) {
  // d = 0.3 >= (0.2 + 0.1) / 2.
  EXPECT_DOUBLE_EQ(paper_overlap_length(0.0, 0.2, 0.3, 0.1), 0.0);
  // Touching exactly: d = (li + lj) / 2 (binary-exact values).
  EXPECT_EQ(paper_overlap_length(0.0, 0.5, 0.375, 0.25), 0.0);
  EXPECT_DOUBLE_EQ(paper_overlap_length(0.3, 0.1, 0.0, 0.2), 0.0);
}

TEST(PaperOverlapLength, ContainedIsShorterLength) {
  // d = 0.05 < |0.4 - 0.1| / 2 = 0.15: the short interval lies inside the long one.
  EXPECT_DOUBLE_EQ(paper_overlap_length(0.0, 0.4, 0.05, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(paper_overlap_length(0.05, 0.1, 0.0, 0.4), 0.1);
  // Equal intervals at the same centre.
  EXPECT_DOUBLE_EQ(paper_overlap_length(1.0, 0.3, 1.0, 0.3), 0.3);
}

TEST(PaperOverlapLength, PartialIsHalfSumMinusDistance) {
  // d = 0.12, (0.2 + 0.1) / 2 - 0.12 = 0.03.
  EXPECT_NEAR(paper_overlap_length(0.0, 0.2, 0.12, 0.1), 0.03, 1e-15);
  EXPECT_NEAR(paper_overlap_length(0.12, 0.1, 0.0, 0.2), 0.03, 1e-15);
  // At the boundary d = |li - lj| / 2 both formulas give min(li, lj).
  EXPECT_NEAR(paper_overlap_length(0.0, 0.2, 0.05, 0.1), 0.1, 1e-15);
}

TEST(PaperOverlapLength, EqualsIntervalOverlapOnRandomIntervals) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> c(-1.0, 1.0), l(0.01, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double ci = c(rng), li = l(rng), cj = c(rng), lj = l(rng);
    const double expected = interval_overlap(ci - li / 2, ci + li / 2, cj - lj / 2, cj + lj / 2);
    ASSERT_NEAR(paper_overlap_length(ci, li, cj, lj), expected, 1e-12);
    ASSERT_DOUBLE_EQ(paper_overlap_length(ci, li, cj, lj), paper_overlap_length(cj, lj, ci, li));
  }
}

TEST(IntersectionVolume, HandComputed) {
  const Aabb a = Aabb::from_centre({0.05, 0.05, 0.05}, {0.1, 0.1, 0.1});
  const Aabb b = Aabb::from_centre({0.08, 0.06, 0.05}, {0.1, 0.1, 0.1});
  EXPECT_NEAR(intersection_volume(a, b), 0.07 * 0.09 * 0.1, 1e-15);
  const Aabb far = Aabb::from_centre({0.5, 0.05, 0.05}, {0.1, 0.1, 0.1});
  EXPECT_EQ(intersection_volume(a, far), 0.0);
}

Rect rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y1}}; }

TEST(UnionArea, HandComputed) {
  EXPECT_EQ(union_area(std::vector<Rect>{}), 0.0);
  // One rectangle.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 2, 3)}), 6.0, 1e-12);
  // Two disjoint: 1 + 4.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 1, 1), rect(3, 3, 5, 5)}), 5.0, 1e-12);
  // Overlapping by a 1 x 1 square: 4 + 4 - 1.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 2, 2), rect(1, 1, 3, 3)}), 7.0, 1e-12);
  // Nested.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 4, 4), rect(1, 1, 2, 2)}), 16.0, 1e-12);
  // A cross: 3 x 1 and 1 x 3 sharing the centre square: 3 + 3 - 1.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 1, 3, 2), rect(1, 0, 2, 3)}), 5.0, 1e-12);
  // Empty rectangles are ignored.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 1, 1), rect(2, 2, 2, 5)}), 1.0, 1e-12);
  // Touching along an edge: 1 + 1.
  EXPECT_NEAR(union_area(std::vector<Rect>{rect(0, 0, 1, 1), rect(1, 0, 2, 1)}), 2.0, 1e-12);
}

TEST(UnionArea, PropertiesOnRandomRectangles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    std::vector<Rect> rs;
    const int n = 1 + static_cast<int>(u(rng) * 6);
    double sum = 0.0, largest = 0.0;
    Rect bound{{1e9, 1e9}, {-1e9, -1e9}};
    for (int r = 0; r < n; ++r) {
      const double x = u(rng), y = u(rng);
      rs.push_back(rect(x, y, x + 0.05 + 0.3 * u(rng), y + 0.05 + 0.3 * u(rng)));
      sum += rs.back().area();
      largest = std::max(largest, rs.back().area());
      bound.min = bound.min.cwiseMin(rs.back().min);
      bound.max = bound.max.cwiseMax(rs.back().max);
    }
    const double a = union_area(rs);
    ASSERT_LE(a, sum + 1e-12);
    ASSERT_GE(a, largest - 1e-12);
    ASSERT_LE(a, bound.area() + 1e-12);
    // Order does not matter; duplicating a rectangle changes nothing.
    std::vector<Rect> shuffled = rs;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    shuffled.push_back(rs.front());
    ASSERT_NEAR(union_area(shuffled), a, 1e-12);
    // Monte Carlo estimate agrees within sampling error.
    int hits = 0;
    const int samples = 2000;
    for (int s = 0; s < samples; ++s) {
      const Vec2 p(bound.min.x() + u(rng) * (bound.max.x() - bound.min.x()),
                   bound.min.y() + u(rng) * (bound.max.y() - bound.min.y()));
      for (const Rect& r : rs)
        if ((p.array() >= r.min.array()).all() && (p.array() <= r.max.array()).all()) {
          ++hits;
          break;
        }
    }
    ASSERT_NEAR(a, bound.area() * hits / samples, 0.05 * bound.area());
  }
}

TEST(InsideConvexHull, SingleRectangle) {
  const std::vector<Rect> r = {rect(0, 0, 1, 1)};
  EXPECT_TRUE(inside_convex_hull(r, {0.5, 0.5}));
  EXPECT_TRUE(inside_convex_hull(r, {1.0, 0.5}));  // On an edge.
  EXPECT_FALSE(inside_convex_hull(r, {1.1, 0.5}));
  EXPECT_TRUE(inside_convex_hull(r, {1.05, 0.5}, 0.1));  // Within tolerance.
  EXPECT_FALSE(inside_convex_hull(std::vector<Rect>{}, {0.5, 0.5}));
}

TEST(InsideConvexHull, HullBridgesTheGapBetweenTwoPatches) {
  const std::vector<Rect> r = {rect(0, 0, 1, 1), rect(2, 0, 3, 1)};
  EXPECT_TRUE(inside_convex_hull(r, {1.5, 0.5}));   // Between the patches.
  EXPECT_FALSE(inside_convex_hull(r, {1.5, 1.2}));  // Above the hull.
  // Diagonal pair: the hull is a hexagon; (2, 0) is outside it, (1.5, 1.5) inside.
  const std::vector<Rect> d = {rect(0, 0, 1, 1), rect(2, 2, 3, 3)};
  EXPECT_TRUE(inside_convex_hull(d, {1.5, 1.5}));
  EXPECT_FALSE(inside_convex_hull(d, {2.5, 0.5}));
}

TEST(InsideConvexHull, DegenerateHull) {
  // A zero-width patch (a segment from (1, 0) to (1, 2)).
  const std::vector<Rect> seg = {rect(1, 0, 1, 2)};
  EXPECT_TRUE(inside_convex_hull(seg, {1.0, 1.0}));
  EXPECT_FALSE(inside_convex_hull(seg, {1.1, 1.0}));
  EXPECT_FALSE(inside_convex_hull(seg, {1.0, 2.5}));
}

TEST(VolumeOutside, HandComputed) {
  const Vec3 c(0.3, 0.2, 0.2);
  EXPECT_EQ(volume_outside(Aabb::from_centre({0.1, 0.1, 0.1}, {0.1, 0.1, 0.1}), c), 0.0);
  // Half of a 0.1 cube sticks out through the wall x = 0.3.
  EXPECT_NEAR(volume_outside(Aabb::from_centre({0.3, 0.1, 0.1}, {0.1, 0.1, 0.1}), c), 0.0005,
              1e-15);
  // Entirely outside (above the open top).
  EXPECT_NEAR(volume_outside(Aabb::from_centre({0.1, 0.1, 0.5}, {0.1, 0.1, 0.1}), c), 0.001, 1e-15);
}

}  // namespace
}  // namespace robopack
