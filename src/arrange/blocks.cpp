// Container loading by block building on the supported plateaus of the height field: blocks
// of identical boxes (nx x ny x nz in one orientation) placed into the maximal rectangles of
// the equal-height regions of the top surface, chosen greedily and then by a seeded GRASP.
// See planner.hpp (plan_blocks) and docs/planner.md.
#include "robopack/arrange/planner.hpp"

#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace robopack::arrange {

namespace {

constexpr double kEps = 1e-9;  // Coordinate equality [m].
constexpr int kMaxPilotWidth = 1024;  // Pilot widths 2, 4, ... up to this while time lasts.

using Clock = std::chrono::steady_clock;

struct R2 {  // Axis-aligned rectangle [x0, x1] x [y0, y1].
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double d() const { return y1 - y0; }
  bool contains(const R2& o) const {
    return o.x0 >= x0 - kEps && o.y0 >= y0 - kEps && o.x1 <= x1 + kEps && o.y1 <= y1 + kEps;
  }
};

/// A kind: identical items (same oriented shapes), interchangeable in a block.
struct Kind {
  std::vector<int> items;   // Item indices, used in this order.
  std::vector<Vec3> shapes; // Distinct allowed oriented sizes that fit the container.
  std::vector<Orientation> orient;
};

/// A simple block: nx x ny x nz items of one kind in one shape.
struct Block {
  int kind = 0, shape = 0, nx = 1, ny = 1, nz = 1;
  Vec3 size = Vec3::Zero();
  double volume = 0;
  int count() const { return nx * ny * nz; }
};

struct Placed {  // A block at its lower corner.
  int block = 0;
  Vec3 at = Vec3::Zero();
};

/// One face of the top surface at height z (floor or a block top, minus what covers it).
struct Face {
  R2 r;
  int level = 0;
};

struct Problem {
  const Order* order = nullptr;
  const PlannerOptions* opt = nullptr;
  // With a clearance c every item takes a cell c larger in x and y, and the cells fill a
  // floor c smaller: item = cell shifted by (c, c) less its far c, so items keep c apart
  // from each other and from every wall.
  Vec3 box = Vec3::Zero();       // The cells' container: the real one less c in x and y.
  Vec3 container = Vec3::Zero(); // The real container.
  double gap = 0;                // PlannerOptions::clearance [m].
  std::vector<Kind> kinds;
  std::vector<Block> blocks;  // Sorted by volume, largest first.
  double min_side = 0, min_height = 0;  // Over all shapes.
};

/// The search state of one construction.
struct Build {
  std::vector<double> levels;              // Distinct plateau heights.
  std::vector<Face> faces;
  std::vector<std::vector<R2>> spaces;     // Per level: maximal rectangles of its faces.
  std::vector<std::vector<R2>> dead;       // Per level: rectangles no block fits.
  std::vector<std::uint8_t> dirty;         // Per level: spaces need recomputing.
  std::vector<int> left;                   // Per kind: items not yet placed.
  std::vector<Placed> placed;
  double volume = 0;
};

int level_of(Build& b, double z) {
  for (std::size_t k = 0; k < b.levels.size(); ++k)
    if (std::abs(b.levels[k] - z) < kEps) return static_cast<int>(k);
  b.levels.push_back(z);
  b.spaces.emplace_back();
  b.dead.emplace_back();
  b.dirty.push_back(1);
  return static_cast<int>(b.levels.size()) - 1;
}

void sort_unique(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  std::size_t w = 0;
  for (double x : v)
    if (w == 0 || x - v[w - 1] > kEps) v[w++] = x;
  v.resize(w);
}

/// Maximal rectangles of the union of the faces of `level` (coordinate compression).
void recompute(const Build& b, int level, std::vector<R2>& out) {
  out.clear();
  std::vector<double> xs, ys;
  std::vector<const R2*> rs;
  for (const Face& f : b.faces)
    if (f.level == level) {
      rs.push_back(&f.r);
      xs.push_back(f.r.x0);
      xs.push_back(f.r.x1);
      ys.push_back(f.r.y0);
      ys.push_back(f.r.y1);
    }
  if (rs.empty()) return;
  sort_unique(xs);
  sort_unique(ys);
  const int nx = static_cast<int>(xs.size()) - 1, ny = static_cast<int>(ys.size()) - 1;
  if (nx < 1 || ny < 1) return;
  std::vector<std::uint8_t> cov(static_cast<std::size_t>(nx) * ny, 0);
  auto idx = [&](const std::vector<double>& v, double x) {
    return static_cast<int>(std::lower_bound(v.begin(), v.end(), x - kEps) - v.begin());
  };
  for (const R2* r : rs) {
    const int i0 = idx(xs, r->x0), i1 = idx(xs, r->x1), j0 = idx(ys, r->y0), j1 = idx(ys, r->y1);
    for (int i = i0; i < i1; ++i)
      for (int j = j0; j < j1; ++j) cov[static_cast<std::size_t>(i) * ny + j] = 1;
  }
  auto c = [&](int i, int j) { return cov[static_cast<std::size_t>(i) * ny + j] != 0; };
  std::vector<std::uint8_t> row(ny);
  for (int i0 = 0; i0 < nx; ++i0) {
    std::fill(row.begin(), row.end(), std::uint8_t{1});
    for (int i1 = i0 + 1; i1 <= nx; ++i1) {
      bool any = false;
      for (int j = 0; j < ny; ++j) {
        row[j] = static_cast<std::uint8_t>(row[j] && c(i1 - 1, j));
        any = any || row[j];
      }
      if (!any) break;
      for (int j0 = 0; j0 < ny;) {
        if (!row[j0]) {
          ++j0;
          continue;
        }
        int j1 = j0;
        while (j1 < ny && row[j1]) ++j1;
        // Maximal in y by construction; in x if neither neighbouring column covers the run.
        auto column_covers = [&](int i) {
          if (i < 0 || i >= nx) return false;
          for (int j = j0; j < j1; ++j)
            if (!c(i, j)) return false;
          return true;
        };
        if (!column_covers(i0 - 1) && !column_covers(i1)) out.push_back({xs[i0], ys[j0], xs[i1], ys[j1]});
        j0 = j1;
      }
    }
  }
}

/// Remove `f` from the faces of `level`.
void subtract(Build& b, int level, const R2& f) {
  std::vector<Face> keep;
  keep.reserve(b.faces.size() + 4);
  for (const Face& face : b.faces) {
    const R2& r = face.r;
    if (face.level != level || std::min(r.x1, f.x1) - std::max(r.x0, f.x0) <= kEps ||
        std::min(r.y1, f.y1) - std::max(r.y0, f.y0) <= kEps) {
      keep.push_back(face);
      continue;
    }
    const double ix0 = std::max(r.x0, f.x0), ix1 = std::min(r.x1, f.x1);
    auto add = [&](double x0, double y0, double x1, double y1) {
      if (x1 - x0 > kEps && y1 - y0 > kEps) keep.push_back({{x0, y0, x1, y1}, level});
    };
    add(r.x0, r.y0, ix0, r.y1);
    add(ix1, r.y0, r.x1, r.y1);
    add(ix0, r.y0, ix1, std::max(r.y0, f.y0));
    add(ix0, std::min(r.y1, f.y1), ix1, r.y1);
  }
  b.faces = std::move(keep);
}

Problem make_problem(const Order& order, const PlannerOptions& opt) {
  Problem p;
  p.order = &order;
  p.opt = &opt;
  p.container = order.container.size;
  if (!(p.container.array() > 0.0).all()) throw Error("order.container.size: must be > 0 in every axis");
  p.gap = opt.clearance;
  p.box = p.container - Vec3(p.gap, p.gap, 0.0);
  const int n = static_cast<int>(order.items.size());
  std::vector<int> kind_of(n, -1);
  for (int i = 0; i < n; ++i) {
    const Item& it = order.items[i];
    for (std::size_t k = 0; k < p.kinds.size() && kind_of[i] < 0; ++k) {
      const Item& jt = order.items[p.kinds[k].items.front()];
      if ((jt.size - it.size).cwiseAbs().maxCoeff() < kEps && jt.orientations == it.orientations &&
          jt.types == it.types && jt.graspable_from_top == it.graspable_from_top && std::abs(jt.mass - it.mass) < 1e-12)
        kind_of[i] = static_cast<int>(k);
    }
    if (kind_of[i] < 0) {
      Kind kd;
      for (Orientation o : kAllOrientations) {
        if (!it.orientations.contains(o)) continue;
        const Vec3 s = oriented_size(it.size, o);
        if (!((s + Vec3(p.gap, p.gap, 0.0)).array() <= p.box.array() + kEps).all()) continue;
        bool dup = false;
        for (const Vec3& q : kd.shapes) dup = dup || (q - s).cwiseAbs().maxCoeff() < kEps;
        if (dup) continue;
        kd.shapes.push_back(s);
        kd.orient.push_back(o);
      }
      kind_of[i] = static_cast<int>(p.kinds.size());
      p.kinds.push_back(std::move(kd));
    }
    p.kinds[static_cast<std::size_t>(kind_of[i])].items.push_back(i);
  }
  p.min_side = p.min_height = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(p.kinds.size()); ++k) {
    const Kind& kd = p.kinds[k];
    const int cnt = static_cast<int>(kd.items.size());
    for (int s = 0; s < static_cast<int>(kd.shapes.size()); ++s) {
      const Vec3 a = kd.shapes[s] + Vec3(p.gap, p.gap, 0.0);  // The cell.
      p.min_side = std::min({p.min_side, a.x(), a.y()});
      p.min_height = std::min(p.min_height, a.z());
      const int mx = static_cast<int>(std::floor(p.box.x() / a.x() + 1e-9));
      const int my = static_cast<int>(std::floor(p.box.y() / a.y() + 1e-9));
      const int mz = static_cast<int>(std::floor(p.box.z() / a.z() + 1e-9));
      for (int nz = 1; nz <= mz && nz <= cnt; ++nz)
        for (int ny = 1; ny <= my && ny * nz <= cnt; ++ny)
          for (int nx = 1; nx <= mx && nx * ny * nz <= cnt; ++nx) {
            Block bl;
            bl.kind = k;
            bl.shape = s;
            bl.nx = nx;
            bl.ny = ny;
            bl.nz = nz;
            bl.size = Vec3(nx * a.x(), ny * a.y(), nz * a.z());
            bl.volume = nx * ny * nz * kd.shapes[s].prod();  // Of the items, not the cells.
            p.blocks.push_back(bl);
          }
    }
  }
  std::stable_sort(p.blocks.begin(), p.blocks.end(),
                   [](const Block& a, const Block& b) { return a.volume > b.volume + 1e-15; });
  return p;
}

