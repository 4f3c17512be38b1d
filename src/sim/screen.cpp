#include "robopack/sim/screen.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <random>
#include <set>
#include <utility>

namespace robopack::sim {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Half width over COM height of a box of `size` (container axes) standing on its base.
double stability_ratio(const Vec3& size) { return std::min(size.x(), size.y()) / size.z(); }

/// Signed overlap of two boxes along horizontal axis `a` (negative: the gap between them) [m].
double overlap_along(const Aabb& p, const Aabb& q, int a) {
  return std::min(p.max(a), q.max(a)) - std::max(p.min(a), q.min(a));
}

/// Whether `upper` stands on `lower`: `lower`'s top within `support_gap` of `upper`'s bottom,
/// the footprints overlapping (feedback_items() and draw_sizes() share this).
bool stands_on(const Aabb& upper, const Aabb& lower, double support_gap) {
  return std::abs(lower.max.z() - upper.min.z()) <= support_gap && overlap_along(upper, lower, 0) > 0 &&
         overlap_along(upper, lower, 1) > 0;
}

/// `execution` on the items of `rating` (see with_executions()): the execution's totals, the
/// rating's items and count of items checked.
VerifyResult aligned_to(const VerifyResult& rating, const VerifyResult& execution) {
  VerifyResult a = execution;
  a.items = rating.items;
  a.items_checked = rating.items_checked;
  for (ItemCheck& c : a.items) {
    const auto it = std::find_if(execution.items.begin(), execution.items.end(),
                                 [&](const ItemCheck& o) { return o.order_index == c.order_index; });
    if (it == execution.items.end()) {
      c.within_tolerance = c.settled_within_tolerance = false;
      continue;
    }
    // Everything the execution measured; the item's id and planned position stay the rating's.
    const ItemCheck rated = c;
    c = *it;
    c.id = rated.id;
    c.planned_position = rated.planned_position;
  }
  count_item_totals(a);
  return a;
}

}  // namespace

void ScreenOptions::validate() const {
  if (seeds < 1) throw Error("ScreenOptions::seeds: must be >= 1, got " + std::to_string(seeds));
  if (variants < 1) throw Error("ScreenOptions::variants: must be >= 1, got " + std::to_string(variants));
  if (feedback_rounds < 0)
    throw Error("ScreenOptions::feedback_rounds: must be >= 0, got " + std::to_string(feedback_rounds));
  if (!(stable_ratio > 0) || !std::isfinite(stable_ratio))
    throw Error("ScreenOptions::stable_ratio: must be a finite number > 0");
  if (!(support_gap >= 0) || !std::isfinite(support_gap))
    throw Error("ScreenOptions::support_gap: must be a finite number >= 0 [m]");
  if (!(neighbour_gap >= 0) || !std::isfinite(neighbour_gap))
    throw Error("ScreenOptions::neighbour_gap: must be a finite number >= 0 [m]");
  for (std::size_t k = 0; k < rating_release_gaps.size(); ++k)
    if (!(rating_release_gaps[k] >= 0) || !std::isfinite(rating_release_gaps[k]))
      throw Error("ScreenOptions::rating_release_gaps[" + std::to_string(k) + "]: must be a finite number >= 0 [m], got " +
                  std::to_string(rating_release_gaps[k]));
  if (rating_size_samples < 0)
    throw Error("ScreenOptions::rating_size_samples: must be >= 0, got " + std::to_string(rating_size_samples));
  if (!(rating_size_noise >= 0) || !std::isfinite(rating_size_noise))
    throw Error("ScreenOptions::rating_size_noise: must be a finite number >= 0 [m], got " +
                std::to_string(rating_size_noise));
  if (!(rating_margin >= 0) || !std::isfinite(rating_margin))
    throw Error("ScreenOptions::rating_margin: must be a finite number >= 0 [m], got " + std::to_string(rating_margin));
  verify.validate();
}

