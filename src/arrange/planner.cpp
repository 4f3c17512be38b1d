// robopack's arrangement planner: drop placement at height-field corner points, a
// deepest-bottom-left scoring rule, and a biased random-key genetic algorithm over item
// order, preferred orientation and centre attraction. See planner.hpp and docs/planner.md.
#include "robopack/arrange/planner.hpp"

#include "robopack/arrange/drop_index.hpp"
#include "robopack/arrange/grasp_access.hpp"

#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace robopack::arrange {

void PlannerOptions::validate() const {
  auto bad = [](const std::string& field, double v, const std::string& what) {
    throw Error("PlannerOptions." + field + ": " + std::to_string(v) + " " + what);
  };
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) bad("time_limit_s", time_limit_s, "must be >= 0");
  if (max_generations < 0) bad("max_generations", max_generations, "must be >= 0");
  if (stall_generations < 1) bad("stall_generations", stall_generations, "must be >= 1");
  if (population < 4) bad("population", population, "must be >= 4");
  if (!(elite_fraction > 0.0 && elite_fraction < 1.0)) bad("elite_fraction", elite_fraction, "must be in (0, 1)");
  if (!(mutant_fraction >= 0.0 && mutant_fraction < 1.0))
    bad("mutant_fraction", mutant_fraction, "must be in [0, 1)");
  if (!(elite_bias >= 0.0 && elite_bias <= 1.0)) bad("elite_bias", elite_bias, "must be in [0, 1]");
  if (!(min_support >= 0.0 && min_support <= 1.0)) bad("min_support", min_support, "must be in [0, 1]");
  if (!(contact_tolerance >= 0.0 && contact_tolerance < 0.1))
    bad("contact_tolerance", contact_tolerance, "must be in [0, 0.1) m");
  if (!(clearance >= 0.0 && clearance < 0.1)) bad("clearance", clearance, "must be in [0, 0.1) m");
  if (!(tip_acceleration >= 0.0 && tip_acceleration <= 50.0))
    bad("tip_acceleration", tip_acceleration, "must be in [0, 50] m/s^2");
  for (int ax = 0; ax < 2; ++ax)
    if (!(tip_last_push[ax] == 0.0 || tip_last_push[ax] == 1.0 || tip_last_push[ax] == -1.0))
      bad(ax == 0 ? "tip_last_push.x" : "tip_last_push.y", tip_last_push[ax], "must be -1, 0 or +1");
  if (max_local_moves < 0) bad("max_local_moves", max_local_moves, "must be >= 0");
  if (polish_moves < 0) bad("polish_moves", polish_moves, "must be >= 0");
  if (perfect_generations < 0) bad("perfect_generations", perfect_generations, "must be >= 0");
  if (max_grid_candidates < 1) bad("max_grid_candidates", max_grid_candidates, "must be >= 1");
}

namespace {

constexpr double kGeomEps = 1e-9;     // Slack for "inside" and coordinate de-duplication [m].
constexpr double kTouchEps = 1e-12;   // Footprint overlaps up to this are mere touching [m].
constexpr double kMinOverlap = 1e-6;  // Rule engine's min_overlap [m] (rules/engine.hpp).
constexpr double kPenaltyWeight = 1e3;  // Score weight of a new soft-rule penalty.
constexpr double kOffsetWeight = 6.0;  // Cost weight of the COG offset (per half floor diagonal).
constexpr double kFillWeight = 1.0;    // Cost weight of the fill height (per container height).
constexpr double kGravity = 9.81;      // [m/s^2].
constexpr double kTipMargin = 1.3;     // Safety factor on a / g for the tipping check.
constexpr double kHoldGap = 0.003;     // A neighbour this far beyond the clearance still holds [m].
constexpr double kTipWeight = 0.3;     // Placement-score weight of one side at risk of tipping.
constexpr double kTipFreeWeight = 2.0; // Added if that side tips even at a / g (no margin).
constexpr double kTipCostWeight = 0.25;  // Plan-cost weight of the tipping risk (secondary).
constexpr std::array<double, 5> kPolishCentre{0.0, 0.15, 0.3, 0.6, 1.0};  // Centre weights polishing tries.
constexpr double kPolishOffsetWeight = 20.0;  // Added weight of the COG offset while polishing.

using Clock = std::chrono::steady_clock;

/// One distinct oriented shape of an item.
struct Shape {
  Vec3 size;
  Orientation orientation;
};

/// Cost of a decoded arrangement, compared lexicographically.
struct Cost {
  double primary = 0;    // PackAll: unpacked count + 1e-3 * unpacked volume share; MaxVolume: -utilisation.
  double penalty = 0;    // Σ soft-rule penalties.
  double secondary = 0;  // Weighted COG height, COG offset, fill height, unsupported area.
  double offset = 0;     // COG offset per half floor diagonal (in the secondary, weighted).
  double tip = 0;        // Tipping risk (in the secondary, weighted).