/// Every item of block `bl` at `at` passes the placement filter.
bool accepted(const Problem& p, const Build& b, const Block& bl, const Vec3& at) {
  if (!p.opt->accept) return true;
  const Kind& kd = p.kinds[bl.kind];
  const Vec3 a = kd.shapes[bl.shape];
  const Vec3 cell = a + Vec3(p.gap, p.gap, 0.0);
  int used = static_cast<int>(kd.items.size()) - b.left[bl.kind];
  for (int iz = 0; iz < bl.nz; ++iz)
    for (int iy = 0; iy < bl.ny; ++iy)
      for (int ix = 0; ix < bl.nx; ++ix) {
        const Vec3 lo = at + Vec3(ix * cell.x() + p.gap, iy * cell.y() + p.gap, iz * cell.z());
        if (!p.opt->accept(kd.items[used++], Aabb{lo, lo + a})) return false;
      }
  return true;
}

/// With a clearance, the cells of a block top are full but its items are not (gaps of c
/// between them): every item of the block's bottom layer at `at` must still rest on at least
/// min_support of its base, the centre of its base over the hull of its patches. Always true
/// without a clearance or on the floor.
bool gap_supported(const Problem& p, const Build& b, const Block& bl, const Vec3& at) {
  if (p.gap <= 0 || at.z() < kEps) return true;
  const Vec3 cell = p.kinds[bl.kind].shapes[bl.shape] + Vec3(p.gap, p.gap, 0.0);
  const Vec3 a = cell - Vec3(p.gap, p.gap, 0.0);
  std::vector<Aabb> below;  // Real boxes of the items whose top is at at.z().
  for (const Placed& pb : b.placed) {
    const Block& q = p.blocks[pb.block];
    if (std::abs(pb.at.z() + q.size.z() - at.z()) > kEps) continue;
    const Vec3 qa = p.kinds[q.kind].shapes[q.shape];
    const Vec3 qc = qa + Vec3(p.gap, p.gap, 0.0);
    for (int iy = 0; iy < q.ny; ++iy)
      for (int ix = 0; ix < q.nx; ++ix) {
        const Vec3 lo = pb.at + Vec3(ix * qc.x() + p.gap, iy * qc.y() + p.gap, (q.nz - 1) * qc.z());
        below.push_back(Aabb{lo, lo + qa});
      }
  }
  std::vector<Rect> patches;
  for (int iy = 0; iy < bl.ny; ++iy)
    for (int ix = 0; ix < bl.nx; ++ix) {
      const Vec3 lo = at + Vec3(ix * cell.x() + p.gap, iy * cell.y() + p.gap, 0.0);
      const Aabb it{lo, lo + a};
      patches.clear();
      for (const Aabb& q : below) {
        const Rect r = footprint_intersection(q, it);
        if (r.max.x() - r.min.x() > kEps && r.max.y() - r.min.y() > kEps) patches.push_back(r);
      }
      if (union_area(patches) < p.opt->min_support * a.x() * a.y() - 1e-12) return false;
      if (!inside_convex_hull(patches, Vec2(lo.x() + 0.5 * a.x(), lo.y() + 0.5 * a.y()), 0.0)) return false;
    }
  return true;
}

