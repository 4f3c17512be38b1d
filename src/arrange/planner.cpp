// robopack's arrangement planner: a biased random-key genetic algorithm over item order,
// preferred orientation and centre attraction, a local search on the best chromosome, and the
// plan from the best arrangement. The layers below it: planner_internal.hpp (the problem,
// problem.cpp; decoding a chromosome by drop placement and scoring, placement.cpp; regrouping
// and bracing the best arrangement, improve.cpp). See planner.hpp and docs/planner.md.
#include "robopack/arrange/planner.hpp"

#include "planner_internal.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace robopack::arrange {

using namespace detail;

namespace {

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

// The key search of one plan_robopack() call: the BRKGA population and the best chromosome
// so far, with the work done and the time budget.
struct Search {
  Search(const Problem& problem, const PlannerOptions& o, Clock::time_point start)
      : p(problem), options(o), t0(start), nkeys(2 * static_cast<std::size_t>(problem.n) + 2), rng(o.seed) {}
  const Problem& p;
  const PlannerOptions& options;
  Clock::time_point t0;
  std::size_t nkeys;  // Keys: n for the order, n for the preferred shapes, 2 for the score weights.
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u{0.0, 1.0};
  State st;
  std::int64_t evaluations = 0;
  std::int64_t generation = 0;
  std::vector<std::vector<double>> pop;
  std::vector<Cost> cost;
  std::vector<double> best_keys;
  Cost best_cost;

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  bool out_of_time() const { return options.time_limit_s > 0 && elapsed() >= options.time_limit_s; }
  // The tipping risk is not part of "perfect": on the paper order it rarely reaches 0 and
  // running every generation for it costs 30x the time for no measured gain in physics.
  bool perfect() const { return best_cost.primary < 1e-12 && best_cost.penalty < 1e-12; }
  // The best leaves out an item that fits the box in some allowed orientation (PackAll).
  bool items_left() const {
    return options.goal == PlannerGoal::PackAll &&
           static_cast<int>(std::floor(best_cost.primary + 1e-9)) > p.unplaceable;
  }
};

// Initial population: classic sort orders (with and without centre attraction), the rest
// random; each decoded.
void initial_population(Search& s, const Order& order) {
  const int P = s.options.population;
  for (const auto& o : seed_orders(order)) {
    if (static_cast<int>(s.pop.size()) >= P) break;
    s.pop.push_back(keys_from_order(s.p, o, 0.0, 0.3));
    if (static_cast<int>(s.pop.size()) < P) s.pop.push_back(keys_from_order(s.p, o, 0.3, 0.6));
  }
  while (static_cast<int>(s.pop.size()) < P) {
    std::vector<double> k(s.nkeys);
    for (double& x : k) x = s.u(s.rng);
    s.pop.push_back(std::move(k));
  }
  s.cost.assign(static_cast<std::size_t>(P), Cost{});
  s.best_keys = s.pop[0];
  bool have_best = false;
  for (int i = 0; i < P; ++i) {
    if (i > 0 && s.out_of_time()) {
      s.pop.resize(i);
      s.cost.resize(i);
      break;
    }
    s.cost[i] = decode(s.p, s.st, s.pop[i]);
    ++s.evaluations;
    if (!have_best || s.cost[i].better_than(s.best_cost)) {
      s.best_cost = s.cost[i];
      s.best_keys = s.pop[i];
      have_best = true;
    }
  }
}

// BRKGA generations: the elite kept, children of an elite and another parent, mutants.
void evolve(Search& s) {
  const PlannerOptions& options = s.options;
  const int P = options.population;
  const int pe = std::max(1, static_cast<int>(std::lround(options.elite_fraction * P)));
  const int pm = static_cast<int>(std::lround(options.mutant_fraction * P));
  int stall = 0;
  std::int64_t perfect_at = -1;  // The generation at whose start the best was first perfect.
  std::vector<int> rank(P);
  // Past max_generations only while an item that fits the box is left out (unpacked_generations).
  while (static_cast<int>(s.pop.size()) == P && !s.out_of_time() &&
         (s.generation < options.max_generations ||
          (s.generation < options.unpacked_generations && s.items_left()))) {
    if (s.perfect() && stall >= options.stall_generations) break;
    // Once perfect, the tipping risk in the secondary cost keeps improving by small steps
    // that restart the stall counter: with the tipping check on, at most perfect_generations
    // more generations.
    if (s.perfect() && perfect_at < 0) perfect_at = s.generation;
    if (s.p.tip_ratio > 0 && s.perfect() && s.generation - perfect_at >= options.perfect_generations) break;
    if (options.goal == PlannerGoal::MaxVolume && stall >= 4 * options.stall_generations) break;
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return s.cost[a].better_than(s.cost[b]); });
    std::vector<std::vector<double>> next;
    std::vector<Cost> next_cost;
    next.reserve(P);
    for (int e = 0; e < pe; ++e) {
      next.push_back(s.pop[rank[e]]);
      next_cost.push_back(s.cost[rank[e]]);
    }
    const Cost before = s.best_cost;
    bool stopped = false;
    while (static_cast<int>(next.size()) < P) {
      std::vector<double> child(s.nkeys);
      if (static_cast<int>(next.size()) >= P - pm) {
        for (double& x : child) x = s.u(s.rng);
      } else {
        const auto& elite = s.pop[rank[static_cast<std::size_t>(s.u(s.rng) * pe) % pe]];
        const auto& other = s.pop[rank[pe + static_cast<std::size_t>(s.u(s.rng) * (P - pe)) % (P - pe)]];
        for (std::size_t g = 0; g < s.nkeys; ++g) child[g] = s.u(s.rng) < options.elite_bias ? elite[g] : other[g];
      }
      if (s.out_of_time()) {
        stopped = true;
        break;
      }
      const Cost c = decode(s.p, s.st, child);
      ++s.evaluations;
      if (c.better_than(s.best_cost)) {
        s.best_cost = c;
        s.best_keys = child;
      }
      next.push_back(std::move(child));
      next_cost.push_back(c);
    }
    ++s.generation;
    stall = before.better_than(s.best_cost) || s.best_cost.better_than(before) ? 0 : stall + 1;
    if (stopped) break;
    s.pop = std::move(next);
    s.cost = std::move(next_cost);
    if (options.progress) {
      double f = static_cast<double>(s.generation) / std::max(1, options.max_generations);
      if (options.time_limit_s > 0) f = std::max(f, s.elapsed() / options.time_limit_s);
      options.progress(std::min(1.0, f));
    }
  }
}