SizeDraw draw_sizes(const Order& order, const Plan& plan, double sigma, std::uint64_t seed, double support_gap) {
  SizeDraw d{order, plan};
  if (sigma > 0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> draw(0.0, sigma);
    for (Item& item : d.order.items)
      for (int a = 0; a < 3; ++a) item.size(a) = std::max(0.5 * item.size(a), item.size(a) + draw(rng));
  }
  // Bottom up: each packed item on the drawn top of its highest support.
  const std::size_t n = std::min(order.items.size(), plan.placements.size());
  std::vector<std::size_t> up;
  std::vector<Aabb> box(n);
  for (std::size_t i = 0; i < n; ++i)
    if (plan.placements[i].packed) {
      up.push_back(i);
      box[i] = plan.box(order, static_cast<int>(i));
    }
  std::stable_sort(up.begin(), up.end(),
                   [&](std::size_t a, std::size_t b) { return box[a].min.z() < box[b].min.z(); });
  std::vector<double> top(n, 0.0);  // drawn tops of the items restacked so far
  for (std::size_t k = 0; k < up.size(); ++k) {
    const std::size_t i = up[k];
    const Aabb& bi = box[i];
    double bottom = bi.min.z();  // on the floor, or with no support found: where planned
    if (bi.min.z() > support_gap) {
      bool found = false;
      for (std::size_t m = 0; m < k; ++m) {
        const std::size_t j = up[m];
        const Aabb& bj = box[j];
        if (!stands_on(bi, bj, support_gap)) continue;
        const double drawn = top[j] + (bi.min.z() - bj.max.z());
        bottom = found ? std::max(bottom, drawn) : drawn;
        found = true;
      }
    }
    const double h = d.plan.placed_size(d.order, static_cast<int>(i)).z();
    d.plan.placements[i].position.z() = bottom + 0.5 * h;
    top[i] = bottom + h;
  }
  return d;
}

VerifyResult worst_of(const std::vector<VerifyResult>& checks) {
  if (checks.empty()) throw Error("worst_of: no checks given");
  VerifyResult w = checks.front();
  if (checks.size() == 1) return w;
  for (std::size_t k = 1; k < checks.size(); ++k) {
    const VerifyResult& r = checks[k];
    if (r.items.size() != w.items.size())
      throw Error("worst_of: check " + std::to_string(k) + " has " + std::to_string(r.items.size()) +
                  " items, check 0 has " + std::to_string(w.items.size()));
    for (ItemCheck& c : w.items) {
      const auto it = std::find_if(r.items.begin(), r.items.end(),
                                   [&](const ItemCheck& o) { return o.order_index == c.order_index; });
      if (it == r.items.end())
        throw Error("worst_of: check " + std::to_string(k) + " has no item " + std::to_string(c.order_index));
      const ItemCheck& o = *it;
      if (o.position_error > c.position_error) c.final_position = o.final_position;
      c.settled_position_error = std::max(c.settled_position_error, o.settled_position_error);
      c.settled_orientation_error = std::max(c.settled_orientation_error, o.settled_orientation_error);
      c.position_error = std::max(c.position_error, o.position_error);
      c.orientation_error = std::max(c.orientation_error, o.orientation_error);
      c.tilt = std::max(c.tilt, o.tilt);
      c.final_speed = std::max(c.final_speed, o.final_speed);
      c.final_angular_speed = std::max(c.final_angular_speed, o.final_angular_speed);
      c.at_rest = c.at_rest && o.at_rest;
      c.toppled = c.toppled || o.toppled;
      c.settled_within_tolerance = c.settled_within_tolerance && o.settled_within_tolerance;
      c.within_tolerance = c.within_tolerance && o.within_tolerance;
    }
    w.stable = w.stable && r.stable;
    w.simulation_ok = w.simulation_ok && r.simulation_ok;
    w.simulated_time += r.simulated_time;
    w.steps += r.steps;
    w.phantom_contacts += r.phantom_contacts;
    w.wall_time += r.wall_time;
  }
  count_item_totals(w);
  w.message = "worst of " + std::to_string(checks.size()) + " checks: " + std::to_string(w.items_within_tolerance) +
              " of " + std::to_string(w.items_checked) + " items within tolerance in every check, " +
              std::to_string(w.toppled_items) + " toppled in any";
  return w;
}

VerifyResult with_executions(const VerifyResult& rating, const std::vector<VerifyResult>& executions) {
  if (executions.empty()) return rating;
  std::vector<VerifyResult> checks{rating};
  for (const VerifyResult& e : executions) checks.push_back(aligned_to(rating, e));
  return worst_of(checks);
}