  bool better_than(const Cost& o) const {
    if (std::abs(primary - o.primary) > 1e-9) return primary < o.primary;
    if (std::abs(penalty - o.penalty) > 1e-9) return penalty < o.penalty;
    return secondary < o.secondary - 1e-12;
  }
};

/// Why a placement was rejected, furthest check reached first.
enum class Fail : int { None = 0, Height = 1, Support = 2, Stability = 3, HardRule = 4, Rejected = 5 };

/// The fixed description: shapes, rule matches, sizes. Built once per plan_robopack() call.
struct Problem {
  const Order* order = nullptr;
  const PlannerOptions* opt = nullptr;
  int n = 0, nrules = 0;
  Vec3 box = Vec3::Zero();
  std::vector<std::vector<Shape>> shapes;  // Per item: distinct allowed oriented sizes that fit.
  std::vector<int> kind;                   // Identical items share a kind.
  std::vector<std::uint8_t> subj, obj;     // [r * n + i]: item i matches rule r's subject / object.
  std::vector<std::uint8_t> rule_active;   // Some item matches the subject and some the object.
  std::vector<std::uint8_t> closed_top;    // A rule forbids items on top of / under it (or around):
                                           // its floor area is scarce, keep its footprint small.
  std::vector<int> klass;                  // Placement class: 0 not graspable from above, 1 needs
                                           // the floor (nothing may be under it), 2 the rest.
  double half_diag = 1;
  double gap = 0;  // PlannerOptions::clearance [m].
  double tip_ratio = 0;  // Half support width over COM height below which an item may tip; 0: off.
  double hold_gap = 0;   // A wall or neighbour at most this far holds an item on that side [m].
  // Per side (-x, +x, -y, +y): 1 unless PlannerOptions::tip_last_push says the transport's
  // last push along that axis throws items the other way (then 0). brace() weighs by it.
  std::array<double, 4> push_weight{1, 1, 1, 1};
  bool push_known = false;  // tip_last_push gives a side on some axis.
};

Problem make_problem(const Order& order, const PlannerOptions& opt) {
  Problem p;
  p.order = &order;
  p.opt = &opt;
  p.n = static_cast<int>(order.items.size());
  p.nrules = static_cast<int>(order.rules.size());
  p.box = order.container.size;
  if (!(p.box.array() > 0.0).all()) throw Error("order.container.size: must be > 0 in every axis");
  p.half_diag = 0.5 * std::hypot(p.box.x(), p.box.y());
  p.gap = opt.clearance;
  p.tip_ratio = kTipMargin * opt.tip_acceleration / kGravity;
  p.hold_gap = opt.clearance + kHoldGap;
  for (int s = 0; s < 4; ++s) {
    const double push = opt.tip_last_push[s / 2], sign = (s % 2 == 0) ? -1.0 : 1.0;
    if (push != 0.0 && push != sign) p.push_weight[s] = 0.0;
    p.push_known = p.push_known || push != 0.0;
  }
  p.shapes.resize(p.n);
  p.kind.assign(p.n, -1);
  for (int i = 0; i < p.n; ++i) {
    const Item& it = order.items[i];
    for (Orientation o : kAllOrientations) {
      if (!it.orientations.contains(o)) continue;
      const Vec3 s = oriented_size(it.size, o);
      if (!((s.array() <= p.box.array() + kGeomEps).all())) continue;
      if (s.x() + 2 * p.gap > p.box.x() + kGeomEps || s.y() + 2 * p.gap > p.box.y() + kGeomEps) continue;
      bool dup = false;
      for (const Shape& q : p.shapes[i]) dup = dup || (q.size - s).cwiseAbs().maxCoeff() < kGeomEps;
      if (!dup) p.shapes[i].push_back({s, o});
    }
    // Flattest first: the most promising shapes are tried first and prune the rest.
    std::stable_sort(p.shapes[i].begin(), p.shapes[i].end(),
                     [](const Shape& a, const Shape& b) { return a.size.z() < b.size.z(); });
    for (int j = 0; j < i && p.kind[i] < 0; ++j) {
      const Item& jt = order.items[j];
      if ((jt.size - it.size).cwiseAbs().maxCoeff() < kGeomEps && jt.types == it.types &&
          jt.orientations == it.orientations && jt.graspable_from_top == it.graspable_from_top &&
          std::abs(jt.mass - it.mass) < 1e-12)
        p.kind[i] = p.kind[j];
    }
    if (p.kind[i] < 0) p.kind[i] = i;
  }
  p.subj.assign(static_cast<std::size_t>(p.nrules) * p.n, 0);
  p.obj.assign(static_cast<std::size_t>(p.nrules) * p.n, 0);
  p.rule_active.assign(p.nrules, 0);
  for (int r = 0; r < p.nrules; ++r) {
    bool any_s = false, any_o = false;
    for (int i = 0; i < p.n; ++i) {
      const bool s = order.items[i].types.intersects(order.rules[r].subject);
      const bool o = order.items[i].types.intersects(order.rules[r].object);
      p.subj[static_cast<std::size_t>(r) * p.n + i] = s ? 1 : 0;
      p.obj[static_cast<std::size_t>(r) * p.n + i] = o ? 1 : 0;
      any_s = any_s || s;
      any_o = any_o || o;
    }
    p.rule_active[r] = (any_s && any_o) ? 1 : 0;
  }
  p.closed_top.assign(p.n, 0);
  for (int r = 0; r < p.nrules; ++r) {
    if (!p.rule_active[r]) continue;
    for (int i = 0; i < p.n; ++i)
      if (p.subj[static_cast<std::size_t>(r) * p.n + i]) p.closed_top[i] = 1;
  }
  p.klass.assign(p.n, 2);
  for (int i = 0; i < p.n; ++i) {
    if (!order.items[i].graspable_from_top) {
      p.klass[i] = 0;
      continue;
    }
    for (int r = 0; r < p.nrules; ++r) {
      const Relation rel = order.rules[r].relation;
      if (p.rule_active[r] && (rel == Relation::Below || rel == Relation::Under) &&
          p.subj[static_cast<std::size_t>(r) * p.n + i])
        p.klass[i] = 1;
    }
  }
  return p;
}

/// A set of (x, y) corners, emptied in O(1) (by generation): the extreme points already tried
/// for one item and shape.
class PointSet {
 public:
  void reserve(std::size_t n) {
    std::size_t cap = 64;
    while (cap < 4 * n) cap *= 2;
    if (cap <= slots_.size()) return;
    slots_.assign(cap, Slot{});
    gen_ = 0;
  }
  void next() {
    if (++gen_ == 0) {  // Wrapped: forget every stamp.
      for (Slot& sl : slots_) sl.gen = 0;
      gen_ = 1;
    }
  }
  /// True if (x, y) was not in the set (it is now).
  bool insert(double x, double y) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = hash(x, y) & mask;
    for (;; i = (i + 1) & mask) {
      Slot& sl = slots_[i];
      if (sl.gen != gen_) {
        sl = Slot{x, y, gen_};
        return true;
      }
      if (sl.x == x && sl.y == y) return false;
    }
  }

