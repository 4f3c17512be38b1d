#pragma once
/// @file
/// Physics-screened candidates with feedback (issue 7): plan several candidate arrangements,
/// check each with the physics check (verify()), keep the best, and plan further candidates
/// with what the check found.
///
/// screen_candidates() plans `seeds` candidates with seeds first_seed, first_seed + 1, ... (the
/// caller's planner: arrangement alone, or arrangement and motions), runs verify() on each and
/// then, for up to `feedback_rounds` rounds, plans one more candidate from the best so far:
///
/// - Feedback: the items of the best candidate that ended outside the tolerance after the
///   transport, the items they stand on (a box whose top is within `support_gap` of the item's
///   bottom and overlaps its footprint) and their neighbours (a box overlapping it in height
///   and along one horizontal axis, within `neighbour_gap` along the other: a rocking
///   neighbour shoves an item and returns within tolerance itself) are restricted to their
///   stable orientations:
///   those of the item's allowed orientations whose footprint's smaller side over its height
///   (= half width over COM height) is at least `stable_ratio`, or if it has none, those with
///   the largest ratio. Items already in such an orientation, or whose allowed set holds only
///   such orientations, are left as they are. Restrictions accumulate over the rounds (a
///   feedback candidate keeps those of the candidate it was made from).
/// - The feedback candidate is planned with the seed of the candidate it was made from (but
///   see below), on the order with the restricted orientation sets (the planner honours
///   Item::orientations).
/// - Every candidate competes, also one packing fewer items than the one it was made from: it
///   is kept only when more items end within tolerance (items left out count as not placed),
///   and on a tie of those the candidate with fewer items off target wins (better()): one
///   that leaves out an item rather than packing it to fall (until 21 Dec 2026, 20:00 UTC the
///   one packing more; the 100-order study's order 17 kept 18 within tolerance of 19 packed
///   over 18 of 18, and the robot then placed 14 of 19).
/// - When the best candidate's feedback was tried already with its seed (its feedback
///   candidate was worse), the next round tries only the failed items'
///   restriction (without supports and neighbours) if that differs, else the wide restriction
///   with the next seed not used yet (first_seed + seeds, + 1, ...).
/// - When the best candidate's feedback restricts nothing beyond its own restrictions (its
///   failed items and their supports and neighbours already stand in stable orientations), the
///   round plans the same restrictions with the next seed not used yet (`fresh_seeds`, on by
///   default; off: the loop stops there, the behaviour before 21 Dec 2026).
/// - The loop stops when the best candidate has no failure.
/// - Planner variants (`variants` > 1; the caller's planner takes a variant index, e.g. `pack`'s
///   fallback clearance): when variant v's seeds and rounds leave the best candidate so far with
///   items off target, or packing fewer items than some candidate did, variant v + 1 is screened
///   the same way (its own seeds, then its own feedback rounds from its own best candidate);
///   the best over all variants is kept (the earlier variant on a tie).
///
/// Executed by the robot (a CandidateExecutor given; pack --rating-execution): the physics check drops
/// each item from its planned pose, the robot lowers it along its motion and releases it where
/// the guarded descent stops it, and the two can disagree (the 100-order study at bb1f552: the
/// kept plans of orders 11 and 52 passed every check of the rating, and the robot lost an item
/// of each in the transport without noise). So the best candidate is executed too, and the
/// executions' outcomes (execution_check(): placed ok = within tolerance) join its rating item
/// by item (with_executions(): the worst of the rating and the executions). A candidate whose
/// rating the executions made worse may lose its place to another, which is then executed in
/// turn, until the best candidate has been executed: each candidate at most once, only those
/// that were the best when the seeds or a round had been planned. The feedback rounds then see
/// the items the robot lost as failed items.
///
/// The best candidate: most items within tolerance, then fewest off target (packed but not
/// within tolerance), then fewest toppled, then fewest at risk (with a `rating_margin`), then
/// the smallest largest displacement, then the larger paper objective F (better()); the
/// earlier on a tie.
/// The check rates the plan as the robot places it (placed_by_robot()): a candidate whose
/// motions failed for some items is checked without them.
/// Deterministic when the caller's planner is (a fixed seed and no time budget running out):
/// verify() is.
///
/// The rating (rate_candidate()): the plain check, verify() with `verify`, and one more check
/// for each of `rating_release_gaps` (the same check with that release gap); an item counts
/// as off target (and toppled) if any of the checks finds it so (worst_of()). The transport is
/// chaotic near an item's tipping or sliding limit: the robot's release differs from the
/// check's by fractions of a millimetre and such an item then goes either way. The extra
/// checks sample that spread (docs/physics.md, "Rating a candidate with more than one check").
/// On request the rating also checks the plan with the order's item sizes drawn as the
/// execution's noise draws them (`rating_size_samples` draws of sigma `rating_size_noise` per
/// dimension, draw_sizes()): the real items differ from the order's sizes, so gaps narrow or
/// widen and stacks grow or shrink. Each such check places the items restacked on the drawn
/// sizes and measures against that plan, so an item counts as off target for what the
/// transport does to it, not for the height its supports were drawn with (docs/physics.md,
/// "Rating with the size noise").

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/sim/options.hpp"
#include "robopack/sim/verify.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace robopack::sim {

