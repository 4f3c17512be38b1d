#include "robopack/arrange/grasp_filter.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace robopack::arrange {

void CupOptions::validate() const {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("cup.diameter: must be > 0, got " + std::to_string(diameter));
  if (!(margin >= 0) || !std::isfinite(margin)) throw Error("cup.margin: must be >= 0, got " + std::to_string(margin));
}

namespace {

constexpr double kEps = 1e-9;

// The grasp face of `item` in orientation `o` that best holds a lip, as (shorter, longer) side
// [m]: the top face for an item graspable from above, else the vertical face whose shorter side
// is the longest.
void grasp_face(const Item& item, Orientation o, double& shorter, double& longer) {
  const Vec3 s = oriented_size(item.size, o);
  if (item.graspable_from_top) {
    shorter = std::min(s.x(), s.y());
    longer = std::max(s.x(), s.y());
    return;
  }
  const double a = std::min(s.x(), s.z()), b = std::min(s.y(), s.z());
  if (a >= b) {
    shorter = a;
    longer = std::max(s.x(), s.z());
  } else {
    shorter = b;
    longer = std::max(s.y(), s.z());
  }
}

std::string mm(double metres) {
  std::ostringstream o;
  o << std::round(metres * 1e4) / 10.0;  // 0.1 mm
  return o.str();
}

}  // namespace

OrientationSet cup_orientations(const Item& item, const CupOptions& cup) {
  OrientationSet out = OrientationSet::none();
  const double need = cup.min_face() - kEps;
  for (Orientation o : kAllOrientations) {
    if (!item.orientations.contains(o)) continue;
    double shorter = 0, longer = 0;
    grasp_face(item, o, shorter, longer);
    if (shorter >= need) out.insert(o);
  }
  return out;
}

CupFilter filter_for_cup(const Order& order, const CupOptions& cup) {
  cup.validate();
  CupFilter f;
  f.order = order;
  f.reasons.assign(order.items.size(), std::string());
  for (std::size_t i = 0; i < order.items.size(); ++i) {
    Item& it = f.order.items[i];
    const OrientationSet kept = cup_orientations(it, cup);
    if (kept == it.orientations) continue;
    ++f.restricted;
    if (kept.empty()) {
      ++f.excluded;
      // The allowed orientation whose grasp face comes closest, for the reason.
      double best_short = -1, best_long = 0;
      for (Orientation o : kAllOrientations) {
        if (!it.orientations.contains(o)) continue;
        double shorter = 0, longer = 0;
        grasp_face(it, o, shorter, longer);
        if (shorter > best_short) best_short = shorter, best_long = longer;
      }
      const std::string cup_text = "the " + mm(cup.diameter) + " mm suction cup needs a face of at least " +
                                   mm(cup.min_face()) + " mm on each side (" + mm(cup.margin) +
                                   " mm margin around the lip)";
      f.reasons[i] = it.graspable_from_top
                         ? "no allowed orientation leaves a top face the suction cup can hold: " + cup_text +
                               "; the widest allowed top face is " + mm(best_short) + " x " + mm(best_long) + " mm"
                         : "not graspable from above, and no allowed orientation leaves a vertical face the suction "
                           "cup can hold: " + cup_text + "; the widest allowed vertical face is " + mm(best_short) +
                               " x " + mm(best_long) + " mm";
    }
    it.orientations = kept;
  }
  return f;
}

void explain_cup_exclusions(const CupFilter& filter, Plan& plan) {
  const std::size_t n = std::min(plan.placements.size(), filter.reasons.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!filter.reasons[i].empty() && !plan.placements[i].packed) plan.placements[i].reason = filter.reasons[i];
  }
}

}  // namespace robopack::arrange
