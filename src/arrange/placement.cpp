// robopack's arrangement planner, its decoding: a chromosome's items placed one by one by drop
// placement at height-field corner points under a deepest-bottom-left scoring rule, with the
// rules, the support and the tipping checks, and the arrangement's cost (planner_internal.hpp).
#include "planner_internal.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace robopack::arrange::detail {

namespace {

bool footprints_overlap(const Aabb& a, const Aabb& b, double min_len) {
  return std::min(a.max.x(), b.max.x()) - std::max(a.min.x(), b.min.x()) > min_len &&
         std::min(a.max.y(), b.max.y()) - std::max(a.min.y(), b.min.y()) > min_len;
}

}  // namespace

bool grown_intersect(const Aabb& a, const Aabb& b, double margin) {
  for (int k = 0; k < 3; ++k)
    if (interval_overlap(a.min[k] - margin, a.max[k] + margin, b.min[k] - margin, b.max[k] + margin) <=
        kMinOverlap)
      return false;
  return true;
}

void sort_unique(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  std::size_t w = 0;
  for (std::size_t r = 0; r < v.size(); ++r)
    if (w == 0 || v[r] - v[w - 1] > kGeomEps) v[w++] = v[r];
  v.resize(w);
}

namespace {

/// Rule check of candidate box `b` for item `k` against the placed items. Fills st.cand_below
/// (the items below b, through stacks) and st.cand_viol (new (rule, subject) pairs). Returns
/// the index of a hard rule broken, or -1; `new_penalty` gets the added soft penalty.
int check_rules(const Problem& p, State& st, int k, const Aabb& b, double& new_penalty) {
  const Order& order = *p.order;
  // Count as touching whatever the rule engine might count (a gap up to just above the
  // tolerance), so that no rule break escapes the check.
  const double tol = 1.001 * p.opt->contact_tolerance + 1e-12;
  const int n = p.n;
  new_penalty = 0;
  st.cand_viol.clear();
  // Items below b: those under its footprint (all lower, as b was dropped), and what lies
  // below them.
  std::fill(st.cand_below.begin(), st.cand_below.end(), std::uint64_t{0});
  const std::size_t words = static_cast<std::size_t>(st.words);
  for (int j : st.placed) {
    if (!footprints_overlap(st.box[j], b, kMinOverlap)) continue;
    st.cand_below[static_cast<std::size_t>(j) >> 6] |= std::uint64_t{1} << (j & 63);
    const std::uint64_t* bj = &st.below[static_cast<std::size_t>(j) * words];
    for (std::size_t w = 0; w < words; ++w) st.cand_below[w] |= bj[w];
  }
  if (p.nrules == 0) return -1;
  auto add = [&](int r, int subject) -> bool {
    if (st.violated[static_cast<std::size_t>(r) * n + subject]) return false;
    for (const auto& v : st.cand_viol)
      if (v.first == r && v.second == subject) return false;
    st.cand_viol.emplace_back(r, subject);
    return true;
  };
  for (int r = 0; r < p.nrules; ++r) {
    if (!p.rule_active[r]) continue;
    const Rule& rule = order.rules[r];
    const std::uint8_t* sj = &p.subj[static_cast<std::size_t>(r) * n];
    const std::uint8_t* oj = &p.obj[static_cast<std::size_t>(r) * n];
    if (!sj[k] && !oj[k]) continue;
    for (int j : st.placed) {
      const Aabb& a = st.box[j];
      bool k_breaks = false, j_breaks = false;  // (r, k) or (r, j) violated.
      switch (rule.relation) {
        case Relation::Around:
          if (((sj[k] && oj[j]) || (sj[j] && oj[k])) && grown_intersect(a, b, rule.margin)) {
            k_breaks = sj[k] && oj[j];
            j_breaks = sj[j] && oj[k];
          }
          break;
        case Relation::OnTopOf: {  // Other rests directly on the subject.
          const bool ov = footprints_overlap(a, b, kMinOverlap);
          if (ov && sj[j] && oj[k] && std::abs(b.min.z() - a.max.z()) <= tol) j_breaks = true;
          if (ov && sj[k] && oj[j] && std::abs(a.min.z() - b.max.z()) <= tol) k_breaks = true;
          break;
        }
        case Relation::Under: {  // The subject rests directly on the other.
          const bool ov = footprints_overlap(a, b, kMinOverlap);
          if (ov && sj[k] && oj[j] && std::abs(b.min.z() - a.max.z()) <= tol) k_breaks = true;
          if (ov && sj[j] && oj[k] && std::abs(a.min.z() - b.max.z()) <= tol) j_breaks = true;
          break;
        }
        case Relation::Above:  // b is above everything in cand_below.
          if (sj[j] && oj[k] && st.is_below(j)) j_breaks = true;
          break;
        case Relation::Below:
          if (sj[k] && oj[j] && st.is_below(j)) k_breaks = true;
          break;
      }
      if (k_breaks) {
        if (rule.hard) return r;
        if (add(r, k)) new_penalty += rule.penalty;
      }
      if (j_breaks) {
        if (rule.hard) return r;
        if (add(r, j)) new_penalty += rule.penalty;
      }
    }
  }
  return -1;
}

/// Candidate footprint corners for a footprint of size (w, d).
void candidates(const Problem& p, State& st, double w, double d) {
  // With a clearance c the walls are c further in and a neighbour's face c further out.
  const double W = p.box.x(), D = p.box.y(), c = p.gap;
  st.xs.clear();
  st.ys.clear();
  st.xs.push_back(c);
  st.ys.push_back(c);
  st.xs.push_back(W - w - c);
  st.ys.push_back(D - d - c);
  st.xs.push_back(0.5 * (W - w));
  st.ys.push_back(0.5 * (D - d));
  for (int j : st.placed) {
    const Aabb& a = st.box[j];
    st.xs.push_back(a.max.x() + c);
    st.xs.push_back(a.min.x() - w - c);
    st.ys.push_back(a.max.y() + c);
    st.ys.push_back(a.min.y() - d - c);
    if (c > 0) {  // On top of it, flush with its sides.
      st.xs.push_back(a.min.x());
      st.ys.push_back(a.min.y());
    }
  }
  auto clip = [c](std::vector<double>& v, double hi) {
    std::size_t k = 0;
    for (double x : v)
      if (x >= c - kGeomEps && x <= hi + kGeomEps) v[k++] = std::clamp(x, c, std::max(c, hi));
    v.resize(k);
    sort_unique(v);
  };
  clip(st.xs, W - w - c);
  clip(st.ys, D - d - c);
}

// --- Tipping under transport -------------------------------------------------------------
// The container is accelerated horizontally (PlannerOptions::tip_acceleration, along x and y
// both ways). A free box tips over its support edge on the side the inertial force points to
// if (distance from its centre of mass to that edge) / (COM height above its base) < a / g.
// Side s in 0..3: -x, +x, -y, +y.

/// Per side, the ratio (COM to the support edge on that side) / (COM height) of an item at
/// box `b` whose support extent (bounding box of its contact patches, or its footprint on the
/// floor) is `sup`.
std::array<double, 4> tip_ratios(const Aabb& b, const Rect& sup) {
  const double hc = 0.5 * (b.max.z() - b.min.z());
  const double cx = 0.5 * (b.min.x() + b.max.x()), cy = 0.5 * (b.min.y() + b.max.y());
  return {(cx - sup.min.x()) / hc, (sup.max.x() - cx) / hc, (cy - sup.min.y()) / hc, (sup.max.y() - cy) / hc};
}

/// Whether `j` holds `b` on side s: its face on that side within hold_gap, overlapping the
/// side by a quarter of its length (at most 2 cm needed), and reaching from below the top
/// quarter of `b` to at least its COM height.
bool holds(const Problem& p, const Aabb& b, const Aabb& j, int s) {
  const int ax = s / 2;  // 0: x, 1: y.
  const int ot = 1 - ax;
  const double gap = (s % 2 == 0) ? b.min[ax] - j.max[ax] : j.min[ax] - b.max[ax];
  if (gap < -1e-9 || gap > p.hold_gap) return false;
  const double side = b.max[ot] - b.min[ot];
  if (std::min(b.max[ot], j.max[ot]) - std::max(b.min[ot], j.min[ot]) < std::min(0.02, 0.25 * side)) return false;
  const double h = b.max.z() - b.min.z();
  return j.max.z() >= b.min.z() + 0.5 * h - 1e-9 && j.min.z() <= b.min.z() + 0.75 * h;
}

/// Whether a container wall holds `b`, moved by `shift` in x/y, on side s.
bool wall_holds(const Problem& p, const Aabb& b, int s, const Vec2& shift = Vec2::Zero()) {
  const int ax = s / 2;
  return ((s % 2 == 0) ? b.min[ax] + shift[ax] : p.box[ax] - b.max[ax] - shift[ax]) <= p.hold_gap;
}

}  // namespace