 private:
  struct Slot {
    double x = 0, y = 0;
    std::uint32_t gen = 0;
  };
  static std::size_t hash(double x, double y) {
    std::uint64_t a = 0, b = 0;
    x += 0.0;  // -0 and +0 alike.
    y += 0.0;
    std::memcpy(&a, &x, sizeof a);
    std::memcpy(&b, &y, sizeof b);
    std::uint64_t h = (a ^ (b * 0x9E3779B97F4A7C15ULL)) * 0xBF58476D1CE4E5B9ULL;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  std::vector<Slot> slots_;
  std::uint32_t gen_ = 0;
};

using Vec4 = Eigen::Vector4d;
/// tipping_risk(): item `upper` (index into State::placed) rests on `lower` over `area` [m^2].
struct TipContact {
  int upper = 0, lower = 0;
  double area = 0;
};

/// The mutable workspace of one decode, reused across decodes.
struct State {
  std::vector<Aabb> box;                // Per item (valid when packed).
  std::vector<std::uint8_t> packed;     // Per item.
  std::vector<Orientation> orient;      // Per item.
  std::vector<int> placed;              // Items in placement order.
  int words = 1;                        // 64-bit words of an item set (bitset of n items).
  std::vector<std::uint64_t> below;     // Row k (words each): the items below k (through a stack).
  std::vector<std::uint8_t> violated;   // [r * n + i]: item i breaks rule r.
  std::vector<Fail> fail;               // Per unpacked item: furthest check reached.
  std::vector<int> fail_rule;           // Per unpacked item: the hard rule that stopped it.
  double penalty = 0;
  double unsupported_area = 0;
  DropIndex drops;             // Placed items' footprints and tops, highest first (for drops).
  Vec2 moment = Vec2::Zero();  // Σ mass · footprint centre of the placed items [kg m].
  double mass = 0;             // Σ mass of the placed items [kg].
  // Scratch.
  std::vector<double> xs, ys;
  std::vector<Rect> patches;
  std::vector<int> patch_ord;           // Placement ordinal of each patch's supporter.
  std::vector<std::uint64_t> cand_below;  // Bitset: the items below the candidate box.
  std::vector<std::array<double, 4>> tip_ratio;  // tipping_risk(): per placed item and side.
  std::vector<std::array<std::uint8_t, 4>> tip_safe;
  std::vector<Rect> tip_sup;                     // tipping_risk() scratch: support extents,
  std::vector<TipContact> tip_contacts;          // who rests on whom, the area under each item,
  std::vector<double> tip_area;                  // the columns' mass and moments,
  std::vector<Vec4> tip_column;                  // and the items from the top down.
  std::vector<int> tip_by_height;
  PointSet seen;                        // Corners tried for the current item and shape.
  std::vector<std::pair<int, int>> cand_viol;
  std::vector<int> order;
  std::vector<int> failed_kind_at;

  void reset(const Problem& p) {
    box.assign(p.n, Aabb{});
    packed.assign(p.n, 0);
    orient.assign(p.n, Orientation::WDH);
    placed.clear();
    words = (p.n + 63) / 64;
    below.assign(static_cast<std::size_t>(p.n) * static_cast<std::size_t>(words), 0);
    violated.assign(static_cast<std::size_t>(p.nrules) * p.n, 0);
    fail.assign(p.n, Fail::None);
    fail_rule.assign(p.n, -1);
    cand_below.assign(static_cast<std::size_t>(words), 0);
    failed_kind_at.assign(p.n, -1);
    penalty = 0;
    unsupported_area = 0;
    moment = Vec2::Zero();
    mass = 0;
    drops.clear();
    drops.reserve(static_cast<std::size_t>(p.n));
    seen.reserve(4 + 7 * static_cast<std::size_t>(p.n));
  }

