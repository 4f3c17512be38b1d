#include "robopack/arrange/pso.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace robopack::arrange {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const char* field, const std::string& what, double value) {
  if (!ok) throw Error(std::string("pso.") + field + ": " + what + ", got " + num(value));
}

bool finite(double v) { return std::isfinite(v); }

/// The paper's Eq. 2 overlap length of two centred intervals (as paper_overlap_length()).
inline double ol_paper(double ci, double li, double cj, double lj) {
  const double d = std::abs(ci - cj);
  if (d >= 0.5 * (li + lj)) return 0.0;
  if (d < 0.5 * std::abs(li - lj)) return std::min(li, lj);
  return 0.5 * (li + lj) - d;
}

/// Length of the intersection of two intervals (as interval_overlap()).
inline double ol_interval(double a_lo, double a_hi, double b_lo, double b_hi) {
  return std::max(0.0, std::min(a_hi, b_hi) - std::max(a_lo, b_lo));
}

inline bool test_bit(const std::uint64_t* bits, int i) { return (bits[i >> 6] >> (i & 63)) & 1U; }
inline void set_bit(std::uint64_t* bits, int i) { bits[i >> 6] |= std::uint64_t{1} << (i & 63); }

}  // namespace

void PsoOptions::validate() const {
  require(particles >= 2, "particles", "must be >= 2", particles);
  require(iterations >= 1, "iterations", "must be >= 1", iterations);
  require(finite(time_limit_s) && time_limit_s >= 0, "time_limit_s", "must be >= 0 (0: no limit)",
          time_limit_s);
  require(finite(inertia) && inertia >= 0 && inertia < 1, "inertia", "must be in [0, 1)", inertia);
  require(finite(cognitive) && cognitive >= 0, "cognitive", "must be >= 0", cognitive);
  require(finite(social) && social >= 0, "social", "must be >= 0", social);
  require(finite(max_velocity) && max_velocity > 0 && max_velocity <= 1, "max_velocity",
          "must be in (0, 1]", max_velocity);
  require(stall_iterations >= 0, "stall_iterations", "must be >= 0 (0: never restart)",
          stall_iterations);
  require(finite(overlap_tolerance) && overlap_tolerance >= 0, "overlap_tolerance", "must be >= 0",
          overlap_tolerance);
  require(finite(metrics.contact_tolerance) && metrics.contact_tolerance >= 0,
          "metrics.contact_tolerance", "must be >= 0", metrics.contact_tolerance);
  require(finite(metrics.min_overlap) && metrics.min_overlap >= 0, "metrics.min_overlap",
          "must be >= 0", metrics.min_overlap);
  const PaperConstants& p = metrics.paper;
  require(finite(p.eps_overlap) && p.eps_overlap > 0, "metrics.paper.eps_overlap", "must be > 0",
          p.eps_overlap);
  require(finite(p.eps_cog) && p.eps_cog > 0, "metrics.paper.eps_cog", "must be > 0", p.eps_cog);
  require(finite(p.eps_contact) && p.eps_contact > 0, "metrics.paper.eps_contact", "must be > 0",
          p.eps_contact);
  require(finite(p.eps_type) && p.eps_type > 0, "metrics.paper.eps_type", "must be > 0", p.eps_type);
  require(finite(p.w_overlap) && p.w_overlap >= 0, "metrics.paper.w_overlap", "must be >= 0",
          p.w_overlap);
  require(finite(p.w_cog) && p.w_cog >= 0, "metrics.paper.w_cog", "must be >= 0", p.w_cog);
  require(finite(p.w_contact) && p.w_contact >= 0, "metrics.paper.w_contact", "must be >= 0",
          p.w_contact);
  require(finite(p.w_type) && p.w_type >= 0, "metrics.paper.w_type", "must be >= 0", p.w_type);
}

// ---------------------------------------------------------------------------------------
// PaperObjective