/// Tipping risk of the arrangement in st: for every packed item and side where it could tip
/// (ratio below p.tip_ratio) and that no wall or neighbour holds which is itself safe on that
/// side (a chain of leaning items ends at a wall or a stable item), 1 + the ratio's shortfall;
/// with the packing moved by `shift` (the centring) as far as the walls are concerned.
/// An item's ratio on a side is the lower of its own and its *column's*: the item with the
/// load it carries (what rests on it, and on that, each share by its contact area) tips as
/// one body over the item's support, its centre of mass higher and off centre (MuJoCo: a toy
/// box 134 mm wide alone safe at 3 m/s^2, with a 0.78 kg box on it 0.27 and the top box off
/// target in the transport; docs/planner.md "Columns").
/// `weight` (per side) multiplies each side's term; sides of weight 0 are not counted.
double tipping_risk(const Problem& p, State& st, const Vec2& shift, const std::array<double, 4>& weight) {
  if (p.tip_ratio <= 0) return 0;
  const int n = static_cast<int>(st.placed.size());
  const double tol = 0.999 * p.opt->contact_tolerance;
  std::vector<std::array<double, 4>>& ratio = st.tip_ratio;
  std::vector<std::array<std::uint8_t, 4>>& safe = st.tip_safe;
  ratio.resize(static_cast<std::size_t>(n));
  safe.resize(static_cast<std::size_t>(n));
  std::vector<Rect>& sups = st.tip_sup;
  std::vector<TipContact>& contacts = st.tip_contacts;  // (upper, lower, area), by upper.
  std::vector<double>& area_under = st.tip_area;
  std::vector<Vec4>& column = st.tip_column;  // Σ m, Σ m x, Σ m y, Σ m z of the column.
  std::vector<int>& by_height = st.tip_by_height;
  sups.resize(static_cast<std::size_t>(n));
  area_under.assign(static_cast<std::size_t>(n), 0.0);
  contacts.clear();
  for (int a = 0; a < n; ++a) {
    const Aabb& b = st.box[st.placed[a]];
    Rect sup = footprint(b);
    if (b.min.z() > p.opt->contact_tolerance) {
      Rect ext{Vec2::Constant(std::numeric_limits<double>::infinity()), Vec2::Constant(-std::numeric_limits<double>::infinity())};
      for (int c = 0; c < n; ++c) {
        const Aabb& q = st.box[st.placed[c]];
        if (c == a || std::abs(q.max.z() - b.min.z()) > tol || !footprints_overlap(q, b, kMinOverlap)) continue;
        const Rect r = footprint_intersection(q, b);
        ext.min = ext.min.cwiseMin(r.min);
        ext.max = ext.max.cwiseMax(r.max);
        const double area = (r.max - r.min).prod();
        contacts.push_back(TipContact{a, c, area});
        area_under[a] += area;
      }
      if (ext.max.x() > ext.min.x()) sup = ext;
    }
    sups[a] = sup;
  }
  // Columns, top down: each item's own mass and moments plus its loads' shares.
  if (p.opt->tip_columns) {
    by_height.resize(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) by_height[a] = a;
    std::sort(by_height.begin(), by_height.end(), [&](int x, int y) {
      return st.box[st.placed[x]].min.z() > st.box[st.placed[y]].min.z() ||
             (st.box[st.placed[x]].min.z() == st.box[st.placed[y]].min.z() && x < y);
    });
    column.resize(static_cast<std::size_t>(n));
    for (int a = 0; a < n; ++a) {
      const double m = p.order->items[st.placed[a]].mass;
      const Vec3 c = st.box[st.placed[a]].centre();
      column[a] = Vec4(m, m * c.x(), m * c.y(), m * c.z());
    }
    for (int a : by_height)  // Every item above a is done before a passes its column down.
      for (const TipContact& t : contacts)
        if (t.upper == a && area_under[a] > 0) column[t.lower] += (t.area / area_under[a]) * column[a];
  }
  bool any = false;
  for (int a = 0; a < n; ++a) {
    const Aabb& b = st.box[st.placed[a]];
    ratio[a] = tip_ratios(b, sups[a]);
    if (p.opt->tip_columns && column[a][0] > p.order->items[st.placed[a]].mass * (1.0 + 1e-9)) {
      const Vec3 g = column[a].tail<3>() / column[a][0];
      const double hc = g.z() - b.min.z();
      const Rect& sup = sups[a];
      const std::array<double, 4> col = {(g.x() - sup.min.x()) / hc, (sup.max.x() - g.x()) / hc,
                                         (g.y() - sup.min.y()) / hc, (sup.max.y() - g.y()) / hc};
      for (int s = 0; s < 4; ++s) ratio[a][s] = std::min(ratio[a][s], col[s]);
    }
    for (int s = 0; s < 4; ++s) {
      const bool ok = ratio[a][s] >= p.tip_ratio || wall_holds(p, b, s, shift);
      safe[a][s] = ok ? 1 : 0;
      any = any || !ok;
    }
  }
  if (!any) return 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int a = 0; a < n; ++a)
      for (int s = 0; s < 4; ++s) {
        if (safe[a][s]) continue;
        for (int c = 0; c < n && !safe[a][s]; ++c)
          if (c != a && safe[c][s] && holds(p, st.box[st.placed[a]], st.box[st.placed[c]], s)) {
            safe[a][s] = 1;
            changed = true;
          }
      }
  }
  double risk = 0;
  for (int a = 0; a < n; ++a)
    for (int s = 0; s < 4; ++s)
      if (!safe[a][s]) {
        risk += weight[s] * (1.0 + (p.tip_ratio - ratio[a][s]) / p.tip_ratio);
      }
  return risk;
}