VerifyResult rate_candidate(const Order& order, const Plan& plan, const ScreenOptions& options) {
  std::vector<VerifyResult> checks;
  checks.push_back(verify(order, plan, options.verify));
  for (double gap : options.rating_release_gaps) {
    VerifyOptions v = options.verify;
    v.release_gap = gap;
    checks.push_back(verify(order, plan, v));
  }
  for (int k = 0; k < options.rating_size_samples; ++k) {
    const SizeDraw d = draw_sizes(order, plan, options.rating_size_noise, static_cast<std::uint64_t>(k) + 1,
                                  options.support_gap);
    checks.push_back(verify(d.order, d.plan, options.verify));
  }
  return worst_of(checks);
}

Plan placed_by_robot(const PlannedCandidate& candidate) {
  Plan p = candidate.plan;
  if (!candidate.motions) return p;
  for (const motion::ItemMotion& m : candidate.motions->items) {
    if (m.item < 0 || m.item >= static_cast<int>(p.placements.size())) continue;
    Placement& pl = p.placements[static_cast<std::size_t>(m.item)];
    if (!pl.packed || m.status == motion::MotionStatus::Success) continue;
    pl.packed = false;
    pl.reason = "no motion: " + m.message;
    p.sequence.erase(std::remove(p.sequence.begin(), p.sequence.end(), m.item), p.sequence.end());
  }
  return p;
}

bool better(const ScreenedCandidate& a, const ScreenedCandidate& b) {
  if (a.items_within_tolerance != b.items_within_tolerance) return a.items_within_tolerance > b.items_within_tolerance;
  // Of two plans placing as many items within tolerance, the one with fewer items off target
  // (packed but not placed: off target, toppled, or without a motion), i.e. the one that
  // leaves out an item the check says would fall rather than packing it.
  const int off_a = a.items_packed - a.items_within_tolerance, off_b = b.items_packed - b.items_within_tolerance;
  if (off_a != off_b) return off_a < off_b;
  // Of those, the one with fewer items without a motion: such an item is lost for certain,
  // one the check puts off target only by the check's word (a chaotic transport), and the
  // largest displacement below is measured on the checked items only. (The study's order 62:
  // an eraser without a motion and 4.4 mm against every item moved and one 12.7 mm off.)
  if (a.items_without_motion != b.items_without_motion) return a.items_without_motion < b.items_without_motion;
  if (a.toppled_items != b.toppled_items) return a.toppled_items < b.toppled_items;
  // Of those, the one with fewer items near the tolerance (0 each without a margin).
  if (a.at_risk.size() != b.at_risk.size()) return a.at_risk.size() < b.at_risk.size();
  if (a.max_displacement != b.max_displacement) return a.max_displacement < b.max_displacement;
  return a.objective > b.objective;
}

OrientationSet stable_orientations(const Item& item, double stable_ratio) {
  OrientationSet stable = OrientationSet::none();
  double best = -1.0;
  for (Orientation o : kAllOrientations) {
    if (!item.orientations.contains(o)) continue;
    const double r = stability_ratio(oriented_size(item.size, o));
    if (r >= stable_ratio) stable.insert(o);
    best = std::max(best, r);
  }
  if (!stable.empty()) return stable;
  OrientationSet most = OrientationSet::none();
  for (Orientation o : kAllOrientations)
    if (item.orientations.contains(o) && stability_ratio(oriented_size(item.size, o)) >= best) most.insert(o);
  return most;
}