  bool is_below(int j) const { return (cand_below[static_cast<std::size_t>(j) >> 6] >> (j & 63)) & 1U; }
};

bool footprints_overlap(const Aabb& a, const Aabb& b, double min_len) {
  return std::min(a.max.x(), b.max.x()) - std::max(a.min.x(), b.min.x()) > min_len &&
         std::min(a.max.y(), b.max.y()) - std::max(a.min.y(), b.min.y()) > min_len;
}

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
double tipping_risk(const Problem& p, State& st, const Vec2& shift,
                    const std::array<double, 4>& weight = {1.0, 1.0, 1.0, 1.0}) {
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
    if (support < p.opt->min_support * w * d - 1e-12) {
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

/// Place item k at `best` and update the workspace (the rule check is repeated to refresh
/// the scratch sets for this box).
void commit(const Problem& p, State& st, int k, const Best& best) {
  double pen = 0;
  check_rules(p, st, k, best.box, pen);
  const int n = p.n;
  std::copy(st.cand_below.begin(), st.cand_below.end(),
            st.below.begin() + static_cast<std::ptrdiff_t>(k) * static_cast<std::ptrdiff_t>(st.words));
  for (const auto& v : st.cand_viol) st.violated[static_cast<std::size_t>(v.first) * n + v.second] = 1;
  st.penalty += pen;
  const Vec3 sz = best.box.size();
  st.unsupported_area += std::max(0.0, sz.x() * sz.y() - best.support_area);
  st.box[k] = best.box;
  st.packed[k] = 1;
  st.orient[k] = p.shapes[k][best.shape].orientation;
  st.placed.push_back(k);
  st.drops.insert(best.box.min.x(), best.box.min.y(), best.box.max.x(), best.box.max.y(), best.box.max.z(), k);
  const double m = p.order->items[k].mass;
  st.moment += m * best.box.centre().head<2>();
  st.mass += m;
}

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

Cost arrangement_cost(const Problem& p, State& st);

/// Decode `keys` into st and return its cost.
Cost decode(const Problem& p, State& st, const std::vector<double>& keys) {
  const int n = p.n;
  st.reset(p);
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
    if (shapes.empty()) continue;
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

// --- Regrouping: mirrors of whole regions -------------------------------------------------
// A *region* is a floor rectangle (inside the walls less half the clearance) that holds every
// item's footprint, grown by half the clearance, either wholly or not at all: the items in it
// are whole stacks, rows and columns, at least the clearance from every item outside, and
// nothing rests across its border. Mirroring its items in x, y or both about its centre moves
// them as a group (and the free space in the region to the other side) and keeps every item
// inside the container, every gap, every support and every above/below/on-top relation; the
// centre of gravity moves. What can change is checked again: "around" rules, the tipping
// holds (walls and neighbours) and the placement filters. The search polishes the COG offset
// with such moves, which keep wall-held groups intact instead of pulling single items off the
// walls that hold them (docs/planner.md, "Regrouping").

/// Around-rule penalty of the arrangement in st (once per rule and subject), and whether a
/// hard around rule is broken.
std::pair<double, bool> around_penalty(const Problem& p, const State& st) {
  double pen = 0;
  bool hard = false;
  const int n = p.n;
  for (int r = 0; r < p.nrules; ++r) {
    const Rule& rule = p.order->rules[r];
    if (!p.rule_active[r] || rule.relation != Relation::Around) continue;
    const std::uint8_t* sj = &p.subj[static_cast<std::size_t>(r) * n];
    const std::uint8_t* oj = &p.obj[static_cast<std::size_t>(r) * n];
    for (int i : st.placed) {
      if (!sj[i]) continue;
      for (int j : st.placed)
        if (j != i && oj[j] && grown_intersect(st.box[i], st.box[j], rule.margin)) {
          if (rule.hard) hard = true;
          pen += rule.penalty;
          break;
        }
    }
  }
  return {pen, hard};
}

/// Whether the arrangement in st passes the placement filters, in the decoder's order and
/// (`accept_placed`, which sees the items placed before, e.g. the side-grasp access) in the
/// robot's packing order of the arrangement, which regroup() and brace() can change; where
/// the items are decoded and where the centring shift puts them.
bool filters_ok(const Problem& p, const State& st) {
  if (!p.opt->accept && !p.opt->accept_placed) return true;
  auto filters_at = [&](const std::vector<Aabb>& boxes, const std::vector<int>& seq) {
    std::vector<int> before;
    before.reserve(seq.size());
    for (int k : seq) {
      if (p.opt->accept && !p.opt->accept(k, boxes[k])) return false;
      if (p.opt->accept_placed && !p.opt->accept_placed(k, boxes[k], before, boxes)) return false;
      before.push_back(k);
    }
    return true;
  };
  Plan plan;
  plan.placements.resize(static_cast<std::size_t>(p.n));
  for (int k : st.placed) {
    Placement& pl = plan.placements[static_cast<std::size_t>(k)];
    pl.packed = true;
    pl.orientation = st.orient[k];
    pl.position = st.box[k].centre();
  }
  const std::vector<int> seq = bottom_up_sequence(*p.order, plan);
  const Vec2 sh = p.opt->center_cog ? centring_shift(p, st) : Vec2::Zero();
  std::vector<Aabb> shifted = st.box;
  for (int k : st.placed) {
    shifted[k].min.head<2>() += sh;
    shifted[k].max.head<2>() += sh;
  }
  return filters_at(st.box, st.placed) && filters_at(st.box, seq) && filters_at(shifted, st.placed) &&
         filters_at(shifted, seq);
}

/// Calls f(r) for every region r: a rectangle within [wall_lo, wall_hi] whose sides are walls
/// or faces of the grown footprints `pad` (of the placed items) and that holds every grown
/// footprint wholly or not at all, with at least one inside. `xs`, `ys`, `inside`: scratch.
template <class F>
void for_each_region(const std::vector<Rect>& pad, const Vec2& wall_lo, const Vec2& wall_hi,
                     std::vector<double>& xs, std::vector<double>& ys, std::vector<int>& inside, F&& f) {
  const int m = static_cast<int>(pad.size());
  xs.assign({wall_lo.x(), wall_hi.x()});
  ys.assign({wall_lo.y(), wall_hi.y()});
  for (int a = 0; a < m; ++a) {
    xs.push_back(pad[a].min.x());
    xs.push_back(pad[a].max.x());
    ys.push_back(pad[a].min.y());
    ys.push_back(pad[a].max.y());
  }
  sort_unique(xs);
  sort_unique(ys);
  for (std::size_t i0 = 0; i0 < xs.size(); ++i0)
    for (std::size_t i1 = i0 + 1; i1 < xs.size(); ++i1) {
      const double x0 = xs[i0], x1 = xs[i1];
      // Items cut by the region's x-range must keep out of its y-range.
      inside.clear();
      for (int a = 0; a < m; ++a) {
        const double l = pad[a].min.x(), h = pad[a].max.x();
        if (h <= x0 + kGeomEps || l >= x1 - kGeomEps) continue;  // Beside it.
        if (l >= x0 - kGeomEps && h <= x1 + kGeomEps)
          inside.push_back(a);
        else
          inside.push_back(-1 - a);  // Cut in x.
      }
      if (inside.empty()) continue;
      for (std::size_t j0 = 0; j0 < ys.size(); ++j0)
        for (std::size_t j1 = j0 + 1; j1 < ys.size(); ++j1) {
          const double y0 = ys[j0], y1 = ys[j1];
          // An item cut in x that reaches into [y0, y1], or one cut by y0, rules out every
          // larger y1 too; one that only reaches beyond y1 rules out this y1.
          int verdict = 0;  // 0: valid, 1: not this y1, 2: no larger y1 either.
          bool any = false;
          for (int e : inside) {
            const int a = e >= 0 ? e : -1 - e;
            const double l = pad[a].min.y(), h = pad[a].max.y();
            if (h <= y0 + kGeomEps || l >= y1 - kGeomEps) continue;
            if (e < 0 || l < y0 - kGeomEps) {
              verdict = 2;
              break;
            }
            if (h > y1 + kGeomEps) verdict = 1;
            any = true;
          }
          if (verdict == 2) break;
          if (verdict == 1 || !any) continue;
          f(Rect{Vec2(x0, y0), Vec2(x1, y1)});
        }
    }
}

/// Regroup the arrangement in st: mirror the items of a floor region in x, y or both, where
/// a region is a rectangle (within the walls less half the clearance) that holds every item's
/// footprint grown by half the clearance either wholly or not at all. Kept while the secondary
/// cost falls and the tipping risk, the soft-rule penalty and the placement filters do not get
/// worse. `cost` is st's cost, updated. Deterministic.
void regroup(const Problem& p, State& st, Cost& cost) {
  constexpr int kMaxMoves = 8;   // Moves kept at most.
  constexpr int kMaxChecks = 8;  // Full checks (tipping, rules, filters) per move.
  const double hc = 0.5 * p.gap;
  const int m = static_cast<int>(st.placed.size());
  if (m < 2) return;
  double around_now = around_penalty(p, st).first;
  struct Cand {
    double offset;
    Rect r;
    int axes;  // 1: mirror in x, 2: in y, 3: both.
  };
  std::vector<Cand> cands;
  std::vector<double> xs, ys;
  std::vector<Rect> pad(m);
  std::vector<double> mass(m);
  std::vector<int> inside;
  std::vector<Aabb> saved;
  const Vec2 wall_lo(hc, hc), wall_hi(p.box.x() - hc, p.box.y() - hc);
  // Whether placed item a (its grown footprint) lies wholly in region r.
  const auto in_region = [&](int a, const Rect& r) {
    return pad[a].min.x() >= r.min.x() - kGeomEps && pad[a].max.x() <= r.max.x() + kGeomEps &&
           pad[a].min.y() >= r.min.y() - kGeomEps && pad[a].max.y() <= r.max.y() + kGeomEps;
  };
  // Mirror the interval [lo, hi] about the centre s / 2 of a region along one axis.
  const auto mirror = [](double& lo, double& hi, double s) {
    const double l = s - hi;
    hi = s - lo;
    lo = l;
  };
  for (int move = 0; move < kMaxMoves; ++move) {
    double M = 0;
    Vec2 mom = Vec2::Zero();
    for (int a = 0; a < m; ++a) {
      const Aabb& b = st.box[st.placed[a]];
      pad[a] = Rect{b.min.head<2>() - Vec2(hc, hc), b.max.head<2>() + Vec2(hc, hc)};
      mass[a] = p.order->items[st.placed[a]].mass;
      M += mass[a];
      mom += mass[a] * b.centre().head<2>();
    }
    if (M <= 0) return;
    // The offset after the centring shift of the packing with the items of `r` mirrored.
    auto offset_of = [&](const Rect& r, int axes) {
      Vec2 mo = Vec2::Zero();
      Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (int a = 0; a < m; ++a) {
        const Aabb& b = st.box[st.placed[a]];
        Vec2 bl = b.min.head<2>(), bh = b.max.head<2>();
        if (in_region(a, r))
          for (int ax = 0; ax < 2; ++ax)
            if ((axes >> ax) & 1) mirror(bl[ax], bh[ax], r.min[ax] + r.max[ax]);
        mo += mass[a] * 0.5 * (bl + bh);
        lo = lo.cwiseMin(bl);
        hi = hi.cwiseMax(bh);
      }
      const Vec2 g = mo / M;
      double off2 = 0;
      for (int ax = 0; ax < 2; ++ax) {
        const double B = p.box[ax];
        const double sh = std::clamp(0.5 * B - g[ax], p.gap - lo[ax], std::max(p.gap - lo[ax], B - p.gap - hi[ax]));
        off2 += (g[ax] + sh - 0.5 * B) * (g[ax] + sh - 0.5 * B);
      }
      return std::sqrt(off2);
    };
    const double now = offset_of(Rect{wall_lo, wall_hi}, 0);
    cands.clear();
    for_each_region(pad, wall_lo, wall_hi, xs, ys, inside, [&](const Rect& r) {
      for (int axes = 1; axes <= 3; ++axes) {
        const double off = offset_of(r, axes);
        if (off < now - 1e-5) cands.push_back(Cand{off, r, axes});
      }
    });
    std::stable_sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) { return x.offset < y.offset; });
    bool kept = false;
    const int checks = std::min<int>(kMaxChecks, static_cast<int>(cands.size()));
    for (int q = 0; q < checks && !kept; ++q) {
      const Cand& cd = cands[q];
      saved.assign(st.box.begin(), st.box.end());
      for (int a = 0; a < m; ++a) {
        if (!in_region(a, cd.r)) continue;
        Aabb& b = st.box[st.placed[a]];
        for (int ax = 0; ax < 2; ++ax)
          if ((cd.axes >> ax) & 1) mirror(b.min[ax], b.max[ax], cd.r.min[ax] + cd.r.max[ax]);
      }
      const auto [around, hard] = around_penalty(p, st);
      bool keep = !hard && around <= around_now + 1e-12;
      if (keep) {
        const double pen = st.penalty;
        st.penalty = pen + around - around_now;
        const Cost nc = arrangement_cost(p, st);
        keep = nc.secondary < cost.secondary - 1e-12 && nc.tip <= cost.tip + 1e-9 && !cost.better_than(nc) &&
               filters_ok(p, st);
        if (keep) {
          around_now = around;
          cost = nc;
          kept = true;
        } else {
          st.penalty = pen;
        }
      }
      if (!kept) st.box = saved;
    }
    if (!kept) return;
  }
}

/// Brace the arrangement in st against the transport's last push (PlannerOptions::
/// tip_last_push): an item that may tip and has no holder on the side the last push throws
/// it to falls into the gap there, while one held on that side only rocks back against its
/// holder (docs/planner.md, "Bracing against the last push"). Moves the items of a region
/// (as in regroup()) as a group: mirrored in x, y or both, or slid to the region's side the
/// push points to (its free space goes to the other side). Kept while the tipping risk of
/// the sides facing the push falls, with the soft-rule penalty and the placement filters not
/// worse; the COG offset may rise. `cost` is st's cost, updated. Returns whether it moved
/// anything. Deterministic.
bool brace(const Problem& p, State& st, Cost& cost) {
  constexpr int kMaxMoves = 8;    // Moves kept at most.
  constexpr int kMaxEvals = 400;  // Moves whose risk is computed, per move kept.
  constexpr int kMaxChecks = 8;   // Full checks (rules, cost, filters) per move kept.
  if (p.tip_ratio <= 0 || !p.push_known) return false;
  const int m = static_cast<int>(st.placed.size());
  if (m < 1) return false;
  const double hc = 0.5 * p.gap;
  const auto shift_of = [&]() { return p.opt->center_cog ? centring_shift(p, st) : Vec2::Zero(); };
  double risk = tipping_risk(p, st, shift_of(), p.push_weight);
  if (risk <= 0) return false;
  double around_now = around_penalty(p, st).first;
  struct Cand {
    double risk;
    Rect r;
    int move;  // 1..3: mirror in x, y, both; 4, 8, 12: slide in x, y, both (towards the push).
  };
  std::vector<Cand> cands;
  std::vector<double> xs, ys;
  std::vector<Rect> pad(m);
  std::vector<int> inside;
  std::vector<Aabb> saved;
  std::vector<std::uint8_t> exposed(m);
  const Vec2 wall_lo(hc, hc), wall_hi(p.box.x() - hc, p.box.y() - hc);
  const auto in_region = [&](int a, const Rect& r) {
    return pad[a].min.x() >= r.min.x() - kGeomEps && pad[a].max.x() <= r.max.x() + kGeomEps &&
           pad[a].min.y() >= r.min.y() - kGeomEps && pad[a].max.y() <= r.max.y() + kGeomEps;
  };
  // Apply move `mv` to the items of region r (st.box); false if it moves nothing.
  const auto apply = [&](const Rect& r, int mv) {
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int a = 0; a < m; ++a)
      if (in_region(a, r)) {
        lo = lo.cwiseMin(pad[a].min);
        hi = hi.cwiseMax(pad[a].max);
      }
    Vec2 d = Vec2::Zero();
    for (int ax = 0; ax < 2; ++ax)
      if ((mv >> (ax + 2)) & 1) d[ax] = p.opt->tip_last_push[ax] > 0 ? r.max[ax] - hi[ax] : r.min[ax] - lo[ax];
    if (mv >= 4 && d.cwiseAbs().maxCoeff() < 1e-6) return false;
    for (int a = 0; a < m; ++a) {
      if (!in_region(a, r)) continue;
      Aabb& b = st.box[st.placed[a]];
      for (int ax = 0; ax < 2; ++ax) {
        if ((mv >> ax) & 1) {
          const double s2 = r.min[ax] + r.max[ax], l = s2 - b.max[ax];
          b.max[ax] = s2 - b.min[ax];
          b.min[ax] = l;
        }
        b.min[ax] += d[ax];
        b.max[ax] += d[ax];
      }
    }
    return true;
  };
  bool moved = false;
  for (int move = 0; move < kMaxMoves && risk > 0; ++move) {
    for (int a = 0; a < m; ++a) {
      const Aabb& b = st.box[st.placed[a]];
      pad[a] = Rect{b.min.head<2>() - Vec2(hc, hc), b.max.head<2>() + Vec2(hc, hc)};
    }
    // The items with a side facing the push at risk (st.tip_safe is the last risk's).
    tipping_risk(p, st, shift_of(), p.push_weight);
    for (int a = 0; a < m; ++a) {
      exposed[a] = 0;
      for (int s = 0; s < 4; ++s)
        if (p.push_weight[s] > 0 && !st.tip_safe[a][s]) exposed[a] = 1;
    }
    cands.clear();
    int evals = 0;
    saved.assign(st.box.begin(), st.box.end());
    for_each_region(pad, wall_lo, wall_hi, xs, ys, inside, [&](const Rect& r) {
      if (evals >= kMaxEvals) return;
      bool any = false;
      for (int a = 0; a < m && !any; ++a) any = exposed[a] && in_region(a, r);
      if (!any) return;
      for (int mv : {1, 2, 3, 4, 8, 12}) {
        if (mv >= 4 && (((mv & 4) && p.opt->tip_last_push.x() == 0) || ((mv & 8) && p.opt->tip_last_push.y() == 0)))
          continue;
        if (evals >= kMaxEvals) break;
        if (!apply(r, mv)) continue;
        ++evals;
        const double rk = tipping_risk(p, st, shift_of(), p.push_weight);
        if (rk < risk - 1e-9) cands.push_back(Cand{rk, r, mv});
        st.box = saved;
      }
    });
    std::stable_sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) { return x.risk < y.risk; });
    bool kept = false;
    const int checks = std::min<int>(kMaxChecks, static_cast<int>(cands.size()));
    for (int q = 0; q < checks && !kept; ++q) {
      const Cand& cd = cands[q];
      apply(cd.r, cd.move);
      const auto [around, hard] = around_penalty(p, st);
      if (!hard && around <= around_now + 1e-12) {
        const double pen = st.penalty;
        st.penalty = pen + around - around_now;
        const Cost nc = arrangement_cost(p, st);
        if (std::abs(nc.primary - cost.primary) <= 1e-9 && nc.penalty <= cost.penalty + 1e-9 && filters_ok(p, st)) {
          around_now = around;
          cost = nc;
          risk = cd.risk;
          kept = true;
          moved = true;
        } else {
          st.penalty = pen;
        }
      }
      if (!kept) st.box = saved;
    }
    if (!kept) return moved;
  }
  return moved;
}

