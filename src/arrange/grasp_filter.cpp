#include "robopack/arrange/grasp_filter.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <sstream>

namespace robopack::arrange {

void CupOptions::validate() const {
  if (!(diameter > 0) || !std::isfinite(diameter))
    throw Error("cup.diameter: must be > 0, got " + std::to_string(diameter));
  if (!(margin >= 0) || !std::isfinite(margin)) throw Error("cup.margin: must be >= 0, got " + std::to_string(margin));
  if (!(holding_force >= 0) || !std::isfinite(holding_force))
    throw Error("cup.holding_force: must be >= 0, got " + std::to_string(holding_force));
  if (!(friction > 0) || !std::isfinite(friction)) throw Error("cup.friction: must be > 0, got " + std::to_string(friction));
  if (!(max_load > 0 && max_load <= 1)) throw Error("cup.max_load: must be in (0, 1], got " + std::to_string(max_load));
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

constexpr double kGravity = 9.81;

// The load of `item`'s weight on the horizontal cup on a vertical face with the item `depth`
// deep behind it, as a share of the holding force (CupOptions::holding_force).
double side_load(const Item& item, double depth, const CupOptions& cup) {
  const double w = item.mass * kGravity;
  return std::max(2.0 * (0.5 * depth) * w / (0.5 * cup.diameter), w / cup.friction) / cup.holding_force;
}

// Whether `item` in orientation `o` (not graspable from above) has a vertical face the cup fits
// on (`fits`) and one that also holds its weight (returned; the weight is not checked without a
// holding force). `lightest` gets the smallest load of the faces it fits on.
bool side_face_holds(const Item& item, Orientation o, const CupOptions& cup, bool& fits, double& lightest) {
  const Vec3 s = oriented_size(item.size, o);
  const double need = cup.min_face() - kEps;
  fits = false;
  bool holds = false;
  for (const auto& [width, depth] : {std::pair{s.y(), s.x()}, std::pair{s.x(), s.y()}}) {  // x faces, y faces
    if (std::min(width, s.z()) < need) continue;
    fits = true;
    const double load = cup.holding_force > 0 ? side_load(item, depth, cup) : 0.0;
    lightest = std::min(lightest, load);
    holds = holds || load <= cup.max_load;
  }
  return holds;
}

// Whether the cup, vertical on the top face, holds the item's weight: m g <= max_load x F_hold
// (not checked without a holding force).
bool top_holds(const Item& item, const CupOptions& cup) {
  return !(cup.holding_force > 0) || item.mass * kGravity <= cup.max_load * cup.holding_force;
}

std::string mm(double metres) {
  std::ostringstream o;
  o << std::round(metres * 1e4) / 10.0;  // 0.1 mm
  return o.str();
}

// "0.91 x the cup's holding force (a held motion may load it up to 0.85 x)".
std::string load_text(double share, double max_load) {
  std::ostringstream load;
  load.setf(std::ios::fixed);
  load.precision(2);
  load << share << " x the cup's holding force (a held motion may load it up to " << max_load << " x)";
  return load.str();
}

}  // namespace

OrientationSet cup_orientations(const Item& item, const CupOptions& cup) {
  OrientationSet out = OrientationSet::none();
  const double need = cup.min_face() - kEps;
  for (Orientation o : kAllOrientations) {
    if (!item.orientations.contains(o)) continue;
    if (!item.graspable_from_top) {
      bool fits = false;
      double lightest = std::numeric_limits<double>::infinity();
      if (side_face_holds(item, o, cup, fits, lightest)) out.insert(o);
      continue;
    }
    double shorter = 0, longer = 0;
    grasp_face(item, o, shorter, longer);
    if (shorter >= need && top_holds(item, cup)) out.insert(o);
  }
  return out;
}

CupFilter filter_for_cup(const Order& order, const CupOptions& cup) {
  cup.validate();
  CupFilter f;
  f.order = order;
  f.reasons.assign(order.items.size(), std::string());
  f.cups = {cup};
  for (std::size_t i = 0; i < order.items.size(); ++i) {
    Item& it = f.order.items[i];
    const OrientationSet kept = cup_orientations(it, cup);
    if (kept == it.orientations) continue;
    ++f.restricted;
    if (kept.empty()) {
      ++f.excluded;
      // The allowed orientation whose grasp face comes closest, for the reason.
      double best_short = -1, best_long = 0;
      bool any_fits = false;
      double lightest = std::numeric_limits<double>::infinity();
      for (Orientation o : kAllOrientations) {
        if (!it.orientations.contains(o)) continue;
        double shorter = 0, longer = 0;
        grasp_face(it, o, shorter, longer);
        if (shorter > best_short) best_short = shorter, best_long = longer;
        if (!it.graspable_from_top) {
          bool fits = false;
          side_face_holds(it, o, cup, fits, lightest);
          any_fits = any_fits || fits;
        }
      }
      if (it.graspable_from_top && best_short >= cup.min_face() - kEps) {  // fits, too heavy
        f.reasons[i] = "the " + mm(cup.diameter) + " mm suction cup cannot hold its weight from above: " +
                       load_text(it.mass * kGravity / cup.holding_force, cup.max_load);
        it.orientations = kept;
        continue;
      }
      if (any_fits) {  // faces the lip fits on, none that holds the weight
        f.reasons[i] = "not graspable from above, and the " + mm(cup.diameter) +
                       " mm suction cup cannot hold its weight on a vertical face of any allowed orientation: "
                       "hanging from the horizontal cup, the lightest load is " + load_text(lightest, cup.max_load);
        it.orientations = kept;
        continue;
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

CupFilter filter_for_cups(const Order& order, std::vector<CupOptions> cups) {
  if (cups.empty()) throw Error("cups: the list is empty (no cup filter: do not filter)");
  for (const CupOptions& c : cups) c.validate();
  std::stable_sort(cups.begin(), cups.end(), [](const CupOptions& a, const CupOptions& b) { return a.diameter < b.diameter; });
  if (cups.size() == 1) return filter_for_cup(order, cups.front());
  // Each cup on its own, then per item the union of the orientations they leave.
  std::vector<CupFilter> each;
  for (const CupOptions& c : cups) each.push_back(filter_for_cup(order, c));
  CupFilter f;
  f.order = order;
  f.reasons.assign(order.items.size(), std::string());
  std::string list;
  for (std::size_t k = 0; k < cups.size(); ++k)
    list += (k == 0 ? "" : k + 1 == cups.size() ? " and " : ", ") + mm(cups[k].diameter);
  for (std::size_t i = 0; i < order.items.size(); ++i) {
    OrientationSet kept = OrientationSet::none();
    for (const CupFilter& e : each) kept.bits = static_cast<std::uint8_t>(kept.bits | e.order.items[i].orientations.bits);
    Item& it = f.order.items[i];
    if (kept == it.orientations) continue;
    ++f.restricted;
    it.orientations = kept;
    if (!kept.empty()) continue;
    ++f.excluded;
    // The smallest cup needs the smallest face, the largest holds the most weight.
    const std::string& small = each.front().reasons[i];
    const std::string& large = each.back().reasons[i];
    f.reasons[i] = "none of the cell's cups (" + list + " mm) can hold it: " + small +
                   (large.find("weight") != std::string::npos && large != small ? "; and " + large : "");
  }
  f.cups = std::move(cups);
  return f;
}

double cup_for(const Item& item, Orientation o, const std::vector<CupOptions>& cups) {
  // Top grasps: the largest that fits; side grasps: the smallest that holds (its column is
  // the narrowest).
  const bool top = item.graspable_from_top;
  double best = 0;
  for (const CupOptions& c : cups)
    if ((best == 0 || (top ? c.diameter > best : c.diameter < best)) && cup_orientations(item, c).contains(o))
      best = c.diameter;
  return best;
}

void assign_cups(const Order& order, const std::vector<CupOptions>& cups, Plan& plan) {
  if (cups.empty()) return;
  const std::size_t n = std::min(plan.placements.size(), order.items.size());
  for (std::size_t i = 0; i < n; ++i) {
    Placement& p = plan.placements[i];
    if (p.packed) p.cup = cup_for(order.items[i], p.orientation, cups);
  }
}

void apply_cup_filter(const CupFilter& filter, const Order& order, Plan& plan) {
  const std::size_t n = std::min(plan.placements.size(), filter.reasons.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!filter.reasons[i].empty() && !plan.placements[i].packed) plan.placements[i].reason = filter.reasons[i];
  assign_cups(order, filter.cups, plan);
}

}  // namespace robopack::arrange
