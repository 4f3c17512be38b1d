#include "robopack/arrange/metrics.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace robopack::arrange {

namespace {

void check_plan(const Order& order, const Plan& plan) {
  if (plan.placements.size() != order.items.size())
    throw Error("plan.placements: has " + std::to_string(plan.placements.size()) +
                " entries, the order has " + std::to_string(order.items.size()) + " items");
}

/// The packed items' indices and boxes (boxes indexed by item index).
struct PackedBoxes {
  std::vector<int> packed;
  std::vector<Aabb> box;
};

PackedBoxes packed_boxes(const Order& order, const Plan& plan) {
  check_plan(order, plan);
  PackedBoxes pb;
  pb.box.resize(order.items.size());
  for (int i = 0; i < static_cast<int>(order.items.size()); ++i) {
    if (!plan.placements[i].packed) continue;
    if (static_cast<int>(plan.placements[i].orientation) >= kOrientationCount)
      throw Error("plan.placements[" + std::to_string(i) + "].orientation: invalid value " +
                  std::to_string(static_cast<int>(plan.placements[i].orientation)));
    pb.packed.push_back(i);
    pb.box[i] = plan.box(order, i);
  }
  return pb;
}

/// The paper's v_ij (its Eq. 2 along each axis, multiplied); an overlap length up to
/// `min_overlap` counts as touching (0).
double paper_overlap_volume(const Aabb& a, const Aabb& b, double min_overlap) {
  const Vec3 ca = a.centre(), cb = b.centre(), sa = a.size(), sb = b.size();
  double v = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double l = paper_overlap_length(ca[k], sa[k], cb[k], sb[k]);
    if (l <= min_overlap) return 0.0;
    v *= l;
  }
  return v;
}

/// The exact intersection volume, with the same treatment of touching.
double overlap_volume(const Aabb& a, const Aabb& b, double min_overlap) {
  double v = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double l = interval_overlap(a.min[k], a.max[k], b.min[k], b.max[k]);
    if (l <= min_overlap) return 0.0;
    v *= l;
  }
  return v;
}

/// Volume of `box` outside the container; protrusions up to `min_overlap` count as inside.
double outside_volume(const Aabb& box, const Vec3& container, double min_overlap) {
  if ((box.min.array() >= -min_overlap).all() &&
      (box.max.array() <= container.array() + min_overlap).all())
    return 0.0;
  return volume_outside(box, container);
}

/// The paper's ol_x·ol_y of two footprints.
double paper_footprint_overlap(const Aabb& a, const Aabb& b) {
  const Vec3 ca = a.centre(), cb = b.centre(), sa = a.size(), sb = b.size();
  return paper_overlap_length(ca.x(), sa.x(), cb.x(), sb.x()) *
         paper_overlap_length(ca.y(), sa.y(), cb.y(), sb.y());
}

/// Whether `upper` rests on `lower`: bottom within tolerance of the top, footprints
/// overlapping with each side longer than `min_overlap`.
bool rests_on(const Aabb& upper, const Aabb& lower, const MetricsOptions& o) {
  if (std::abs(upper.min.z() - lower.max.z()) > o.contact_tolerance) return false;
  for (int k = 0; k < 2; ++k)
    if (interval_overlap(upper.min[k], upper.max[k], lower.min[k], lower.max[k]) <= o.min_overlap)
      return false;
  return true;
}

/// Support of packed item `i`: supporters, the paper's s_i and, if `precise`, the union-based
/// support and the stability test. `patches` is scratch space.
ItemMetrics item_support(const PackedBoxes& pb, int i, const MetricsOptions& o, bool precise,
                         std::vector<Rect>& patches) {
  ItemMetrics m;
  m.item = i;
  const Aabb& b = pb.box[i];
  const Rect base = footprint(b);
  const double base_area = base.area();
  m.on_floor = std::abs(b.min.z()) <= o.contact_tolerance;
  double best = 0.0;  // Largest single-supporter ol_x·ol_y.
  patches.clear();
  for (int j : pb.packed) {
    if (j == i || !rests_on(b, pb.box[j], o)) continue;
    m.supporters.push_back(j);
    best = std::max(best, paper_footprint_overlap(b, pb.box[j]));
    if (precise) patches.push_back(footprint_intersection(b, pb.box[j]));
  }
  // The paper's s_i: floor, resting on items, or touching nothing below.
  if (m.on_floor)
    m.paper_unsupported_area = 0.0;
  else if (!m.supporters.empty())
    m.paper_unsupported_area = std::max(0.0, base_area - best);
  else
    m.paper_unsupported_area = base_area;
  if (!precise) return m;
  // robopack's: union of the patches (the whole base on the floor), COM inside their hull.
  if (m.on_floor) {
    patches.assign(1, base);
  }
  const double supported = m.on_floor ? base_area : std::min(base_area, union_area(patches));
  m.support_ratio = base_area > 0.0 ? supported / base_area : 0.0;
  m.unsupported_area = std::max(0.0, base_area - supported);
  m.stable =
      !patches.empty() && inside_convex_hull(patches, b.centre().head<2>(), o.stability_tolerance);
  return m;
}