PaperObjective::PaperObjective(const Order& order, const MetricsOptions& options,
                               bool contact_and_type)
    : n_(static_cast<int>(order.items.size())),
      words_(std::max(1, (static_cast<int>(order.items.size()) + 63) / 64)),
      floor_centre_(order.container.floor_centre()),
      options_(options),
      contact_and_type_(contact_and_type) {
  for (const Item& it : order.items) {
    size_.push_back(it.size);
    mass_.push_back(it.mass);
    total_mass_ += it.mass;
  }
  for (const Rule& r : order.rules) {
    RuleData d{r.relation, r.penalty, r.margin, std::vector<std::uint64_t>(words_, 0),
               std::vector<std::uint64_t>(words_, 0)};
    for (int i = 0; i < n_; ++i) {
      const TypeSet t = normalized_types(order.items[i].types);
      if (t.intersects(r.subject)) set_bit(d.subject.data(), i);
      if (t.intersects(r.object)) set_bit(d.object.data(), i);
    }
    if (r.relation == Relation::Above || r.relation == Relation::Below) need_stack_ = true;
    rules_.push_back(std::move(d));
  }
}

PaperObjective::Workspace PaperObjective::make_workspace() const {
  Workspace ws;
  ws.lo.assign(3 * static_cast<std::size_t>(n_), 0.0);
  ws.hi.assign(3 * static_cast<std::size_t>(n_), 0.0);
  ws.words = words_;
  ws.up.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(words_), 0);
  return ws;
}