/// Random keys that sort the items like `order` (first gets the smallest key).
/// Preferred shapes: the smallest footprint for items whose floor area is scarce, the
/// flattest for the rest (shapes are sorted flattest first).
std::vector<double> keys_from_order(const Problem& p, const std::vector<int>& order, double centre,
                                    double closed_top) {
  const int n = p.n;
  std::vector<double> keys(2 * static_cast<std::size_t>(n) + 2);
  for (int r = 0; r < n; ++r) keys[order[r]] = (r + 0.5) / n;
  for (int i = 0; i < n; ++i) {
    const auto& sh = p.shapes[i];
    int best = 0;
    if (p.closed_top[i])
      for (int s = 1; s < static_cast<int>(sh.size()); ++s)
        if (sh[s].size.x() * sh[s].size.y() < sh[best].size.x() * sh[best].size.y() - 1e-12) best = s;
    keys[n + i] = (best + 0.5) / static_cast<double>(std::max<std::size_t>(1, sh.size()));
  }
  keys[2 * n] = centre;
  keys[2 * n + 1] = closed_top;
  return keys;
}

/// Classic sort orders for the initial population.
std::vector<std::vector<int>> seed_orders(const Order& order) {
  const int n = static_cast<int>(order.items.size());
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  auto sorted = [&](auto key) {
    std::vector<int> v = idx;
    std::stable_sort(v.begin(), v.end(), [&](int a, int b) { return key(a) > key(b); });
    return v;
  };
  auto vol = [&](int i) { return order.items[i].volume(); };
  auto maxface = [&](int i) {
    const Vec3& s = order.items[i].size;
    return std::max({s.x() * s.y(), s.x() * s.z(), s.y() * s.z()});
  };
  auto maxdim = [&](int i) { return order.items[i].size.maxCoeff(); };
  // Rule-driven: rigid first (nothing may lie under it), deformable last (nothing on it),
  // breakable late; larger first within a class. And the floor-needing first: rigid and
  // deformable before the rest.
  auto klass = [&](int i) {
    const TypeSet t = order.items[i].types;
    if (t.contains(HandlingType::Rigid)) return 3.0;
    if (t.contains(HandlingType::Deformable)) return 0.0;
    if (t.contains(HandlingType::Breakable)) return 1.0;
    return 2.0;
  };
  auto floor_first = [&](int i) {
    const TypeSet t = order.items[i].types;
    return (t.contains(HandlingType::Rigid) || t.contains(HandlingType::Deformable)) ? 1.0 : 0.0;
  };
  std::vector<std::vector<int>> out;
  out.push_back(sorted([&](int i) { return floor_first(i) * 1e6 + vol(i); }));
  out.push_back(sorted(vol));
  out.push_back(sorted(maxface));
  out.push_back(sorted(maxdim));
  out.push_back(sorted([&](int i) { return klass(i) * 1e6 + vol(i); }));
  out.push_back(sorted([&](int i) { return klass(i) * 1e6 + maxface(i); }));
  out.push_back(sorted([&](int i) { return klass(i) * 1e6 + order.items[i].mass; }));
  return out;
}

}  // namespace