/// Options of screen_candidates().
struct ScreenOptions {
  int seeds = 3;                  ///< Candidates with consecutive seeds, >= 1.
  int variants = 1;               ///< Planner variants to screen in turn (see the file comment), >= 1; the
                                  ///< planner without a variant argument offers 1.
  std::uint64_t first_seed = 1;   ///< Seed of the first candidate.
  int feedback_rounds = 8;        ///< Further candidates planned with the physics feedback, >= 0 (a round
                                  ///< runs only while the best candidate has items off target).
  double stable_ratio = 0.4;      ///< Stable orientation: footprint's smaller side / height >= this [-], > 0
                                  ///< (0.4 = 1.3 a / g at the 3 m/s^2 transport: the planner's "at risk" bound).
  double support_gap = 0.003;     ///< A box whose top is this close to an item's bottom supports it [m], >= 0.
  double neighbour_gap = 0.005;   ///< A box this close beside an item (side faces) is its neighbour [m], >= 0.
  bool fresh_seeds = true;        ///< A round whose feedback restricts nothing new plans a fresh seed (else stops).
  /// Release gaps of the further checks a candidate is rated with besides the plain one [m],
  /// each finite and >= 0; empty: the plain check alone, the behaviour before 21 Dec 2026 (see
  /// rate_candidate(); 5 and 10 mm: docs/physics.md, "Rating a candidate with more than one check").
  std::vector<double> rating_release_gaps = {0.005, 0.01};
  /// Further checks with the item sizes drawn (draw_sizes(), draw k with seed k + 1), >= 0;
  /// 0: none, the default (two draws did not help in the 100-order study with the noise:
  /// docs/physics.md, "Rating with the size noise").
  int rating_size_samples = 0;
  double rating_size_noise = 0.001;  ///< Sigma of each item dimension in those checks [m], finite, >= 0.
  /// An item within tolerance whose position error in the rating exceeds this is "at risk"
  /// (ScreenedCandidate::at_risk) [m], finite, >= 0; 0: off, the default. Of two candidates
  /// otherwise tied down to their toppled items, the one with fewer at risk is rated better,
  /// and the feedback rounds run also while the best candidate has items at risk, feeding them
  /// back as they do the items off target.
  double rating_margin = 0.0;
  VerifyOptions verify;           ///< The physics check (default: the verify stage's, no pictures).

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// What the caller's planner returns for one candidate.
struct PlannedCandidate {
  Plan plan;                                   ///< The arrangement (of the order's items, same indices).
  std::optional<motion::MotionResult> motions; ///< Its motions, if the caller planned them.
  std::string note;                            ///< Free text for the caller (e.g. its re-planning log).
};

/// Plans one candidate: `order` is the order screen_candidates() was given with some items'
/// orientation sets restricted (same items, same indices), `seed` the seed to plan with.
using CandidatePlanner = std::function<PlannedCandidate(const Order& order, std::uint64_t seed)>;

/// The same with a planner variant 0 .. ScreenOptions::variants - 1 (the caller decides what a
/// variant changes, e.g. the clearance).
using VariantPlanner = std::function<PlannedCandidate(const Order& order, std::uint64_t seed, int variant)>;

/// One screened candidate and how the physics check rated it.
struct ScreenedCandidate {
  int variant = 0;                 ///< Planner variant it was planned with.
  std::uint64_t seed = 0;          ///< Seed it was planned with.
  int feedback_round = 0;          ///< 0: a seed candidate; r: planned in feedback round r.
  int parent = -1;                 ///< Feedback: index of the candidate its feedback came from; else -1.
  std::vector<int> restricted;     ///< Items (order indices, ascending) restricted to stable orientations.
  PlannedCandidate planned;        ///< The plan (and motions).
  int items_packed = 0;            ///< Packed items.
  int items_without_motion = 0;    ///< Packed items whose motion failed (left out of the check).
  double objective = 0.0;          ///< Paper objective F (arrange::evaluate).
  int items_checked = 0;           ///< rate_candidate(): items simulated.
  int items_within_tolerance = 0;  ///< rate_candidate(): items within tolerance after the transport in every check.
  int toppled_items = 0;           ///< rate_candidate(): items toppled in any check.
  double max_displacement = 0.0;   ///< rate_candidate(): largest position error of any check [m].
  std::vector<int> at_risk;        ///< Items (order indices, ascending) within tolerance but moved more than
                                   ///< ScreenOptions::rating_margin in the rating (none without one).
  std::vector<int> failed;         ///< Items (order indices, ascending) outside the tolerance at the end (any check).
  double plan_wall_time_s = 0.0;   ///< Wall time of the caller's planner [s].
  double verify_wall_time_s = 0.0; ///< Wall time of rate_candidate() (all its checks) [s].
  bool executed = false;           ///< The CandidateExecutor ran; the counts above include its executions.
  std::vector<int> executions_within_tolerance;  ///< Per execution: items within tolerance (of items_checked).
  double execution_wall_time_s = 0.0;  ///< Wall time of the executions [s].
};

/// Executes a candidate with the robot (pack: sim::execute() of its plan and motions, without
/// noise, and with noise seeds of its own if asked) and returns each execution as a check
/// (execution_check()). `order` is the order screen_candidates() was given.
using CandidateExecutor =
    std::function<std::vector<VerifyResult>(const Order& order, const PlannedCandidate& candidate)>;

/// The outcome of screen_candidates().
struct ScreenResult {
  std::vector<ScreenedCandidate> candidates;  ///< In the order planned: per variant its seeds, then its feedback rounds.
  std::size_t chosen = 0;                     ///< Index of the best.
};

/// Whether `a` is better than `b`: more items within tolerance, then fewer items off target
/// (packed but not within tolerance), then fewer items without a motion (a certain loss; the
/// largest displacement below does not see them), then fewer toppled, then fewer at risk
/// (ScreenOptions::rating_margin; none without one), then the smaller largest displacement,
/// then the larger objective F.
bool better(const ScreenedCandidate& a, const ScreenedCandidate& b);

/// Called before planning a candidate (`started`, with the seed, the feedback round and the
/// restricted items filled in) and after checking it.
struct ScreenProgress {
  std::function<void(const ScreenedCandidate&, int index)> started;
  std::function<void(const ScreenedCandidate&, int index)> checked;
  std::function<void(const ScreenedCandidate&, int index)> executed;  ///< After a CandidateExecutor ran.
};

/// `candidate`'s plan as the robot places it: items whose motion failed (when the candidate
/// has motions) are unpacked, with the motion's message as their reason, and left out of the
/// sequence. screen_candidates() rates this plan, so an item standing on one the robot cannot
/// place counts as off target. Pure.
Plan placed_by_robot(const PlannedCandidate& candidate);

/// The stable orientations of `item` among its allowed ones (see the file comment); its
/// allowed set when it has none. Pure.
OrientationSet stable_orientations(const Item& item, double stable_ratio);

/// The items the feedback looks at after `check` of `plan` (see the file comment): the items
/// outside the tolerance, the items they stand on and their neighbours beside them, ascending,
/// without duplicates. Pure.
std::vector<int> feedback_items(const Order& order, const Plan& plan, const VerifyResult& check, double support_gap,
                                double neighbour_gap);

/// The worst of several checks of the same plan, item by item: the items in the order of
/// `checks[0]` (those of the other checks are matched by ItemCheck::order_index); an item is
/// within tolerance (settled within tolerance, at rest) only if it is in every check, toppled
/// if it is in any; its errors, tilt and speeds are the largest of the checks'. The counts,
/// the largest displacement and tilt are recomputed from the merged items; `stable` and
/// `simulation_ok` hold if they hold in every check; times and steps are summed. One check:
/// returned as it is. Throws robopack::Error if `checks` is empty or the checks do not cover
/// the same items. Pure.
VerifyResult worst_of(const std::vector<VerifyResult>& checks);

/// `rating` joined with `executions` of the same candidate, item by item the worst (worst_of()):
/// each execution's items matched to the rating's by ItemCheck::order_index; an item of the
/// rating an execution does not have counts as not within tolerance there (the robot did not
/// place it), with the rating's errors; items only an execution has are ignored. No
/// executions: `rating` as it is. Pure.
VerifyResult with_executions(const VerifyResult& rating, const std::vector<VerifyResult>& executions);

/// An order with drawn item sizes and the plan restacked on them (draw_sizes()).
struct SizeDraw {
  Order order;  ///< The order with every item's dimensions drawn.
  Plan plan;    ///< The plan with each packed item's height restacked on the drawn sizes.
};

/// `order` with every item dimension drawn normal around its size with sigma `sigma` [m] (a
/// std::mt19937_64 seeded with `seed`, the items in order, each item's three dimensions in
/// order), kept at least half the order's size (the execution's size noise,
/// ExecuteOptions::noise.size, draws from the same normal distribution; it keeps at least a
/// quarter of the size, a bound that neither reaches at sigma 1 mm); and `plan` restacked on those
/// sizes: bottom up, a packed item on the floor stays on it, any other keeps its horizontal
/// centre and its gap to the highest of its supports (the packed items whose top is within
/// `support_gap` of its bottom and whose footprint overlaps its own) and rises or sinks with
/// that support's drawn top. Pure.
SizeDraw draw_sizes(const Order& order, const Plan& plan, double sigma, std::uint64_t seed, double support_gap = 0.003);

/// The rating of a candidate (see the file comment): worst_of() the plain check verify(order,
/// plan, options.verify), one check per options.rating_release_gaps, and one per size draw
/// (options.rating_size_samples). Throws what verify() throws.
VerifyResult rate_candidate(const Order& order, const Plan& plan, const ScreenOptions& options);

/// Plan and screen candidates (see the file comment). Throws robopack::Error on bad options;
/// what `plan` and verify() throw passes through.
/// `execute` (optional): executes the best candidates (see the file comment).
ScreenResult screen_candidates(const Order& order, const CandidatePlanner& plan, const ScreenOptions& options = {},
                               const ScreenProgress& progress = {}, const CandidateExecutor& execute = {});

/// The same with planner variants (ScreenOptions::variants).
ScreenResult screen_candidates(const Order& order, const VariantPlanner& plan, const ScreenOptions& options = {},
                               const ScreenProgress& progress = {}, const CandidateExecutor& execute = {});

}  // namespace robopack::sim
