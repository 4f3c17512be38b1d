#include "robopack/arrange/sequence.hpp"

#include <algorithm>
#include <numeric>

namespace robopack::arrange {

std::vector<int> bottom_up_sequence(const Order& order, const Plan& plan) {
  std::vector<int> seq;
  for (int i = 0; i < static_cast<int>(plan.placements.size()); ++i)
    if (plan.placements[i].packed) seq.push_back(i);
  // For disjoint boxes whose footprints overlap, the lower one has the lower bottom face,
  // so sorting by bottom height puts every supporter before what it supports.
  std::stable_sort(seq.begin(), seq.end(), [&](int a, int b) {
    const double za = plan.box(order, a).min.z(), zb = plan.box(order, b).min.z();
    if (za != zb) return za < zb;
    return a < b;
  });
  return seq;
}

bool insertable_from_above(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                           double tolerance) {
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const Aabb bi = plan.box(order, sequence[k]);
    for (std::size_t l = 0; l < k; ++l) {
      const Aabb bj = plan.box(order, sequence[l]);
      const Rect f = footprint_intersection(bi, bj);
      if (f.max.x() - f.min.x() <= tolerance || f.max.y() - f.min.y() <= tolerance) continue;
      if (bj.max.z() > bi.min.z() + tolerance) return false;
    }
  }
  return true;
}

}  // namespace robopack::arrange