Plan plan_robopack(const Order& order, const PlannerOptions& options) {
  options.validate();
  if (options.side_grasp_access) {
    PlannerOptions o = options;
    o.side_grasp_access = false;
    add_side_grasp_access(o, order);
    return plan_robopack(order, o);
  }
  const auto t0 = Clock::now();
  const Problem p = make_problem(order, options);
  if (options.goal == PlannerGoal::MaxVolume &&
      std::none_of(p.rule_active.begin(), p.rule_active.end(), [](std::uint8_t a) { return a != 0; }))
    return plan_blocks(order, options);
  const int n = p.n;
  // Keys: n for the order, n for the preferred shapes, 2 for the score weights.
  const std::size_t nkeys = 2 * static_cast<std::size_t>(n) + 2;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  State st;
  std::int64_t evaluations = 0;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto out_of_time = [&] { return options.time_limit_s > 0 && elapsed() >= options.time_limit_s; };

  // Initial population: classic sort orders (with and without centre attraction), the rest
  // random.
  const int P = options.population;
  std::vector<std::vector<double>> pop;
  for (const auto& o : seed_orders(order)) {
    if (static_cast<int>(pop.size()) >= P) break;
    pop.push_back(keys_from_order(p, o, 0.0, 0.3));
    if (static_cast<int>(pop.size()) < P) pop.push_back(keys_from_order(p, o, 0.3, 0.6));
  }
  while (static_cast<int>(pop.size()) < P) {
    std::vector<double> k(nkeys);
    for (double& x : k) x = u(rng);
    pop.push_back(std::move(k));
  }
  std::vector<Cost> cost(P);
  std::vector<double> best_keys = pop[0];
  Cost best_cost;
  bool have_best = false;
  for (int i = 0; i < P; ++i) {
    if (i > 0 && out_of_time()) {
      pop.resize(i);
      cost.resize(i);
      break;
    }
    cost[i] = decode(p, st, pop[i]);
    ++evaluations;
    if (!have_best || cost[i].better_than(best_cost)) {
      best_cost = cost[i];
      best_keys = pop[i];
      have_best = true;
    }
  }

  // BRKGA generations.
  const int pe = std::max(1, static_cast<int>(std::lround(options.elite_fraction * P)));
  const int pm = static_cast<int>(std::lround(options.mutant_fraction * P));
  std::int64_t generation = 0;
  int stall = 0;
  std::int64_t perfect_at = -1;  // The generation at whose start the best was first perfect.
  std::vector<int> rank(P);
  // The tipping risk is not part of "perfect": on the paper order it rarely reaches 0 and
  // running every generation for it costs 30x the time for no measured gain in physics.
  auto perfect = [&] { return best_cost.primary < 1e-12 && best_cost.penalty < 1e-12; };
  while (static_cast<int>(pop.size()) == P && generation < options.max_generations && !out_of_time()) {
    if (perfect() && stall >= options.stall_generations) break;
    // Once perfect, the tipping risk in the secondary cost keeps improving by small steps
    // that restart the stall counter: with the tipping check on, at most perfect_generations
    // more generations.
    if (perfect() && perfect_at < 0) perfect_at = generation;
    if (p.tip_ratio > 0 && perfect() && generation - perfect_at >= options.perfect_generations) break;
    if (options.goal == PlannerGoal::MaxVolume && stall >= 4 * options.stall_generations) break;
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return cost[a].better_than(cost[b]); });
    std::vector<std::vector<double>> next;
    std::vector<Cost> next_cost;
    next.reserve(P);
    for (int e = 0; e < pe; ++e) {
      next.push_back(pop[rank[e]]);
      next_cost.push_back(cost[rank[e]]);
    }
    const Cost before = best_cost;
    bool stopped = false;
    while (static_cast<int>(next.size()) < P) {
      std::vector<double> child(nkeys);
      if (static_cast<int>(next.size()) >= P - pm) {
        for (double& x : child) x = u(rng);
      } else {
        const auto& elite = pop[rank[static_cast<std::size_t>(u(rng) * pe) % pe]];
        const auto& other = pop[rank[pe + static_cast<std::size_t>(u(rng) * (P - pe)) % (P - pe)]];
        for (std::size_t g = 0; g < nkeys; ++g) child[g] = u(rng) < options.elite_bias ? elite[g] : other[g];
      }
      if (out_of_time()) {
        stopped = true;
        break;
      }
      const Cost c = decode(p, st, child);
      ++evaluations;
      if (c.better_than(best_cost)) {
        best_cost = c;
        best_keys = child;
      }
      next.push_back(std::move(child));
      next_cost.push_back(c);
    }
    ++generation;
    stall = before.better_than(best_cost) || best_cost.better_than(before) ? 0 : stall + 1;
    if (stopped) break;
    pop = std::move(next);
    cost = std::move(next_cost);
    if (options.progress) {
      double f = static_cast<double>(generation) / std::max(1, options.max_generations);
      if (options.time_limit_s > 0) f = std::max(f, elapsed() / options.time_limit_s);
      options.progress(std::min(1.0, f));
    }
  }

  // Local search on the best chromosome: swap the order keys of two items, or move an item's
  // preferred shape; keep any improvement (first improvement, pass after pass). While the
  // best plan still leaves items out or breaks soft rules, at most max_local_moves decodes;
  // then polishing, at most polish_moves decodes on the secondary cost (COG, fill height,
  // unsupported area, tipping), which also tries other centre-attraction weights first.
  auto local_search = [&](std::int64_t budget, bool polishing) {
    std::int64_t moves = 0;
    bool improved = true;
    // Polishing weighs the COG offset more (with the tipping check on, the tipping risk
    // outweighs it in the secondary cost) but never takes a move that raises the tipping risk:
    // a centred COG pulls items off the walls that hold them (measured, docs/planner.md).
    const double extra = polishing ? kPolishOffsetWeight : 0.0;
    auto try_keys = [&](std::vector<double>&& k) {
      const Cost c = decode(p, st, k);
      ++evaluations;
      ++moves;
      Cost ce = c, be = best_cost;
      ce.secondary += extra * c.offset;
      be.secondary += extra * best_cost.offset;
      if (ce.better_than(be) && (!polishing || c.tip <= best_cost.tip + 1e-9)) {
        best_cost = c;
        best_keys = std::move(k);
        improved = true;
      }
    };
    while (improved && (polishing || !perfect()) && moves < budget && !out_of_time()) {
      improved = false;
      if (polishing)
        for (double w : kPolishCentre) {
          if (improved || moves >= budget || out_of_time()) break;
          if (std::abs(best_keys[2 * static_cast<std::size_t>(n)] - w) < 1e-12) continue;
          std::vector<double> k = best_keys;
          k[2 * static_cast<std::size_t>(n)] = w;
          try_keys(std::move(k));
        }
      for (int a = 0; a < n && !improved && moves < budget; ++a) {
        for (int b = a + 1; b <= n && !improved && moves < budget; ++b) {
          if (out_of_time()) break;
          std::vector<double> k = best_keys;
          if (b < n) {
            std::swap(k[a], k[b]);
          } else {
            k[n + a] = std::fmod(k[n + a] + 1.0 / static_cast<double>(std::max<std::size_t>(1, p.shapes[a].size())), 1.0);
          }
          try_keys(std::move(k));
        }
      }
    }
  };
  if (!perfect()) local_search(options.max_local_moves, false);
  if (perfect()) local_search(options.polish_moves, true);

  // The best arrangement, regrouped, centred, with its reasons and packing order.
  Cost final_cost = decode(p, st, best_keys);
  if (options.regroup) regroup(p, st, final_cost);
  brace(p, st, final_cost);
  Vec2 shift = options.center_cog ? centring_shift(p, st) : Vec2::Zero();
  if (options.accept && shift != Vec2::Zero()) {
    const Vec3 s3(shift.x(), shift.y(), 0.0);
    for (int j : st.placed)
      if (!options.accept(j, Aabb{st.box[j].min + s3, st.box[j].max + s3})) {
        shift = Vec2::Zero();
        break;
      }
  }
  Plan plan;
  plan.placements.resize(n);
  for (int i = 0; i < n; ++i) {
    Placement& pl = plan.placements[i];
    if (st.packed[i]) {
      pl.packed = true;
      pl.orientation = st.orient[i];
      pl.position = st.box[i].centre() + Vec3(shift.x(), shift.y(), 0.0);
      continue;
    }
    pl.packed = false;
    if (p.shapes[i].empty()) {
      pl.reason = "does not fit the container in any allowed orientation";
      continue;
    }
    switch (st.fail[i]) {
      case Fail::None:
      case Fail::Height:
        pl.reason = "no room left: every free position is too low under the container top";
        break;
      case Fail::Support:
        pl.reason = "no free position with at least " + std::to_string(static_cast<int>(std::lround(100 * options.min_support))) +
                    " % of its base supported";
        break;
      case Fail::Stability:
        pl.reason = "no free position with its centre of mass over its support";
        break;
      case Fail::HardRule:
        pl.reason = "every supported free position breaks hard rule '" +
                    (st.fail_rule[i] >= 0 ? order.rules[st.fail_rule[i]].id : std::string("?")) + "'";
        break;
      case Fail::Rejected:
        pl.reason = "every valid free position was rejected by the placement filter "
                    "(e.g. unreachable for the robot)";
        break;
    }
  }
  plan.sequence = bottom_up_sequence(order, plan);
  plan.summary.planner = "robopack";
  plan.summary.seed = options.seed;
  plan.summary.iterations = generation;
  plan.summary.evaluations = evaluations;
  plan.summary.success = true;
  plan.summary.message = "packed " + std::to_string(plan.packed_count()) + " of " + std::to_string(n) +
                         " items, soft-rule penalty " + std::to_string(st.penalty) + ", " +
                         std::to_string(generation) + " generations";
  plan.summary.time_s = elapsed();
  if (options.progress) options.progress(1.0);
  return plan;
}