PaperTerms PaperObjective::evaluate(std::span<const Vec3> centres,
                                    std::span<const Orientation> orientations, Workspace& ws,
                                    bool all_terms) const {
  const int n = n_;
  if (static_cast<int>(centres.size()) != n || static_cast<int>(orientations.size()) != n ||
      static_cast<int>(ws.lo.size()) != 3 * n || ws.words != words_)
    throw Error("PaperObjective::evaluate: centres, orientations or workspace do not match the " +
                std::to_string(n) + " items of the order");
  const PaperConstants& k = options_.paper;
  const double tol = options_.contact_tolerance;
  const double min_ol = options_.min_overlap;
  double* lo = ws.lo.data();
  double* hi = ws.hi.data();

  // Boxes (the same arithmetic as Aabb::from_centre, so comparisons agree bit for bit).
  for (int i = 0; i < n; ++i) {
    const Vec3 s = oriented_size(size_[i], orientations[i]);
    for (int a = 0; a < 3; ++a) {
      lo[3 * i + a] = centres[i][a] - 0.5 * s[a];
      hi[3 * i + a] = centres[i][a] + 0.5 * s[a];
    }
  }

  PaperTerms t;
  // V_overlap: Σ_{i<j} ol_x·ol_y·ol_z (Eq. 2).
  for (int i = 0; i < n; ++i) {
    const Vec3& ci = centres[i];
    const double* li_lo = lo + 3 * i;
    const double* li_hi = hi + 3 * i;
    for (int j = i + 1; j < n; ++j) {
      const double* lj_lo = lo + 3 * j;
      const double* lj_hi = hi + 3 * j;
      // Quick reject on disjoint boxes before the paper's formula.
      if (li_hi[0] <= lj_lo[0] || lj_hi[0] <= li_lo[0] || li_hi[1] <= lj_lo[1] ||
          lj_hi[1] <= li_lo[1] || li_hi[2] <= lj_lo[2] || lj_hi[2] <= li_lo[2])
        continue;
      const Vec3& cj = centres[j];
      // An overlap length up to min_overlap counts as touching (metrics.hpp [choice]).
      const double ox = ol_paper(ci.x(), li_hi[0] - li_lo[0], cj.x(), lj_hi[0] - lj_lo[0]);
      if (ox <= min_ol) continue;
      const double oy = ol_paper(ci.y(), li_hi[1] - li_lo[1], cj.y(), lj_hi[1] - lj_lo[1]);
      if (oy <= min_ol) continue;
      const double oz = ol_paper(ci.z(), li_hi[2] - li_lo[2], cj.z(), lj_hi[2] - lj_lo[2]);
      if (oz <= min_ol) continue;
      t.v_overlap += ox * oy * oz;
    }
  }

  // d_COG: ‖G − C‖, G the mass-weighted mean of the centres (C when there is no mass).
  Vec3 g = floor_centre_;
  if (n > 0 && total_mass_ > 0) {
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < n; ++i) sum += mass_[i] * centres[i];
    g = sum / total_mass_;
  }
  t.d_cog = (g - floor_centre_).norm();

  const bool do_rest = all_terms || contact_and_type_;
  if (do_rest) {
    // S_contact: single best supporter per item.
    for (int i = 0; i < n; ++i) {
      const double base = (hi[3 * i] - lo[3 * i]) * (hi[3 * i + 1] - lo[3 * i + 1]);
      const double bottom = lo[3 * i + 2];
      if (std::abs(bottom) <= tol) continue;  // on the floor: s_i = 0
      // Supporters: bottom within the tolerance of their top, footprints overlapping by
      // more than min_overlap along x and y (as metrics.cpp); the largest ol_x·ol_y counts.
      double best = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i || std::abs(bottom - hi[3 * j + 2]) > tol) continue;
        const double ox = ol_interval(lo[3 * i], hi[3 * i], lo[3 * j], hi[3 * j]);
        const double oy = ol_interval(lo[3 * i + 1], hi[3 * i + 1], lo[3 * j + 1], hi[3 * j + 1]);
        if (ox > min_ol && oy > min_ol) best = std::max(best, ox * oy);
      }
      t.s_contact += std::max(0.0, base - best);
    }

    // C: rule penalties, once per (rule, subject item).
    auto fp_overlap = [&](int i, int j) {
      return ol_interval(lo[3 * i], hi[3 * i], lo[3 * j], hi[3 * j]) > min_ol &&
             ol_interval(lo[3 * i + 1], hi[3 * i + 1], lo[3 * j + 1], hi[3 * j + 1]) > min_ol;
    };
    // rests_on(i, j): the bottom of i touches the top of j, footprints overlapping.
    auto rests_on = [&](int i, int j) {
      return std::abs(lo[3 * i + 2] - hi[3 * j + 2]) <= tol && fp_overlap(j, i);
    };
    const int w = words_;
    std::uint64_t* up = ws.up.data();
    if (need_stack_ && !rules_.empty()) {
      // Directly above: up[i] ∋ j when j's bottom is at or above i's top (within the
      // tolerance) and their footprints overlap; then the transitive closure (Warshall).
      std::fill(ws.up.begin(), ws.up.end(), 0);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          if (j != i && lo[3 * j + 2] >= hi[3 * i + 2] - tol && fp_overlap(i, j))
            set_bit(up + static_cast<std::ptrdiff_t>(i) * w, j);
      for (int m = 0; m < n; ++m) {
        const std::uint64_t* um = up + static_cast<std::ptrdiff_t>(m) * w;
        for (int i = 0; i < n; ++i) {
          std::uint64_t* ui = up + static_cast<std::ptrdiff_t>(i) * w;
          if (!test_bit(ui, m)) continue;
          for (int q = 0; q < w; ++q) ui[q] |= um[q];
        }
      }
    }
    for (const RuleData& r : rules_) {
      const std::uint64_t* subj = r.subject.data();
      const std::uint64_t* obj = r.object.data();
      for (int i = 0; i < n; ++i) {
        if (!test_bit(subj, i)) continue;
        bool broken = false;
        switch (r.relation) {
          case Relation::Above: {
            const std::uint64_t* ui = up + static_cast<std::ptrdiff_t>(i) * w;
            for (int q = 0; q < w && !broken; ++q) {
              std::uint64_t m = ui[q] & obj[q];
              if (q == (i >> 6)) m &= ~(std::uint64_t{1} << (i & 63));
              broken = m != 0;
            }
            break;
          }
          case Relation::Below:
            for (int j = 0; j < n && !broken; ++j)
              broken = j != i && test_bit(obj, j) &&
                       test_bit(up + static_cast<std::ptrdiff_t>(j) * w, i);
            break;
          case Relation::OnTopOf:
            for (int j = 0; j < n && !broken; ++j)
              broken = j != i && test_bit(obj, j) && rests_on(j, i);
            break;
          case Relation::Under:
            for (int j = 0; j < n && !broken; ++j)
              broken = j != i && test_bit(obj, j) && rests_on(i, j);
            break;
          case Relation::Around:
            for (int j = 0; j < n && !broken; ++j) {
              if (j == i || !test_bit(obj, j)) continue;
              bool all = true;
              for (int a = 0; a < 3 && all; ++a)
                all = ol_interval(lo[3 * i + a] - r.margin, hi[3 * i + a] + r.margin,
                                  lo[3 * j + a] - r.margin, hi[3 * j + a] + r.margin) > min_ol;
              broken = all;
            }
            break;
        }
        if (broken) t.c += r.penalty;
      }
    }
  }

  t.f_overlap = 1.0 / (t.v_overlap + k.eps_overlap);
  t.f_cog = 1.0 / (t.d_cog + k.eps_cog);
  if (do_rest) {
    t.f_contact = 1.0 / (t.s_contact + k.eps_contact);
    t.f_type = 1.0 / (t.c + k.eps_type);
  }
  t.f = k.w_overlap * t.f_overlap + k.w_cog * t.f_cog;
  if (contact_and_type_) t.f += k.w_contact * t.f_contact + k.w_type * t.f_type;
  return t;
}

