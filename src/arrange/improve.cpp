// robopack's arrangement planner, its improvement of the best arrangement: whole floor regions
// mirrored (regroup) or moved against the transport's last push (brace) (planner_internal.hpp).
#include "planner_internal.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/arrange/sequence.hpp"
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

namespace {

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

}  // namespace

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

}  // namespace robopack::arrange::detail