namespace {

/// Placement-score part of the tipping risk of item box `b` with support extent `sup`: sides
/// where it could tip that no wall or placed item holds now (later items may still hold it).
double tipping_score(const Problem& p, const State& st, const Aabb& b, const Rect& sup) {
  const std::array<double, 4> r = tip_ratios(b, sup);
  double score = 0;
  for (int s = 0; s < 4; ++s) {
    if (r[s] >= p.tip_ratio || wall_holds(p, b, s)) continue;
    bool held = false;
    for (int j : st.placed) held = held || holds(p, b, st.box[j], s);
    if (held) continue;
    score += kTipWeight * (1.0 + (p.tip_ratio - r[s]) / p.tip_ratio);
    if (r[s] * kTipMargin < p.tip_ratio) score += kTipFreeWeight;  // Tips even without the margin.
  }
  return score;
}

struct Best {
  double score = std::numeric_limits<double>::infinity();
  Aabb box;
  int shape = -1;
  double penalty = 0;
  double support_area = 0;
};

/// Try item k at footprint corner (x, y) with shape s; update `best` if better.
/// Weights of the placement score, read from the chromosome.
struct ScoreWeights {
  double centre = 0;      // Attraction of the item towards the floor centre.
  double closed_top = 0;  // Cost of the footprint of an item nothing may be put on.
};

/// What try_position() needs of item k in shape s, computed once per (item, shape) of a decode.
struct ShapeCtx {
  int k = 0, s = 0;
  double w = 0, d = 0, h = 0;
  double h_rel = 0;       // h / H.
  double shape_part = 0;  // Not the preferred shape; footprint of a closed top.
  double mass = 0;        // The item's.
  double mass_after = 0;  // Placed mass with this item [kg].
  double half_w = 0, half_d = 0;