// ---------------------------------------------------------------------------------------
// plan_pso

namespace {

/// Decodes a particle (4 coordinates in [0, 1] per item) into centres and orientations.
struct Decoder {
  Vec3 container;
  std::vector<Vec3> size;                       ///< Own sizes.
  std::vector<std::vector<Orientation>> allowed;  ///< Allowed orientations that fit.

  void operator()(const double* x, std::vector<Vec3>& centres,
                  std::vector<Orientation>& orient) const {
    const int n = static_cast<int>(size.size());
    for (int i = 0; i < n; ++i) {
      const double* xi = x + 4 * i;
      const auto& al = allowed[i];
      const int k = static_cast<int>(al.size());
      const int idx = std::min(k - 1, static_cast<int>(xi[3] * k));
      orient[i] = al[idx];
      const Vec3 s = oriented_size(size[i], orient[i]);
      for (int a = 0; a < 3; ++a)
        centres[i][a] = 0.5 * s[a] + xi[a] * std::max(0.0, container[a] - s[a]);
    }
  }
};

}  // namespace

Plan plan_pso(const Order& order, const PsoOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(order.items.size());

  Plan plan;
  plan.summary.planner = options.compared ? "pso-compared" : "pso";
  plan.summary.seed = options.seed;
  plan.placements.resize(order.items.size());

  // The orientations each item may take: allowed by the order and fitting the container.
  Decoder decode{order.container.size, {}, {}};
  for (int i = 0; i < n; ++i) {
    const Item& it = order.items[i];
    decode.size.push_back(it.size);
    std::vector<Orientation> al;
    for (Orientation o : kAllOrientations)
      if (it.orientations.contains(o) &&
          (oriented_size(it.size, o).array() <= order.container.size.array() + 1e-12).all())
        al.push_back(o);
    if (al.empty())
      throw Error("order.items[" + std::to_string(i) + "] ('" + it.id +
                  "'): fits the container in none of its allowed orientations");
    decode.allowed.push_back(std::move(al));
  }
  if (n == 0) {
    plan.summary.message = "empty order";
    if (options.progress) options.progress(1.0);
    return plan;
  }

  const PaperObjective objective(order, options.metrics, !options.compared);
  PaperObjective::Workspace ws = objective.make_workspace();
  std::vector<Vec3> centres(n, Vec3::Zero());
  std::vector<Orientation> orient(n, Orientation::WDH);

  const int dim = 4 * n;
  const int np = options.particles;
  const std::size_t total = static_cast<std::size_t>(np) * static_cast<std::size_t>(dim);
  std::vector<double> x(total), v(total), pbest(total), best_ever(dim);
  std::vector<double> pbest_f(np), gbest(dim);
  double gbest_f = -1.0, best_ever_f = -1.0;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::int64_t evaluations = 0;
  const double vmax = options.max_velocity;

  auto fitness = [&](const double* p) {
    decode(p, centres, orient);
    ++evaluations;
    return objective.evaluate(centres, orient, ws, false).f;
  };
  // (Re)initialise the swarm: uniform positions, SPSO-2007 velocities (U(0,1) − x) / 2.
  auto init_swarm = [&] {
    gbest_f = -1.0;
    for (int p = 0; p < np; ++p) {
      double* xp = x.data() + static_cast<std::size_t>(p) * dim;
      double* vp = v.data() + static_cast<std::size_t>(p) * dim;
      for (int d = 0; d < dim; ++d) {
        xp[d] = unit(rng);
        vp[d] = std::clamp(0.5 * (unit(rng) - xp[d]), -vmax, vmax);
      }
      std::copy(xp, xp + dim, pbest.data() + static_cast<std::size_t>(p) * dim);
      pbest_f[p] = fitness(xp);
      if (pbest_f[p] > gbest_f) {
        gbest_f = pbest_f[p];
        std::copy(xp, xp + dim, gbest.begin());
      }
    }
    if (gbest_f > best_ever_f) {
      best_ever_f = gbest_f;
      best_ever = gbest;
    }
  };
  init_swarm();

  const double w = options.inertia, c1 = options.cognitive, c2 = options.social;
  const int report_every = std::max(1, options.iterations / 100);
  int it = 0, stall = 0, restarts = 0;
  bool timed_out = false;
  for (; it < options.iterations; ++it) {
    if (options.time_limit_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >=
            options.time_limit_s) {
      timed_out = true;
      break;
    }
    // Move every particle (synchronous global-best PSO), then update the bests.
    const double before = gbest_f;
    for (int p = 0; p < np; ++p) {
      double* xp = x.data() + static_cast<std::size_t>(p) * dim;
      double* vp = v.data() + static_cast<std::size_t>(p) * dim;
      const double* bp = pbest.data() + static_cast<std::size_t>(p) * dim;
      for (int d = 0; d < dim; ++d) {
        const double r1 = unit(rng), r2 = unit(rng);
        double vd = w * vp[d] + c1 * r1 * (bp[d] - xp[d]) + c2 * r2 * (gbest[d] - xp[d]);
        vd = std::clamp(vd, -vmax, vmax);
        double xd = xp[d] + vd;
        if (xd < 0.0) { xd = 0.0; vd = 0.0; }  // absorbing walls
        if (xd > 1.0) { xd = 1.0; vd = 0.0; }
        xp[d] = xd;
        vp[d] = vd;
      }
    }
    for (int p = 0; p < np; ++p) {
      const double* xp = x.data() + static_cast<std::size_t>(p) * dim;
      const double f = fitness(xp);
      if (f > pbest_f[p]) {
        pbest_f[p] = f;
        std::copy(xp, xp + dim, pbest.data() + static_cast<std::size_t>(p) * dim);
      }
    }
    for (int p = 0; p < np; ++p)
      if (pbest_f[p] > gbest_f) {
        gbest_f = pbest_f[p];
        const double* bp = pbest.data() + static_cast<std::size_t>(p) * dim;
        std::copy(bp, bp + dim, gbest.begin());
      }
    if (gbest_f > best_ever_f) {
      best_ever_f = gbest_f;
      best_ever = gbest;
    }
    // Restart on stagnation (optional): relative improvement below 1e-12 counts as none.
    stall = gbest_f > before * (1.0 + 1e-12) ? 0 : stall + 1;
    if (options.stall_iterations > 0 && stall >= options.stall_iterations &&
        it + 1 < options.iterations) {
      init_swarm();
      stall = 0;
      ++restarts;
    }
    if (options.progress && (it + 1) % report_every == 0)
      options.progress(static_cast<double>(it + 1) / options.iterations);
  }

  // The best arrangement found.
  decode(best_ever.data(), centres, orient);
  for (int i = 0; i < n; ++i) {
    Placement& pl = plan.placements[i];
    pl.packed = true;
    pl.position = centres[i];
    pl.orientation = orient[i];
  }
  plan.sequence = bottom_up_sequence(order, plan);
  const PaperTerms terms = objective.evaluate(centres, orient, ws, true);

  PlannerSummary& s = plan.summary;
  s.iterations = it;
  s.evaluations = evaluations;
  s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream msg;
  msg << "F = " << terms.f << ", V_overlap = " << terms.v_overlap << " m^3, d_COG = " << terms.d_cog
      << " m, S_contact = " << terms.s_contact << " m^2, C = " << terms.c << "; " << it
      << " iterations, " << restarts << " restarts" << (timed_out ? ", stopped by the time limit" : "");
  if (terms.v_overlap > options.overlap_tolerance) {
    s.success = false;
    s.message = "items overlap: V_overlap = " + num(terms.v_overlap) + " m^3 > tolerance " +
                num(options.overlap_tolerance) + " m^3 (the paper rejects such results); " +
                msg.str();
  } else {
    s.success = true;
    s.message = msg.str();
  }
  if (options.progress) options.progress(1.0);
  return plan;
}

}  // namespace robopack::arrange