/// How a construction chooses.
struct Policy {
  int rcl = 1;          // Choose uniformly among the best `rcl` feasible blocks.
  int space_rule = 0;   // 0: nearest container corner (Parreño et al.), 1: lowest, then back.
  double fit = 0;       // Weight of the best-fit term against volume.
};

void start(const Problem& p, Build& b) {
  b = Build{};
  b.left.resize(p.kinds.size());
  for (std::size_t k = 0; k < p.kinds.size(); ++k) b.left[k] = static_cast<int>(p.kinds[k].items.size());
  const int l0 = level_of(b, 0.0);
  b.faces.push_back({{0, 0, p.box.x(), p.box.y()}, l0});
}

/// The live space to fill next (level, index), or {-1, -1} when none is left.
std::pair<int, int> select_space(const Problem& p, Build& b, const Policy& pol) {
  const double L = p.box.x(), W = p.box.y(), H = p.box.z();
  for (std::size_t lv = 0; lv < b.levels.size(); ++lv)
    if (b.dirty[lv]) {
      recompute(b, static_cast<int>(lv), b.spaces[lv]);
      b.dirty[lv] = 0;
    }
  // The live space nearest a container corner (sorted distance vector), larger first.
  int best_lv = -1, best_s = -1;
  std::array<double, 3> best_key{};
  double best_vol = 0;
  for (std::size_t lv = 0; lv < b.levels.size(); ++lv) {
    const double z = b.levels[lv];
    if (H - z < p.min_height - kEps) continue;
    for (std::size_t s = 0; s < b.spaces[lv].size(); ++s) {
      const R2& r = b.spaces[lv][s];
      if (r.w() < p.min_side - kEps || r.d() < p.min_side - kEps) continue;
      bool is_dead = false;
      for (const R2& dr : b.dead[lv]) is_dead = is_dead || dr.contains(r);
      if (is_dead) continue;
      std::array<double, 3> key{std::min(r.x0, L - r.x1), std::min(r.y0, W - r.y1), z};
      if (pol.space_rule == 0) {
        std::sort(key.begin(), key.end());
      } else {
        key = {z, std::min(r.x0, L - r.x1), std::min(r.y0, W - r.y1)};
      }
      const double vol = r.w() * r.d() * (H - z);
      bool better = best_lv < 0;
      if (!better) {
        for (int a = 0; a < 3 && !better; ++a) {
          if (key[a] < best_key[a] - kEps) better = true;
          else if (key[a] > best_key[a] + kEps) break;
          else if (a == 2 && vol > best_vol + 1e-15) better = true;
        }
      }
      if (better) {
        best_lv = static_cast<int>(lv);
        best_s = static_cast<int>(s);
        best_key = key;
        best_vol = vol;
      }
    }
  }
  return {best_lv, best_s};
}