  ShapeCtx(const Problem& p, const State& st, int item, int shape, const ScoreWeights& sw, int pref)
      : k(item), s(shape) {
    const Shape& sh = p.shapes[k][s];
    w = sh.size.x();
    d = sh.size.y();
    h = sh.size.z();
    h_rel = h / p.box.z();
    shape_part = (s == pref ? 0.0 : 0.04) + (p.closed_top[k] ? sw.closed_top * w * d / (p.box.x() * p.box.y()) : 0.0);
    mass = p.order->items[k].mass;
    mass_after = st.mass + mass;
    half_w = 0.5 * w;
    half_d = 0.5 * d;
  }
};

void try_position(const Problem& p, State& st, const ShapeCtx& c, double x, double y, const ScoreWeights& sw,
                  Best& best, Fail& furthest, int& fail_rule) {
  const int k = c.k, s = c.s;
  const double w = c.w, d = c.d, h = c.h;
  const double H = p.box.z();
  // Score lower bound without the rule penalty: low top, low bottom, centre attraction,
  // preferred shape, small footprint for closed tops; a deepest-bottom-left tie-break.
  // The centre attraction (>= 0, the costliest part) is added only to candidates the rest
  // cannot rule out: every bound below without it is a lower bound of the score with it, so
  // the same candidates win as when the whole score was computed first.
  // Drop: rest on the highest thing under the footprint grown by the clearance (so nothing
  // beside it at its height is nearer than that). Support is then taken from the real
  // footprint: an item beside it within the clearance but taller leaves it unsupported.
  // The drop index keeps the tops highest first: the first one under the grown footprint is
  // the rest height (the maximum over all), and the supporters follow it.
  const double x1 = x + w, y1 = y + d;
  const double gx0 = x - p.gap, gy0 = y - p.gap, gx1 = x1 + p.gap, gy1 = y1 + p.gap;
  const std::size_t first = st.drops.first_overlap(gx0, gy0, gx1, gy1, kTouchEps);
  const double z = first < st.drops.size() ? st.drops[first].top : 0.0;
  if (z + h > p.box.z() + kGeomEps) {
    furthest = std::max(furthest, Fail::Height);
    return;
  }
  const double part = c.shape_part + 1e-3 * (x / p.box.x() + y / p.box.y());
  const double base = (z + h) / H + 0.5 * z / H;
  if (base + part >= best.score) return;
  // Centre attraction: the distance from the floor centre of the centre of gravity of the
  // items so far plus this one (per half floor diagonal).
  double fixed = part;
  if (sw.centre > 0) {
    const double cx = (st.moment.x() + c.mass * (x + c.half_w)) / c.mass_after - 0.5 * p.box.x();
    const double cy = (st.moment.y() + c.mass * (y + c.half_d)) / c.mass_after - 0.5 * p.box.y();
    fixed = part + 0.3 * sw.centre * std::sqrt(cx * cx + cy * cy) / p.half_diag;
  } else {
    fixed = part + 0.0;
  }
  // The bounds of the former scan order ((1.5 z + h) / H + fixed against the best), kept so
  // that exactly the same candidates are ruled out.
  if (c.h_rel + fixed >= best.score) return;
  if (first < st.drops.size() && z >= (best.score - fixed - c.h_rel) * H / 1.5) return;
  double score = base + fixed;
  if (score >= best.score) return;
  const Aabb b{Vec3(x, y, z), Vec3(x1, y1, z + h)};
  // Support: the union of the contact patches, and the centre of mass over their hull.
  double support = w * d;
  if (z > p.opt->contact_tolerance) {
    st.patches.clear();
    st.patch_ord.clear();
    // Count as support only what the metrics surely count (a gap safely below tolerance).
    // Nothing above z overlaps the footprint, so the supporters follow the first entry.
    st.drops.for_each_from(first, z - 0.999 * p.opt->contact_tolerance, x, y, x1, y1, kMinOverlap,
                           [&](const DropIndex::Entry& a) {
                             st.patches.push_back(Rect{Vec2(std::max(a.x0, x), std::max(a.y0, y)),
                                                       Vec2(std::min(a.x1, x1), std::min(a.y1, y1))});
                             st.patch_ord.push_back(a.ordinal);
                           });
    // In placement order, as the union and the hull have always seen them.
    for (std::size_t i = 1; i < st.patches.size(); ++i)
      for (std::size_t j = i; j > 0 && st.patch_ord[j - 1] > st.patch_ord[j]; --j) {
        std::swap(st.patch_ord[j - 1], st.patch_ord[j]);
        std::swap(st.patches[j - 1], st.patches[j]);
      }
    // One or two patches (the common cases) without the general union and hull.
    if (st.patches.size() == 1) {
      support = st.patches[0].area();
    } else if (st.patches.size() == 2) {
      const Rect& r0 = st.patches[0];
      const Rect& r1 = st.patches[1];
      support = r0.area() + r1.area() -
                std::max(0.0, std::min(r0.max.x(), r1.max.x()) - std::max(r0.min.x(), r1.min.x())) *
                    std::max(0.0, std::min(r0.max.y(), r1.max.y()) - std::max(r0.min.y(), r1.min.y()));
    } else {
      support = union_area(st.patches);
    }
    if (support < p.min_support[k] * w * d - 1e-12) {
      furthest = std::max(furthest, Fail::Support);
      return;
    }
    // The centre of mass over one patch is over the hull of all.
    const Vec2 com(x + 0.5 * w, y + 0.5 * d);
    bool over_one = false;
    for (const Rect& r : st.patches)
      over_one = over_one || (com.x() >= r.min.x() && com.x() <= r.max.x() && com.y() >= r.min.y() && com.y() <= r.max.y());
    if (!over_one && !inside_convex_hull(st.patches, com, 0.0)) {
      furthest = std::max(furthest, Fail::Stability);
      return;
    }
  }
  double pen = 0;
  const int hard = check_rules(p, st, k, b, pen);
  if (hard >= 0) {
    if (furthest < Fail::HardRule) fail_rule = hard;
    furthest = std::max(furthest, Fail::HardRule);
    return;
  }
  score += kPenaltyWeight * pen + 6.0 * (1.0 - support / (w * d));
  if (score >= best.score) return;
  // Tipping: an item too narrow for the transport acceleration over its support, on a side
  // that no wall or placed item holds, costs per such side.
  if (p.tip_ratio > 0 && (std::min(w, d) < p.tip_ratio * h || z > p.opt->contact_tolerance)) {
    Rect sup{Vec2(x, y), Vec2(x1, y1)};
    if (z > p.opt->contact_tolerance && !st.patches.empty()) {
      sup = st.patches[0];
      for (const Rect& r : st.patches) {
        sup.min = sup.min.cwiseMin(r.min);
        sup.max = sup.max.cwiseMax(r.max);
      }
    }
    score += tipping_score(p, st, b, sup);
    if (score >= best.score) return;
  }
  if ((p.opt->accept && !p.opt->accept(k, b)) || (p.opt->accept_placed && !p.opt->accept_placed(k, b, st.placed, st.box))) {
    furthest = Fail::Rejected;
    return;
  }
  best.score = score;
  best.box = b;
  best.shape = s;
  best.penalty = pen;
  best.support_area = support;
}

/// Put item k into `box` in orientation `o` with `support` of its base supported [m^2], its
/// soft penalty `pen` and the scratch sets of check_rules() for this box.
void commit_box(const Problem& p, State& st, int k, const Aabb& box, Orientation o, double support, double pen) {
  const int n = p.n;
  std::copy(st.cand_below.begin(), st.cand_below.end(),
            st.below.begin() + static_cast<std::ptrdiff_t>(k) * static_cast<std::ptrdiff_t>(st.words));
  for (const auto& v : st.cand_viol) st.violated[static_cast<std::size_t>(v.first) * n + v.second] = 1;
  st.penalty += pen;
  const Vec3 sz = box.size();
  st.unsupported_area += std::max(0.0, sz.x() * sz.y() - support);
  st.box[k] = box;
  st.packed[k] = 1;
  st.orient[k] = o;
  st.placed.push_back(k);
  st.drops.insert(box.min.x(), box.min.y(), box.max.x(), box.max.y(), box.max.z(), k);
  const double m = p.order->items[k].mass;
  st.moment += m * box.centre().head<2>();
  st.mass += m;
}

/// Place item k at `best` and update the workspace (the rule check is repeated to refresh
/// the scratch sets for this box).
void commit(const Problem& p, State& st, int k, const Best& best) {
  double pen = 0;
  check_rules(p, st, k, best.box, pen);
  commit_box(p, st, k, best.box, p.shapes[k][best.shape].orientation, best.support_area, pen);
}

/// The fixed items (complete_plan()), lowest first, as they are: what lies under each, the
/// soft rules they break. Their support is not the planner's to judge (counted as whole).
void place_fixed(const Problem& p, State& st) {
  for (std::size_t f = 0; f < p.fixed.size(); ++f) {
    const int k = p.fixed[f].item;
    const Aabb& b = p.fixed_boxes[f];
    double pen = 0;
    check_rules(p, st, k, b, pen);  // A hard rule broken stops its scan: what it found counts.
    const Vec3 sz = b.size();
    commit_box(p, st, k, b, p.fixed[f].orientation, sz.x() * sz.y(), pen);
  }
}

}  // namespace