// Local search on the best chromosome: swap the order keys of two items, or move an item's
// preferred shape; keep any improvement (first improvement, pass after pass). While the
// best plan still leaves items out or breaks soft rules, at most max_local_moves decodes;
// then polishing, at most polish_moves decodes on the secondary cost (COG, fill height,
// unsupported area, tipping), which also tries other centre-attraction weights first.
void local_search(Search& s, std::int64_t budget, bool polishing) {
  const int n = s.p.n;
  std::int64_t moves = 0;
  bool improved = true;
  // Polishing weighs the COG offset more (with the tipping check on, the tipping risk
  // outweighs it in the secondary cost) but never takes a move that raises the tipping risk:
  // a centred COG pulls items off the walls that hold them (measured, docs/planner.md).
  const double extra = polishing ? kPolishOffsetWeight : 0.0;
  auto try_keys = [&](std::vector<double>&& k) {
    const Cost c = decode(s.p, s.st, k);
    ++s.evaluations;
    ++moves;
    Cost ce = c, be = s.best_cost;
    ce.secondary += extra * c.offset;
    be.secondary += extra * s.best_cost.offset;
    if (ce.better_than(be) && (!polishing || c.tip <= s.best_cost.tip + 1e-9)) {
      s.best_cost = c;
      s.best_keys = std::move(k);
      improved = true;
    }
  };
  while (improved && (polishing || !s.perfect()) && moves < budget && !s.out_of_time()) {
    improved = false;
    if (polishing)
      for (double w : kPolishCentre) {
        if (improved || moves >= budget || s.out_of_time()) break;
        if (std::abs(s.best_keys[2 * static_cast<std::size_t>(n)] - w) < 1e-12) continue;
        std::vector<double> k = s.best_keys;
        k[2 * static_cast<std::size_t>(n)] = w;
        try_keys(std::move(k));
      }
    for (int a = 0; a < n && !improved && moves < budget; ++a) {
      if (s.p.is_fixed[a]) continue;  // Its keys decide nothing.
      for (int b = a + 1; b <= n && !improved && moves < budget; ++b) {
        if (s.out_of_time()) break;
        if (b < n && s.p.is_fixed[b]) continue;
        std::vector<double> k = s.best_keys;
        if (b < n) {
          std::swap(k[a], k[b]);
        } else {
          k[n + a] = std::fmod(k[n + a] + 1.0 / static_cast<double>(std::max<std::size_t>(1, s.p.shapes[a].size())), 1.0);
        }
        try_keys(std::move(k));
      }
    }
  }
}

