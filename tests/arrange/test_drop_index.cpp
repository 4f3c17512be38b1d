// Tests of the planner's drop index (arrange/drop_index.hpp): on random footprints and tops,
// its rest height and supporters equal a scan over every entry, and its order is highest first.
#include "robopack/arrange/drop_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace robopack::arrange {
namespace {

struct Box {
  double x0, y0, x1, y1, top;
};

bool overlaps(const Box& a, double x0, double y0, double x1, double y1, double eps) {
  return std::min(a.x1, x1) - std::max(a.x0, x0) > eps && std::min(a.y1, y1) - std::max(a.y0, y0) > eps;
}

TEST(DropIndex, EqualsAScanOverEveryEntry) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int supported_queries = 0;
  for (int round = 0; round < 200; ++round) {
    DropIndex index;
    std::vector<Box> boxes;
    const int n = 1 + round % 30;
    for (int i = 0; i < n; ++i) {
      // Tops on a coarse grid so that equal tops (and touching footprints) occur.
      const double x0 = 0.05 * std::floor(20 * u(rng)), y0 = 0.05 * std::floor(20 * u(rng));
      const Box b{x0, y0, x0 + 0.05 + 0.05 * std::floor(6 * u(rng)), y0 + 0.05 + 0.05 * std::floor(6 * u(rng)),
                  0.1 * (1 + std::floor(8 * u(rng)))};
      boxes.push_back(b);
      index.insert(b.x0, b.y0, b.x1, b.y1, b.top, 100 + i);
    }
    ASSERT_EQ(index.size(), boxes.size());
    for (std::size_t i = 0; i < index.size(); ++i) {
      const DropIndex::Entry& e = index[i];
      EXPECT_EQ(e.id, 100 + e.ordinal);
      EXPECT_EQ(e.top, boxes[static_cast<std::size_t>(e.ordinal)].top);
      if (i > 0) {
        EXPECT_GE(index[i - 1].top, e.top);
        if (index[i - 1].top == e.top) {
          EXPECT_LT(index[i - 1].ordinal, e.ordinal);  // Stable.
        }
      }
    }
    for (int q = 0; q < 50; ++q) {
      const double x0 = 0.05 * std::floor(20 * u(rng)) - 0.001 * std::floor(2 * u(rng));
      const double y0 = 0.05 * std::floor(20 * u(rng));
      const double x1 = x0 + 0.02 + 0.3 * u(rng), y1 = y0 + 0.02 + 0.3 * u(rng);
      const double eps = q % 2 ? 1e-12 : 1e-6;
      double z = 0;
      for (const Box& b : boxes)
        if (overlaps(b, x0, y0, x1, y1, eps)) z = std::max(z, b.top);
      const std::size_t first = index.first_overlap(x0, y0, x1, y1, eps);
      EXPECT_EQ(index.rest_height(x0, y0, x1, y1, eps), z);
      if (z == 0) {
        EXPECT_EQ(first, index.size());
        continue;
      }
      ASSERT_LT(first, index.size());
      EXPECT_EQ(index[first].top, z);
      // Supporters of a smaller footprint inside this one, tops within 0.15 below z.
      const double sx0 = x0 + 0.01, sx1 = x1 - 0.005;
      const double z_lo = z - 0.15;
      std::vector<int> scan, got;
      for (std::size_t i = 0; i < boxes.size(); ++i)
        if (boxes[i].top >= z_lo && overlaps(boxes[i], sx0, y0, sx1, y1, 1e-6)) scan.push_back(static_cast<int>(i));
      index.for_each_from(first, z_lo, sx0, y0, sx1, y1, 1e-6, [&](const DropIndex::Entry& e) {
        EXPECT_LE(e.top, z);
        got.push_back(e.ordinal);
      });
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, scan) << "round " << round << " query " << q;
      supported_queries += scan.empty() ? 0 : 1;
    }
  }
  EXPECT_GT(supported_queries, 1000);  // The supporter check was exercised.
}

}  // namespace
}  // namespace robopack::arrange