struct Cand {
  int block = 0;
  double value = 0;
  Vec3 at = Vec3::Zero();
};

/// Up to `max` feasible, accepted blocks for space (lv, s), best value first, each at the
/// space's corner nearest a container corner.
void candidates(const Problem& p, const Build& b, int lv, int s, const Policy& pol, int max,
                std::vector<Cand>& cands) {
  const double L = p.box.x(), W = p.box.y(), H = p.box.z();
  const R2 sp = b.spaces[lv][s];
  const double z = b.levels[lv];
  const double sh = H - z;
  cands.clear();
  for (int k = 0; k < static_cast<int>(p.blocks.size()); ++k) {
    const Block& bl = p.blocks[k];
    if (bl.count() > b.left[bl.kind]) continue;
    if (bl.size.x() > sp.w() + kEps || bl.size.y() > sp.d() + kEps || bl.size.z() > sh + kEps) continue;
    double value = bl.volume;
    if (pol.fit > 0) {
      // Best fit: penalise the slack left in the space's footprint sides (relative).
      const double sx = (sp.w() - bl.size.x()) / sp.w(), sy = (sp.d() - bl.size.y()) / sp.d();
      value *= 1.0 - pol.fit * std::min(sx, sy);
    }
    // The space's corner nearest a container corner; if the filter vetoes it, the others.
    const bool left = sp.x0 <= L - sp.x1, front = sp.y0 <= W - sp.y1;
    const double xa = left ? sp.x0 : sp.x1 - bl.size.x(), xb = left ? sp.x1 - bl.size.x() : sp.x0;
    const double ya = front ? sp.y0 : sp.y1 - bl.size.y(), yb = front ? sp.y1 - bl.size.y() : sp.y0;
    const std::array<Vec3, 4> corners{Vec3(xa, ya, z), Vec3(xb, ya, z), Vec3(xa, yb, z), Vec3(xb, yb, z)};
    int ok = -1;
    for (int c = 0; c < (p.opt->accept || p.gap > 0 ? 4 : 1) && ok < 0; ++c)
      if (gap_supported(p, b, bl, corners[static_cast<std::size_t>(c)]) &&
          accepted(p, b, bl, corners[static_cast<std::size_t>(c)]))
        ok = c;
    if (ok < 0) continue;
    cands.push_back({k, value, corners[static_cast<std::size_t>(ok)]});
    if (pol.fit <= 0 && static_cast<int>(cands.size()) >= max) break;  // Sorted by volume.
  }
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& c) { return a.value > c.value; });
  if (static_cast<int>(cands.size()) > max) cands.resize(static_cast<std::size_t>(max));
}