/// Centre of gravity of the packed items (the floor centre if there are none).
Vec3 centre_of_gravity(const Order& order, const PackedBoxes& pb) {
  Vec3 sum = Vec3::Zero();
  double mass = 0.0;
  for (int i : pb.packed) {
    sum += order.items[i].mass * pb.box[i].centre();
    mass += order.items[i].mass;
  }
  return mass > 0.0 ? Vec3(sum / mass) : order.container.floor_centre();
}

void fill_objective(PaperTerms& t, const PaperConstants& k, bool contact_and_type) {
  t.f_overlap = 1.0 / (t.v_overlap + k.eps_overlap);
  t.f_cog = 1.0 / (t.d_cog + k.eps_cog);
  t.f_contact = 1.0 / (t.s_contact + k.eps_contact);
  t.f_type = 1.0 / (t.c + k.eps_type);
  t.f = k.w_overlap * t.f_overlap + k.w_cog * t.f_cog;
  if (contact_and_type) t.f += k.w_contact * t.f_contact + k.w_type * t.f_type;
}

}  // namespace

bool Metrics::valid(const Order& order, double min_support, double tol) const {
  if (overlap_volume > tol || outside_volume > tol) return false;
  for (const ItemMetrics& m : per_item)
    if (!m.stable || m.support_ratio < min_support - tol) return false;
  for (const rules::Violation& v : violations) {
    if (v.rule < 0 || v.rule >= static_cast<int>(order.rules.size()))
      throw Error("metrics.violations: rule index " + std::to_string(v.rule) +
                  " outside the order's " + std::to_string(order.rules.size()) + " rules");
    if (order.rules[v.rule].hard) return false;
  }
  return true;
}

PaperTerms paper_terms(const Order& order, const Plan& plan, const MetricsOptions& options,
                       bool contact_and_type) {
  const PackedBoxes pb = packed_boxes(order, plan);
  PaperTerms t;
  const std::size_t n = pb.packed.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      t.v_overlap +=
          paper_overlap_volume(pb.box[pb.packed[a]], pb.box[pb.packed[b]], options.min_overlap);
  t.d_cog = (centre_of_gravity(order, pb) - order.container.floor_centre()).norm();
  std::vector<Rect> scratch;
  for (int i : pb.packed)
    t.s_contact += item_support(pb, i, options, false, scratch).paper_unsupported_area;
  if (!order.rules.empty())
    t.c = rules::penalty_sum(order, rules::find_violations(order, plan, options.rule_options()));
  fill_objective(t, options.paper, contact_and_type);
  return t;
}

Metrics evaluate(const Order& order, const Plan& plan, const MetricsOptions& options) {
  const PackedBoxes pb = packed_boxes(order, plan);
  Metrics m;
  m.items_total = static_cast<int>(order.items.size());
  m.items_packed = static_cast<int>(pb.packed.size());

  // Volumes: pairwise overlap (exact and the paper's), outside, packed, fill height.
  double packed_volume = 0.0;
  const std::size_t n = pb.packed.size();
  for (std::size_t a = 0; a < n; ++a) {
    const Aabb& box = pb.box[pb.packed[a]];
    packed_volume += box.volume();
    m.outside_volume += outside_volume(box, order.container.size, options.min_overlap);
    m.fill_height = std::max(m.fill_height, box.max.z());
    for (std::size_t b = a + 1; b < n; ++b) {
      const Aabb& other = pb.box[pb.packed[b]];
      m.overlap_volume += overlap_volume(box, other, options.min_overlap);
      m.paper.v_overlap += paper_overlap_volume(box, other, options.min_overlap);
    }
  }
  const double container_volume = order.container.volume();
  m.utilization = container_volume > 0.0 ? packed_volume / container_volume : 0.0;

  // Support and stability per item.
  std::vector<Rect> scratch;
  m.per_item.reserve(n);
  for (int i : pb.packed) {
    ItemMetrics im = item_support(pb, i, options, true, scratch);
    m.unsupported_area += im.unsupported_area;
    m.paper.s_contact += im.paper_unsupported_area;
    m.min_support_ratio = std::min(m.min_support_ratio, im.support_ratio);
    m.unstable_items += im.stable ? 0 : 1;
    m.per_item.push_back(std::move(im));
  }
  m.paper_unsupported_area = m.paper.s_contact;

  // Centre of gravity.
  m.cog = centre_of_gravity(order, pb);
  const Vec3 c = order.container.floor_centre();
  m.cog_height = m.cog.z();
  m.cog_offset = (m.cog - c).head<2>().norm();
  m.paper.d_cog = (m.cog - c).norm();

  // Rules.
  m.violations = rules::find_violations(order, plan, options.rule_options());
  m.rule_violations = rules::violated_pairs(m.violations);
  m.paper.c = rules::penalty_sum(order, m.violations);

  fill_objective(m.paper, options.paper, true);
  return m;
}

Status status_of(const Metrics& m) {
  // 1e-9 m^3 = 1 mm^3: below it, overlaps are the numerics of touching faces.
  constexpr double kVolume = 1e-9;
  if (m.items_packed <= 0 || m.overlap_volume > kVolume || m.outside_volume > kVolume) return Status::failed;
  return m.items_packed >= m.items_total ? Status::ok : Status::partial;
}

}  // namespace robopack::arrange
