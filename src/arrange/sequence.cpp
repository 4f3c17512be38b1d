#include "robopack/arrange/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robopack::arrange {

namespace {
bool footprints_overlap(const Aabb& a, const Aabb& b, double tolerance) {
  const Rect f = footprint_intersection(a, b);
  return f.max.x() - f.min.x() > tolerance && f.max.y() - f.min.y() > tolerance;
}
}  // namespace

std::vector<int> bottom_up_sequence(const Order& order, const Plan& plan) {
  constexpr double kTol = 1e-6;
  std::vector<int> items;
  for (int i = 0; i < static_cast<int>(plan.placements.size()); ++i)
    if (plan.placements[i].packed) items.push_back(i);
  const std::size_t m = items.size();
  std::vector<Aabb> box(m);
  for (std::size_t a = 0; a < m; ++a) box[a] = plan.box(order, items[a]);
  // pred[b] counts the items lower than b under its footprint not yet sequenced.
  std::vector<int> pred(m, 0);
  std::vector<std::vector<int>> succ(m);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      if (a == b || !footprints_overlap(box[a], box[b], kTol)) continue;
      const bool a_lower = box[a].min.z() < box[b].min.z() ||
                           (box[a].min.z() == box[b].min.z() && a < b);
      if (a_lower) {
        succ[a].push_back(static_cast<int>(b));
        ++pred[b];
      }
    }
  std::vector<int> seq;
  std::vector<char> done(m, 0);
  seq.reserve(m);
  for (std::size_t step = 0; step < m; ++step) {
    // Best ready item: not graspable from above first, then lowest bottom, then index.
    int pick = -1;
    for (int pass = 0; pass < 2 && pick < 0; ++pass)
      for (std::size_t a = 0; a < m; ++a) {
        if (done[a] || (pass == 0 && pred[a] > 0)) continue;
        if (pick < 0) {
          pick = static_cast<int>(a);
          continue;
        }
        const bool ga = order.items[items[a]].graspable_from_top;
        const bool gp = order.items[items[pick]].graspable_from_top;
        if (ga != gp) {
          if (!ga) pick = static_cast<int>(a);
          continue;
        }
        if (box[a].min.z() < box[pick].min.z()) pick = static_cast<int>(a);
      }
    done[pick] = 1;
    seq.push_back(items[pick]);
    for (int b : succ[pick]) --pred[b];
  }
  return seq;
}

bool insertable_from_above(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                           double tolerance) {
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const Aabb bi = plan.box(order, sequence[k]);
    for (std::size_t l = 0; l < k; ++l) {
      const Aabb bj = plan.box(order, sequence[l]);
      if (!footprints_overlap(bi, bj, tolerance)) continue;
      if (bj.max.z() > bi.min.z() + tolerance) return false;
    }
  }
  return true;
}

bool supporters_first(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                      double contact_tolerance, double tolerance) {
  std::vector<int> pos(plan.placements.size(), -1);
  for (std::size_t k = 0; k < sequence.size(); ++k) pos[sequence[k]] = static_cast<int>(k);
  for (int i = 0; i < static_cast<int>(plan.placements.size()); ++i) {
    if (!plan.placements[i].packed) continue;
    if (pos[i] < 0) return false;
    const Aabb bi = plan.box(order, i);
    for (int j = 0; j < static_cast<int>(plan.placements.size()); ++j) {
      if (j == i || !plan.placements[j].packed) continue;
      const Aabb bj = plan.box(order, j);
      if (std::abs(bj.max.z() - bi.min.z()) > contact_tolerance || !footprints_overlap(bi, bj, tolerance))
        continue;
      if (pos[j] < 0 || pos[j] > pos[i]) return false;
    }
  }
  return true;
}

}  // namespace robopack::arrange