void apply(const Problem& p, Build& b, int lv, const Cand& c) {
  const Block& bl = p.blocks[c.block];
  const R2 f{c.at.x(), c.at.y(), c.at.x() + bl.size.x(), c.at.y() + bl.size.y()};
  subtract(b, lv, f);
  b.dirty[lv] = 1;
  const int top = level_of(b, b.levels[lv] + bl.size.z());
  b.faces.push_back({f, top});
  b.dirty[top] = 1;
  b.left[bl.kind] -= bl.count();
  b.placed.push_back({c.block, c.at});
  b.volume += bl.volume;
}

/// Complete `b` greedily-randomised with `pol`.
void complete(const Problem& p, Build& b, const Policy& pol, std::mt19937_64& rng, std::vector<Cand>& cands) {
  for (;;) {
    const auto [lv, s] = select_space(p, b, pol);
    if (lv < 0) break;
    candidates(p, b, lv, s, pol, pol.rcl, cands);
    if (cands.empty()) {
      b.dead[lv].push_back(b.spaces[lv][s]);
      continue;
    }
    const std::size_t pick = pol.rcl > 1 ? static_cast<std::size_t>(rng() % cands.size()) : 0;
    apply(p, b, lv, cands[pick]);
  }
}

/// A pilot construction: at each step, each of the best `width` blocks is tried and the
/// packing completed greedily with `rollout`; the block whose completion packs the most
/// volume is placed. The best completion seen is kept in `best_seen`.
template <class OutOfTime>
void pilot(const Problem& p, Build& b, const Policy& pol, const Policy& rollout, int width, std::mt19937_64& rng,
           Build& best_seen, const OutOfTime& out_of_time, std::int64_t& evaluations) {
  start(p, b);
  std::vector<Cand> cands, scratch;
  Build trial;
  for (;;) {
    const auto [lv, s] = select_space(p, b, pol);
    if (lv < 0) break;
    candidates(p, b, lv, s, pol, width, cands);
    if (cands.empty()) {
      b.dead[lv].push_back(b.spaces[lv][s]);
      continue;
    }
    std::size_t pick = 0;
    if (cands.size() > 1 && !out_of_time()) {
      double best_v = -1;
      for (std::size_t c = 0; c < cands.size(); ++c) {
        if (c > 0 && out_of_time()) break;  // Anytime: the best roll-out so far decides.
        trial = b;
        apply(p, trial, lv, cands[c]);
        complete(p, trial, rollout, rng, scratch);
        ++evaluations;
        if (trial.volume > best_seen.volume + 1e-15) best_seen = trial;
        if (trial.volume > best_v + 1e-15) {
          best_v = trial.volume;
          pick = c;
        }
      }
    }
    apply(p, b, lv, cands[pick]);
  }
  if (b.volume > best_seen.volume + 1e-15) best_seen = b;
}

}  // namespace

