#pragma once
// Shared by the planner tests: a reproducible budget and the invariants every robopack plan
// holds by construction.
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/rules/engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace robopack::arrange {

/// A small, reproducible budget: iterations only, no wall clock.
inline PlannerOptions quick(std::uint64_t seed, int population = 8, int generations = 3, int moves = 20) {
  PlannerOptions o;
  o.max_local_moves = moves;
  o.polish_moves = moves;
  o.seed = seed;
  o.time_limit_s = 0;
  o.population = population;
  o.max_generations = generations;
  return o;
}

/// The CLI's planner settings (robopack plan) as they were until 21 Dec 2026, with 1 mm of
/// clearance (the CLI's default is 2 mm since), on an iteration budget only.
inline PlannerOptions cli_like(std::uint64_t seed) {
  PlannerOptions o;
  o.seed = seed;
  o.time_limit_s = 0;
  o.clearance = 0.001;
  o.tip_acceleration = 3.0;
  o.side_grasp_access = true;
  return o;
}

/// A 5 cm thin, 30 cm tall item that must stand (half base over COM height 0.17, below
/// 3 m/s² / g = 0.31) and a 20 cm cube, in a box `width` wide along x (30 x 35 cm otherwise).
inline Order thin_and_cube(double width) {
  Order o;
  o.container.size = Vec3(width, 0.3, 0.35);
  Item thin;
  thin.id = "thin";
  thin.size = Vec3(0.05, 0.2, 0.3);
  thin.mass = 1.0;
  thin.orientations = OrientationSet::none();
  thin.orientations.insert(Orientation::WDH);
  Item cube;
  cube.id = "cube";
  cube.size = Vec3(0.2, 0.2, 0.2);
  cube.mass = 1.0;
  o.items = {thin, cube};
  return o;
}

/// Whether a wall or another packed item's face within `hold` [m] holds side `low` (the -ax
/// face if true, else the +ax face; ax 0: x, 1: y) of packed item `i` of `plan`: the face
/// overlaps the side by more than 1 cm and reaches the item's centre-of-mass height.
/// Computed independently of the planner (footprints as the support extent, no chains).
inline bool side_held(const Order& order, const Plan& plan, std::size_t i, int ax, bool low, double hold) {
  const Aabb b = plan.box(order, static_cast<int>(i));
  const double com_z = b.min.z() + 0.5 * b.size().z();
  const int ot = 1 - ax;
  if (low ? b.min[ax] <= hold : order.container.size[ax] - b.max[ax] <= hold) return true;
  for (std::size_t j = 0; j < plan.placements.size(); ++j) {
    if (j == i || !plan.placements[j].packed) continue;
    const Aabb c = plan.box(order, static_cast<int>(j));
    const double gap = low ? b.min[ax] - c.max[ax] : c.min[ax] - b.max[ax];
    const double along = std::min(b.max[ot], c.max[ot]) - std::max(b.min[ot], c.min[ot]);
    if (gap >= -1e-9 && gap <= hold && along > 0.01 && c.max.z() >= com_z && c.min.z() <= com_z) return true;
  }
  return false;
}

/// Sides (±x, ±y) of the packed items of `plan` that could tip at `a` [m/s^2] with margin
/// 1.3 (half the footprint width over the centre-of-mass height below 1.3 a / g) and that
/// nothing holds (side_held() with `hold` [m]). With `push` (per axis +1 / -1; 0: neither
/// side) only the side each push throws items to counts (the +ax side for a positive push).
/// Computed independently of the planner (footprints as the support extent, no chains).
inline int free_tipping_sides(const Order& order, const Plan& plan, double a, double hold,
                              const std::optional<Vec2>& push = std::nullopt) {
  const double limit = 1.3 * a / 9.81;
  int count = 0;
  for (std::size_t i = 0; i < plan.placements.size(); ++i) {
    if (!plan.placements[i].packed) continue;
    const Vec3 s = plan.box(order, static_cast<int>(i)).size();
    for (int side = 0; side < 4; ++side) {
      const int ax = side / 2;
      const bool low = side % 2 == 0;
      if (push && ((*push)[ax] == 0 || low != ((*push)[ax] < 0))) continue;
      if (0.5 * s[ax] / (0.5 * s.z()) >= limit) continue;
      count += side_held(order, plan, i, ax, low, hold) ? 0 : 1;
    }
  }
  return count;
}

/// Sides (±x, ±y) of the packed items of `plan` carrying a load whose *column* could tip at
/// `a` [m/s^2] with margin 1.3 and that nothing holds (side_held() with `hold` [m]). The
/// column is the item with what rests on it, and on that, each item's mass shared among its
/// supports by contact area, over the item's support (the extent of its contact patches, or
/// its footprint on the floor). Computed independently of the planner.
inline int free_column_sides(const Order& order, const Plan& plan, double a, double hold) {
  const double limit = 1.3 * a / 9.81;
  const std::size_t n = plan.placements.size();
  std::vector<Aabb> box(n);
  std::vector<std::size_t> packed;
  for (std::size_t i = 0; i < n; ++i)
    if (plan.placements[i].packed) {
      box[i] = plan.box(order, static_cast<int>(i));
      packed.push_back(i);
    }
  // area[i][j]: item i rests on j over this area.
  std::vector<std::vector<double>> area(n, std::vector<double>(n, 0.0));
  for (std::size_t i : packed)
    for (std::size_t j : packed) {
      if (i == j || std::abs(box[j].max.z() - box[i].min.z()) > 1e-6) continue;
      const Rect r = footprint_intersection(box[i], box[j]);
      if ((r.max - r.min).minCoeff() > 1e-9) area[i][j] = r.area();
    }
  // share[i][j]: the part of item i's weight that bears on item j (through any chain).
  std::vector<std::vector<double>> share(n, std::vector<double>(n, 0.0));
  std::vector<std::size_t> bottom_up = packed;
  std::sort(bottom_up.begin(), bottom_up.end(),
            [&](std::size_t x, std::size_t y) { return box[x].min.z() < box[y].min.z(); });
  for (std::size_t i : bottom_up) {  // i's supports are done before i
    share[i][i] = 1.0;
    double total = 0;
    for (std::size_t j : packed) total += area[i][j];
    if (total <= 0) continue;
    for (std::size_t j : packed) {
      const double f = area[i][j] / total;
      if (f <= 0) continue;
      for (std::size_t k : packed) share[i][k] += f * share[j][k];
    }
  }
  int count = 0;
  for (std::size_t j : packed) {
    const Aabb& b = box[j];
    double m = 0;
    Vec3 moment = Vec3::Zero();
    bool loaded = false;
    for (std::size_t i : packed) {
      const double f = share[i][j];
      if (f <= 0) continue;
      loaded = loaded || i != j;
      m += f * order.items[i].mass;
      moment += f * order.items[i].mass * box[i].centre();
    }
    if (!loaded) continue;
    const Vec3 g = moment / m;
    Vec2 lo = b.min.head<2>(), hi = b.max.head<2>();
    if (b.min.z() > 1e-6) {
      lo = Vec2::Constant(1e9);
      hi = Vec2::Constant(-1e9);
      for (std::size_t k : packed) {
        if (area[j][k] <= 0) continue;
        const Rect r = footprint_intersection(b, box[k]);
        lo = lo.cwiseMin(r.min);
        hi = hi.cwiseMax(r.max);
      }
    }
    const double hc = g.z() - b.min.z();
    for (int side = 0; side < 4; ++side) {
      const int ax = side / 2;
      const bool low = side % 2 == 0;
      const double arm = low ? g[ax] - lo[ax] : hi[ax] - g[ax];
      if (arm / hc >= limit) continue;
      count += side_held(order, plan, j, ax, low, hold) ? 0 : 1;
    }
  }
  return count;
}

/// Every invariant a robopack plan must hold by construction.
inline void expect_valid(const Order& order, const Plan& plan, double min_support, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(plan.placements.size(), order.items.size());
  const Metrics m = evaluate(order, plan);
  EXPECT_LE(m.overlap_volume, 1e-12);
  EXPECT_LE(m.outside_volume, 1e-12);
  EXPECT_EQ(m.unstable_items, 0);
  EXPECT_GE(m.min_support_ratio, min_support - 1e-9);
  EXPECT_TRUE(m.valid(order, min_support));
  for (const rules::Violation& v : rules::find_violations(order, plan))
    EXPECT_FALSE(order.rules[v.rule].hard) << "hard rule " << order.rules[v.rule].id << " broken";
  EXPECT_EQ(static_cast<int>(plan.sequence.size()), plan.packed_count());
  EXPECT_TRUE(insertable_from_above(order, plan, plan.sequence));
  EXPECT_TRUE(supporters_first(order, plan, plan.sequence));
  for (std::size_t i = 0; i < plan.placements.size(); ++i) {
    const Placement& p = plan.placements[i];
    EXPECT_TRUE(order.items[i].orientations.contains(p.orientation));
    if (p.packed) {
      EXPECT_TRUE(p.reason.empty());
    } else {
      EXPECT_FALSE(p.reason.empty()) << "item " << i << " unpacked without a reason";
    }
  }
}

}  // namespace robopack::arrange