/// The x/y shift that brings the packing's centre of gravity closest to the floor centre
/// while keeping everything inside.
Vec2 centring_shift(const Problem& p, const State& st) {
  if (st.placed.empty()) return Vec2::Zero();
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  Vec2 g = Vec2::Zero();
  double m = 0;
  for (int j : st.placed) {
    lo = lo.cwiseMin(st.box[j].min.head<2>());
    hi = hi.cwiseMax(st.box[j].max.head<2>());
    const double mj = p.order->items[j].mass;
    g += mj * st.box[j].centre().head<2>();
    m += mj;
  }
  g /= m;
  Vec2 shift;
  for (int a = 0; a < 2; ++a)
    shift[a] = std::clamp(0.5 * p.box[a] - g[a], p.gap - lo[a], std::max(p.gap - lo[a], p.box[a] - p.gap - hi[a]));
  return shift;
}


/// Decode `keys` into st and return its cost.
Cost decode(const Problem& p, State& st, const std::vector<double>& keys) {
  const int n = p.n;
  st.reset(p);
  place_fixed(p, st);
  // Placement order: items not graspable from above first (the paper packs them early),
  // then the items nothing may be under (they need the floor, and anything placed later over
  // them lands above them), then by key.
  st.order.resize(n);
  std::iota(st.order.begin(), st.order.end(), 0);
  std::sort(st.order.begin(), st.order.end(), [&](int a, int b) {
    if (p.klass[a] != p.klass[b]) return p.klass[a] < p.klass[b];
    if (keys[a] != keys[b]) return keys[a] < keys[b];
    return a < b;
  });
  const ScoreWeights sw{keys[2 * n], 3.0 * keys[2 * n + 1]};
  for (int k : st.order) {
    const auto& shapes = p.shapes[k];
    if (shapes.empty() || p.is_fixed[k]) continue;
    if (st.failed_kind_at[p.kind[k]] == static_cast<int>(st.placed.size())) {
      st.fail[k] = st.fail[p.kind[k]];
      st.fail_rule[k] = st.fail_rule[p.kind[k]];
      continue;
    }
    const int pref = std::min(static_cast<int>(keys[n + k] * static_cast<double>(shapes.size())),
                              static_cast<int>(shapes.size()) - 1);
    Best best;
    Fail furthest = Fail::None;
    int fail_rule = -1;
    for (int s = 0; s < static_cast<int>(shapes.size()); ++s) {
      const double w = shapes[s].size.x(), d = shapes[s].size.y();
      // No position of this shape can beat the best: skip it.
      const double shape_bound = shapes[s].size.z() / p.box.z() + (s == pref ? 0.0 : 0.04) +
                                 (p.closed_top[k] ? sw.closed_top * w * d / (p.box.x() * p.box.y()) : 0.0);
      if (shape_bound >= best.score) continue;
      const ShapeCtx ctx(p, st, k, s, sw, pref);
      // The grid has at least (placed + 1)^2 points unless coordinates coincide; with a cap of
      // 1 (the default) the extreme points are used without building it.
      std::size_t grid = std::numeric_limits<std::size_t>::max();
      if (p.opt->max_grid_candidates > 1) {
        candidates(p, st, w, d);
        grid = st.xs.size() * st.ys.size();
      }
      if (grid <= static_cast<std::size_t>(p.opt->max_grid_candidates)) {
        for (double x : st.xs)
          for (double y : st.ys) try_position(p, st, ctx, x, y, sw, best, furthest, fail_rule);
      } else {
        // Extreme points only: the corners next to, behind and on top of each placed item.
        // With a clearance c: the walls c further in, the neighbours' faces c further out.
        const double W = p.box.x(), D = p.box.y(), c = p.gap;
        const double x_hi = W - w - c, y_hi = D - d - c;
        // A corner met again (walls and faces often coincide) is not tried again: its second
        // try could neither win nor fail differently.
        st.seen.next();
        auto tryp = [&](double x, double y) {
          if (x < c - kGeomEps || y < c - kGeomEps || x > x_hi + kGeomEps || y > y_hi + kGeomEps) return;
          x = std::clamp(x, c, x_hi);
          y = std::clamp(y, c, y_hi);
          if (!st.seen.insert(x, y)) return;
          try_position(p, st, ctx, x, y, sw, best, furthest, fail_rule);
        };
        tryp(c, c);
        tryp(x_hi, c);
        tryp(c, y_hi);
        tryp(x_hi, y_hi);
        // A side grasp needs a free column beside a face, with head room for the tool's housing
        // and camera on either side along it (arrange/grasp_access.hpp): a corner leaves none
        // towards its walls, so the middles of the walls are tried too.
        if (!p.order->items[static_cast<std::size_t>(k)].graspable_from_top) {
          tryp(0.5 * (W - w), c);
          tryp(0.5 * (W - w), y_hi);
          tryp(c, 0.5 * (D - d));
          tryp(x_hi, 0.5 * (D - d));
        }
        for (int j : st.placed) {
          const Aabb& a = st.box[j];
          tryp(a.max.x() + c, a.min.y());
          tryp(a.min.x(), a.max.y() + c);
          tryp(a.min.x(), a.min.y());
          tryp(a.max.x() + c, c);
          tryp(c, a.max.y() + c);
          tryp(a.min.x() - w - c, a.min.y());
          tryp(a.min.x(), a.min.y() - d - c);
        }
      }
    }
    if (best.shape < 0) {
      st.fail[k] = furthest;
      st.fail_rule[k] = fail_rule;
      st.failed_kind_at[p.kind[k]] = static_cast<int>(st.placed.size());
      if (p.kind[k] != k) {
        st.fail[p.kind[k]] = furthest;
        st.fail_rule[p.kind[k]] = fail_rule;
      }
      continue;
    }
    commit(p, st, k, best);
  }
  return arrangement_cost(p, st);
}

