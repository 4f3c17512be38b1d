#pragma once
/// @file
/// Internal to src/arrange: the layers of robopack's arrangement planner (planner.hpp,
/// docs/planner.md) shared by its files: the problem (problem.cpp), decoding a chromosome by
/// drop placement and scoring (placement.cpp), regrouping and bracing the best arrangement
/// (improve.cpp), and the key search with the plan (planner.cpp).

#include "robopack/arrange/complete.hpp"
#include "robopack/arrange/drop_index.hpp"
#include "robopack/arrange/planner.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace robopack::arrange::detail {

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
  int unplaceable = 0;                     // Items without a shape: never packed.
  std::vector<double> min_support;         // Per item: the supported share its base needs.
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
  // complete_plan(): the items already in the box, lowest bottom first, with their boxes
  // (fixed_box()); decode() places them before any other. Empty for plan_robopack().
  std::vector<FixedItem> fixed;
  std::vector<Aabb> fixed_boxes;
  std::vector<std::uint8_t> is_fixed;  // Per item.
};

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

/// The problem of one plan_robopack() call (problem.cpp). Throws robopack::Error on a bad container.
Problem make_problem(const Order& order, const PlannerOptions& opt);

// Decoding and scoring (placement.cpp).

/// Whether boxes a and b, each grown by `margin`, overlap by more than kMinOverlap in every axis.
bool grown_intersect(const Aabb& a, const Aabb& b, double margin);
/// Sort v and drop values within kGeomEps of the previous one kept.
void sort_unique(std::vector<double>& v);
/// The tipping risk of the arrangement in st, the packing moved by `shift` as far as the walls
/// are concerned; each side's term times `weight` (sides of weight 0 not counted); 0 with the
/// tipping check off (placement.cpp has the whole description).
double tipping_risk(const Problem& p, State& st, const Vec2& shift,
                    const std::array<double, 4>& weight = {1.0, 1.0, 1.0, 1.0});
/// The x/y shift that brings the packing's centre of gravity closest to the floor centre
/// while keeping everything inside.
Vec2 centring_shift(const Problem& p, const State& st);
/// Decode `keys` into st and return its cost.
Cost decode(const Problem& p, State& st, const std::vector<double>& keys);
/// The cost of the arrangement in st.
Cost arrangement_cost(const Problem& p, State& st);

// The search (planner.cpp).

/// The key search over `p` and the plan of its best arrangement (with fixed items: not
/// shifted, regrouped or braced; the sequence bottom-up, fixed items where it puts them).
Plan search_plan(const Order& order, const PlannerOptions& options, const Problem& p, Clock::time_point t0);

// Improving the best arrangement (improve.cpp).

/// Mirror whole floor regions while the secondary cost falls; `cost` is st's, updated.
void regroup(const Problem& p, State& st, Cost& cost);
/// Brace the arrangement against the transport's last push; `cost` is st's, updated.
/// Whether it moved anything.
bool brace(const Problem& p, State& st, Cost& cost);

}  // namespace robopack::arrange::detail