MultiPlan plan_multi(const Order& order, const PlannerOptions& options, int max_boxes) {
  if (max_boxes < 1) throw Error("max_boxes: " + std::to_string(max_boxes) + " must be >= 1");
  MultiPlan mp;
  std::vector<int> left(order.items.size());
  std::iota(left.begin(), left.end(), 0);
  // Items that no empty box can take are out from the start.
  {
    std::vector<int> keep;
    for (int i : left) (fits_somehow(order.items[i], order.container) ? keep : mp.unpacked).push_back(i);
    left = std::move(keep);
  }
  while (!left.empty() && static_cast<int>(mp.plans.size()) < max_boxes) {
    Order sub;
    sub.name = order.name + " (box " + std::to_string(mp.plans.size() + 1) + ")";
    sub.container = order.container;
    sub.rules = order.rules;
    for (int i : left) sub.items.push_back(order.items[i]);
    PlannerOptions o = options;
    o.goal = PlannerGoal::MaxVolume;
    Plan plan = plan_robopack(sub, o);
    if (plan.packed_count() == 0) break;  // Nothing more can be placed (e.g. hard rules).
    std::vector<int> rest;
    for (std::size_t k = 0; k < left.size(); ++k)
      if (!plan.placements[k].packed) rest.push_back(left[k]);
    mp.orders.push_back(std::move(sub));
    mp.item_index.push_back(left);
    mp.plans.push_back(std::move(plan));
    left = std::move(rest);
  }
  mp.unpacked.insert(mp.unpacked.end(), left.begin(), left.end());
  std::sort(mp.unpacked.begin(), mp.unpacked.end());
  return mp;
}

BoxChoice plan_smallest_box(const Order& order, const std::vector<Vec3>& sizes, const PlannerOptions& options) {
  if (sizes.empty()) throw Error("sizes: the list of boxes is empty");
  for (std::size_t k = 0; k < sizes.size(); ++k)
    if (!(sizes[k].array() > 0.0).all())
      throw Error("sizes[" + std::to_string(k) + "]: every dimension must be > 0");
  std::vector<int> idx(sizes.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return sizes[a].prod() < sizes[b].prod(); });
  BoxChoice choice;
  for (int k : idx) {
    if (sizes[k].prod() < order.items_volume()) continue;
    Order o = order;
    o.container.size = sizes[k];
    Plan plan = plan_robopack(o, options);
    if (plan.packed_count() == static_cast<int>(order.items.size())) {
      choice.box = k;
      choice.plan = std::move(plan);
      return choice;
    }
  }
  Order o = order;
  o.container.size = sizes[idx.back()];
  choice.plan = plan_robopack(o, options);
  return choice;
}

}  // namespace robopack::arrange