/// The cost of the arrangement in st (boxes, packed flags, penalty, unsupported area).
Cost arrangement_cost(const Problem& p, State& st) {
  const int n = p.n;
  const Order& order = *p.order;
  Cost c;
  int unpacked = 0;
  double vol = 0, unpacked_vol = 0, mass = 0, fill = 0;
  Vec3 g = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    if (!st.packed[i]) {
      ++unpacked;
      unpacked_vol += order.items[i].volume();
      continue;
    }
    vol += order.items[i].volume();
    mass += order.items[i].mass;
    g += order.items[i].mass * st.box[i].centre();
    fill = std::max(fill, st.box[i].max.z());
  }
  const double cvol = p.box.prod();
  if (p.opt->goal == PlannerGoal::MaxVolume)
    c.primary = -vol / cvol;
  else
    c.primary = unpacked + 1e-3 * unpacked_vol / cvol;
  c.penalty = st.penalty;
  // The shift the finished packing gets (the centring), and the tipping risk of the packing
  // so moved (walls are where they will be), weighted into the secondary cost.
  const Vec2 sh = p.opt->center_cog ? centring_shift(p, st) : Vec2::Zero();
  const double tip = tipping_risk(p, st, sh);
  c.tip = tip;
  if (mass > 0) {
    g /= mass;
    const double offset = std::hypot(g.x() + sh.x() - 0.5 * p.box.x(), g.y() + sh.y() - 0.5 * p.box.y());
    c.offset = offset / p.half_diag;
    c.secondary = g.z() / p.box.z() + kOffsetWeight * offset / p.half_diag + kFillWeight * fill / p.box.z() +
                  20.0 * st.unsupported_area / (p.box.x() * p.box.y()) + kTipCostWeight * tip;
  }
  return c;
}

}  // namespace robopack::arrange::detail