Plan plan_blocks(const Order& order, const PlannerOptions& options) {
  options.validate();
  const auto t0 = Clock::now();
  const Problem p = make_problem(order, options);
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::mt19937_64 rng(options.seed);
  const std::int64_t budget =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(options.max_generations) * options.population);
  Build b, best;
  std::int64_t evaluations = 0;
  auto out_of_time = [&] { return options.time_limit_s > 0 && elapsed() >= options.time_limit_s; };
  const double full = p.container.prod() - 1e-15;
  std::vector<Cand> cands;
  start(p, best);
  // Greedy variants first, then pilot constructions of doubling width (each width with the
  // four greedy policies) while time and budget last, then GRASP.
  const std::array<Policy, 4> greedy{Policy{1, 0, 0.0}, Policy{1, 1, 0.0}, Policy{1, 0, 0.5}, Policy{1, 1, 0.5}};
  for (const Policy& pol : greedy) {
    start(p, b);
    complete(p, b, pol, rng, cands);
    ++evaluations;
    if (b.volume > best.volume + 1e-15) best = b;
  }
  for (int width = 2; width <= kMaxPilotWidth && best.volume < full && evaluations < budget && !out_of_time(); width *= 2)
    for (const Policy& pol : greedy) {
      if (best.volume >= full || evaluations >= budget || out_of_time()) break;
      pilot(p, b, pol, pol, width, rng, best, [&] { return out_of_time() || evaluations >= budget; }, evaluations);
      if (options.progress)
        options.progress(std::min(1.0, options.time_limit_s > 0 ? elapsed() / options.time_limit_s
                                                                 : static_cast<double>(evaluations) / static_cast<double>(budget)));
    }
  while (best.volume < full && evaluations < budget && !out_of_time()) {
    Policy pol;
    pol.space_rule = static_cast<int>(rng() % 2);
    pol.rcl = 1 + static_cast<int>(rng() % 4);
    pol.fit = (rng() % 2) ? 0.0 : 0.25 * static_cast<double>(1 + rng() % 4);
    start(p, b);
    complete(p, b, pol, rng, cands);
    ++evaluations;
    if (b.volume > best.volume + 1e-15) best = b;
  }
  // The plan: each block's items in a grid, kinds' items in order.
  const int n = static_cast<int>(order.items.size());
  Plan plan;
  plan.placements.resize(n);
  std::vector<int> used(p.kinds.size(), 0);
  std::vector<Aabb> boxes;
  std::vector<int> who;
  for (const Placed& pb : best.placed) {
    const Block& bl = p.blocks[pb.block];
    const Kind& kd = p.kinds[bl.kind];
    const Vec3 a = kd.shapes[bl.shape];
    const Vec3 cell = a + Vec3(p.gap, p.gap, 0.0);
    for (int iz = 0; iz < bl.nz; ++iz)
      for (int iy = 0; iy < bl.ny; ++iy)
        for (int ix = 0; ix < bl.nx; ++ix) {
          const int item = kd.items[static_cast<std::size_t>(used[bl.kind]++)];
          const Vec3 lo = pb.at + Vec3(ix * cell.x() + p.gap, iy * cell.y() + p.gap, iz * cell.z());
          Placement& pl = plan.placements[static_cast<std::size_t>(item)];
          pl.packed = true;
          pl.orientation = kd.orient[bl.shape];
          pl.position = lo + 0.5 * a;
          boxes.push_back(Aabb{lo, lo + a});
          who.push_back(item);
        }
  }
  // Centre the packing's centre of gravity in x/y as far as the walls allow.
  if (options.center_cog && !boxes.empty()) {
    Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
    Vec2 hi = -lo;
    Vec2 g = Vec2::Zero();
    double m = 0;
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      lo = lo.cwiseMin(boxes[k].min.head<2>());
      hi = hi.cwiseMax(boxes[k].max.head<2>());
      const double mk = order.items[static_cast<std::size_t>(who[k])].mass;
      g += mk * boxes[k].centre().head<2>();
      m += mk;
    }
    Vec3 shift = Vec3::Zero();
    if (m > 0) {
      g /= m;
      for (int a = 0; a < 2; ++a)
        shift[a] = std::clamp(0.5 * p.container[a] - g[a], p.gap - lo[a],
                              std::max(p.gap - lo[a], p.container[a] - p.gap - hi[a]));
    }
    if (options.accept && shift != Vec3::Zero())
      for (std::size_t k = 0; k < boxes.size(); ++k)
        if (!options.accept(who[k], Aabb{boxes[k].min + shift, boxes[k].max + shift})) {
          shift = Vec3::Zero();
          break;
        }
    for (int item : who) plan.placements[static_cast<std::size_t>(item)].position += shift;
  }
  for (int i = 0; i < n; ++i) {
    Placement& pl = plan.placements[static_cast<std::size_t>(i)];
    if (pl.packed) continue;
    bool fits = false;
    for (const Kind& kd : p.kinds)
      if (std::find(kd.items.begin(), kd.items.end(), i) != kd.items.end()) fits = !kd.shapes.empty();
    pl.reason = fits ? "no room left: the most packed volume leaves it out (container loading)"
                     : "does not fit the container in any allowed orientation";
  }
  plan.sequence = bottom_up_sequence(order, plan);
  plan.summary.planner = "robopack";
  plan.summary.seed = options.seed;
  plan.summary.iterations = evaluations;
  plan.summary.evaluations = evaluations;
  plan.summary.success = true;
  plan.summary.message = "blocks: packed " + std::to_string(plan.packed_count()) + " of " + std::to_string(n) +
                         " items, utilisation " + std::to_string(best.volume / p.container.prod()) + ", " +
                         std::to_string(evaluations) + " constructions";
  plan.summary.time_s = elapsed();
  if (options.progress) options.progress(1.0);
  return plan;
}

}  // namespace robopack::arrange