// The centring shift of the arrangement in st (PlannerOptions::center_cog), none when the
// placement filter rejects an item shifted.
Vec2 final_shift(const Problem& p, const State& st, const PlannerOptions& options) {
  Vec2 shift = options.center_cog ? centring_shift(p, st) : Vec2::Zero();
  if (options.accept && shift != Vec2::Zero()) {
    const Vec3 s3(shift.x(), shift.y(), 0.0);
    for (int j : st.placed)
      if (!options.accept(j, Aabb{st.box[j].min + s3, st.box[j].max + s3})) {
        shift = Vec2::Zero();
        break;
      }
  }
  return shift;
}

// The plan's placements from the arrangement in st, shifted; an item left out gets the reason
// of the furthest check it reached.
std::vector<Placement> placements(const Order& order, const Problem& p, const State& st, const Vec2& shift) {
  const int n = p.n;
  std::vector<Placement> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Placement& pl = out[i];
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
        pl.reason = "no free position with at least " + std::to_string(static_cast<int>(std::lround(100 * p.min_support[i]))) +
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
  return out;
}

}  // namespace

Plan plan_robopack(const Order& order, const PlannerOptions& options) {
  options.validate();
  if (options.side_grasp_access) return plan_robopack(order, with_side_grasp_access(options, order));
  const auto t0 = Clock::now();
  const Problem p = make_problem(order, options);
  if (options.goal == PlannerGoal::MaxVolume &&
      std::none_of(p.rule_active.begin(), p.rule_active.end(), [](std::uint8_t a) { return a != 0; }))
    return plan_blocks(order, options);
  return search_plan(order, options, p, t0);
}

namespace detail {

Plan search_plan(const Order& order, const PlannerOptions& options, const Problem& p, Clock::time_point t0) {
  Search s(p, options, t0);
  initial_population(s, order);
  evolve(s);
  if (!s.perfect()) local_search(s, options.max_local_moves, false);
  if (s.perfect()) local_search(s, options.polish_moves, true);

  // The best arrangement, regrouped, centred, with its reasons and packing order. Fixed items
  // pin the arrangement where it is.
  const bool fixed = !p.fixed.empty();
  State& st = s.st;
  Cost final_cost = decode(p, st, s.best_keys);
  if (options.regroup && !fixed) regroup(p, st, final_cost);
  if (!fixed) brace(p, st, final_cost);
  const Vec2 shift = fixed ? Vec2::Zero() : final_shift(p, st, options);
  Plan plan;
  plan.placements = placements(order, p, st, shift);
  plan.sequence = bottom_up_sequence(order, plan);
  plan.summary.planner = "robopack";
  plan.summary.seed = options.seed;
  plan.summary.iterations = s.generation;
  plan.summary.evaluations = s.evaluations;
  plan.summary.success = true;
  plan.summary.message = "packed " + std::to_string(plan.packed_count()) + " of " + std::to_string(p.n) +
                         " items" + (fixed ? " (" + std::to_string(p.fixed.size()) + " fixed)" : std::string()) +
                         ", soft-rule penalty " + std::to_string(st.penalty) + ", " +
                         std::to_string(s.generation) + " generations";
  plan.summary.time_s = s.elapsed();
  if (options.progress) options.progress(1.0);
  return plan;
}

}  // namespace detail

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
  // Items left without an allowed orientation (e.g. by the cup filter) no box can take.
  const int wanted = order.orientable_count();
  BoxChoice choice;
  for (int k : idx) {
    if (sizes[k].prod() < order.items_volume()) continue;
    Order o = order;
    o.container.size = sizes[k];
    Plan plan = plan_robopack(o, options);
    if (plan.packed_count() == wanted) {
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