std::vector<int> feedback_items(const Order& order, const Plan& plan, const VerifyResult& check, double support_gap,
                                double neighbour_gap) {
  std::set<int> items;
  const int n = static_cast<int>(order.items.size());
  for (const ItemCheck& c : check.items) {
    if (c.within_tolerance) continue;
    const int i = c.order_index;
    if (i < 0 || i >= n || !plan.placements[static_cast<std::size_t>(i)].packed) continue;
    items.insert(i);
    const Aabb bi = plan.box(order, i);
    for (int j = 0; j < n; ++j) {
      if (j == i || !plan.placements[static_cast<std::size_t>(j)].packed) continue;
      const Aabb bj = plan.box(order, j);
      const double ox = overlap_along(bi, bj, 0), oy = overlap_along(bi, bj, 1);
      const double oz = std::min(bi.max.z(), bj.max.z()) - std::max(bi.min.z(), bj.min.z());
      const bool supports = stands_on(bi, bj, support_gap);
      // Beside it: overlapping in height and along one horizontal axis, at most neighbour_gap
      // apart along the other (a rocking or tipping neighbour shoves it, or it shoves them).
      const bool beside = oz > 0 && ((ox > 0 && oy > -neighbour_gap) || (oy > 0 && ox > -neighbour_gap));
      if (supports || beside) items.insert(j);
    }
  }
  return {items.begin(), items.end()};
}

namespace {

/// One screening: the candidates planned and checked so far, and what each one's check said.
class Screening {
 public:
  Screening(const Order& order, const VariantPlanner& plan, const ScreenOptions& options,
            const ScreenProgress& progress, const CandidateExecutor& execute)
      : order_(order), plan_(plan), options_(options), progress_(progress), execute_(execute) {}

  /// The next variant only while the best so far has items off target or packs fewer items
  /// than some candidate did.
  bool another_variant_helps() const {
    const ScreenedCandidate& best = result.candidates[result.chosen];
    int most_packed = 0;
    for (const ScreenedCandidate& c : result.candidates) most_packed = std::max(most_packed, c.items_packed);
    return !(best.failed.empty() && best.items_packed >= most_packed);
  }

  /// The variant's seed candidates, then its feedback rounds from its best candidate.
  void run_variant(int variant);

  ScreenResult result;

 private:
  // An item within tolerance that moved more than the margin (none without one).
  bool at_risk(const ItemCheck& ic) const {
    return options_.rating_margin > 0 && ic.within_tolerance && ic.position_error > options_.rating_margin;
  }
  void take_rating(ScreenedCandidate& c, const VerifyResult& r) const;
  std::vector<int> feedback_of(const Plan& checked, const VerifyResult& r) const;
  std::vector<int> run(ScreenedCandidate c);
  void add(ScreenedCandidate c);
  std::size_t best_of(std::size_t from) const;
  void settle();
  /// Feedback round `round` from the variant's best candidate: the next candidate, or none
  /// when the feedback has nothing new to try.
  std::optional<ScreenedCandidate> feedback_candidate(int variant, int round);

  const Order& order_;
  const VariantPlanner& plan_;
  const ScreenOptions& options_;
  const ScreenProgress& progress_;
  const CandidateExecutor& execute_;
  std::vector<VerifyResult> ratings_;         // per candidate: its rating (with its executions once executed)
  std::vector<Plan> checked_plans_;           // per candidate: placed_by_robot() of its plan
  std::vector<std::vector<int>> feedback_;    // per candidate: feedback_items() of its check
  std::size_t first_ = 0, vbest_ = 0;         // the variant's first candidate, and its best
  std::set<std::pair<std::uint64_t, std::vector<int>>> tried_;  // (seed, restriction) in the variant
  std::uint64_t next_seed_ = 0;               // the variant's next fresh seed
};

// A candidate's figures from its rating.
void Screening::take_rating(ScreenedCandidate& c, const VerifyResult& r) const {
  c.items_checked = r.items_checked;
  c.items_within_tolerance = r.items_within_tolerance;
  c.toppled_items = r.toppled_items;
  c.max_displacement = r.max_displacement;
  c.failed.clear();
  c.at_risk.clear();
  for (const ItemCheck& ic : r.items) {
    if (!ic.within_tolerance) c.failed.push_back(ic.order_index);
    if (at_risk(ic)) c.at_risk.push_back(ic.order_index);
  }
  std::sort(c.failed.begin(), c.failed.end());
  std::sort(c.at_risk.begin(), c.at_risk.end());
}

// The items a feedback round from a candidate looks at: those off target and those at risk,
// with what they stand on and what is beside them.
std::vector<int> Screening::feedback_of(const Plan& checked, const VerifyResult& r) const {
  if (!(options_.rating_margin > 0))
    return feedback_items(order_, checked, r, options_.support_gap, options_.neighbour_gap);
  VerifyResult marked = r;
  for (ItemCheck& ic : marked.items)
    if (at_risk(ic)) ic.within_tolerance = false;
  return feedback_items(order_, checked, marked, options_.support_gap, options_.neighbour_gap);
}

// Plan candidate `c` (variant, seed, round, parent and restrictions filled in) on the order
// with its restrictions, check it, and append it. Returns its feedback items.
std::vector<int> Screening::run(ScreenedCandidate c) {
  const int index = static_cast<int>(result.candidates.size());
  if (progress_.started) progress_.started(c, index);
  Order restricted = order_;
  for (int i : c.restricted) {
    Item& item = restricted.items[static_cast<std::size_t>(i)];
    item.orientations = stable_orientations(item, options_.stable_ratio);
  }
  auto t0 = std::chrono::steady_clock::now();
  c.planned = plan_(restricted, c.seed, c.variant);
  c.plan_wall_time_s = seconds_since(t0);
  if (c.planned.plan.placements.size() != order_.items.size())
    throw Error("screen_candidates: the planner returned a plan of " +
                std::to_string(c.planned.plan.placements.size()) + " placements for " +
                std::to_string(order_.items.size()) + " items");
  // An item the restriction left out says so: standing, the physics check saw it (or what
  // it stands on or beside) move in the transport.
  for (int i : c.restricted) {
    Placement& p = c.planned.plan.placements[static_cast<std::size_t>(i)];
    if (!p.packed)
      p.reason += (p.reason.empty() ? "" : "; ") +
                  std::string("the physics feedback allowed only its stable (lying) orientations, since in an earlier "
                              "candidate it or an item it stood on or beside moved in the transport");
  }
  const arrange::Metrics m = arrange::evaluate(order_, c.planned.plan);
  c.items_packed = m.items_packed;
  c.objective = m.paper.f;
  // The robot places only the items with a motion: the check leaves the others out, so what
  // stands on an item whose motion failed counts as falling, as in the execution.
  const Plan checked = placed_by_robot(c.planned);
  c.items_without_motion = c.items_packed - checked.packed_count();
  t0 = std::chrono::steady_clock::now();
  const VerifyResult r = rate_candidate(order_, checked, options_);
  c.verify_wall_time_s = seconds_since(t0);
  take_rating(c, r);
  // The items a feedback round from this candidate looks at, while the check is at hand.
  std::vector<int> fb = feedback_of(checked, r);
  if (progress_.checked) progress_.checked(c, index);
  result.candidates.push_back(std::move(c));
  ratings_.push_back(r);
  checked_plans_.push_back(checked);
  if (better(result.candidates.back(), result.candidates[result.chosen])) result.chosen = result.candidates.size() - 1;
  return fb;
}

void Screening::add(ScreenedCandidate c) {
  feedback_.push_back(run(std::move(c)));
  if (result.candidates.size() - 1 > first_ && better(result.candidates.back(), result.candidates[vbest_]))
    vbest_ = result.candidates.size() - 1;
}

// The best of candidates [from, end): the first on a tie.
std::size_t Screening::best_of(std::size_t from) const {
  std::size_t b = from;
  for (std::size_t k = from + 1; k < result.candidates.size(); ++k)
    if (better(result.candidates[k], result.candidates[b])) b = k;
  return b;
}

// Execute the best candidate (overall, and of the variant's) until both have been executed;
// an execution can only lower a rating (see the file comment).
void Screening::settle() {
  if (!execute_) return;
  for (;;) {
    std::size_t k = result.chosen;
    if (result.candidates[k].executed) k = vbest_;
    if (result.candidates[k].executed) return;
    ScreenedCandidate& c = result.candidates[k];
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<VerifyResult> runs = execute_(order_, c.planned);
    c.execution_wall_time_s = seconds_since(t0);
    c.executed = true;
    const VerifyResult r = with_executions(ratings_[k], runs);
    for (const VerifyResult& e : runs)
      c.executions_within_tolerance.push_back(aligned_to(ratings_[k], e).items_within_tolerance);
    ratings_[k] = r;
    take_rating(c, r);
    feedback_[k] = feedback_of(checked_plans_[k], r);
    if (progress_.executed) progress_.executed(c, static_cast<int>(k));
    result.chosen = best_of(0);
    vbest_ = best_of(first_);
  }
}

std::optional<ScreenedCandidate> Screening::feedback_candidate(int variant, int round) {
  const std::size_t from = vbest_;
  const ScreenedCandidate& best = result.candidates[from];
  if (best.failed.empty() && best.at_risk.empty()) return std::nullopt;
  // The wide restriction (failed items, supports, neighbours) first; if that was tried (or
  // lost an item), only the failed items themselves (and those at risk).
  std::set<int> wide(best.restricted.begin(), best.restricted.end()), narrow = wide;
  std::set<int> failed(best.failed.begin(), best.failed.end());
  failed.insert(best.at_risk.begin(), best.at_risk.end());
  for (int i : feedback_[from]) {
    const Item& item = order_.items[static_cast<std::size_t>(i)];
    const Placement& p = best.planned.plan.placements[static_cast<std::size_t>(i)];
    // Only items standing in an orientation the restriction would take away.
    const OrientationSet stable = stable_orientations(item, options_.stable_ratio);
    if (stable == item.orientations || stable.contains(p.orientation)) continue;
    wide.insert(i);
    if (failed.count(i) != 0) narrow.insert(i);
  }
  ScreenedCandidate c;
  c.variant = variant;
  c.seed = best.seed;
  c.feedback_round = round;
  c.parent = static_cast<int>(from);
  const std::vector<int> w(wide.begin(), wide.end()), n(narrow.begin(), narrow.end());
  if (w == best.restricted) {  // the feedback restricts nothing new
    if (!options_.fresh_seeds) return std::nullopt;
    // The failed items already stand in their stable orientations: another seed with the
    // same restrictions is the only new thing to try.
    c.seed = next_seed_++;
    c.restricted = w;
    tried_.insert({c.seed, w});
  } else if (tried_.insert({c.seed, w}).second) {
    c.restricted = w;
  } else if (n != best.restricted && tried_.insert({c.seed, n}).second) {
    c.restricted = n;
  } else {  // both tried from this seed: the wide restriction with a seed not used yet
    c.seed = next_seed_++;
    c.restricted = w;
    tried_.insert({c.seed, w});
  }
  return c;
}

void Screening::run_variant(int variant) {
  first_ = result.candidates.size();
  vbest_ = first_;
  for (int k = 0; k < options_.seeds; ++k) {
    ScreenedCandidate c;
    c.variant = variant;
    c.seed = options_.first_seed + static_cast<std::uint64_t>(k);
    add(std::move(c));
  }
  settle();
  tried_.clear();
  for (std::size_t k = first_; k < result.candidates.size(); ++k)
    tried_.insert({result.candidates[k].seed, result.candidates[k].restricted});
  next_seed_ = options_.first_seed + static_cast<std::uint64_t>(options_.seeds);
  for (int round = 1; round <= options_.feedback_rounds; ++round) {
    std::optional<ScreenedCandidate> c = feedback_candidate(variant, round);
    if (!c) break;
    add(std::move(*c));
    settle();
  }
}

}  // namespace

ScreenResult screen_candidates(const Order& order, const VariantPlanner& plan, const ScreenOptions& options,
                               const ScreenProgress& progress, const CandidateExecutor& execute) {
  options.validate();
  if (!plan) throw Error("screen_candidates: no planner given");
  Screening screening(order, plan, options, progress, execute);
  for (int variant = 0; variant < options.variants; ++variant) {
    if (variant > 0 && !screening.another_variant_helps()) break;
    screening.run_variant(variant);
  }
  return std::move(screening.result);
}

ScreenResult screen_candidates(const Order& order, const CandidatePlanner& plan, const ScreenOptions& options,
                               const ScreenProgress& progress, const CandidateExecutor& execute) {
  if (!plan) throw Error("screen_candidates: no planner given");
  if (options.variants != 1)
    throw Error("ScreenOptions::variants: a planner without variants offers 1, got " + std::to_string(options.variants));
  return screen_candidates(
      order, [&plan](const Order& o, std::uint64_t seed, int) { return plan(o, seed); }, options, progress, execute);
}

}  // namespace robopack::sim
