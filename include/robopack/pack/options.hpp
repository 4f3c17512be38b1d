#pragma once
/// @file
/// The options of the whole job (pack::run, `robopack pack`), with the product's defaults:
/// one source of truth for the library and the command line.

#include "robopack/pack/plan.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace robopack::pack {

/// Options kept for studies, not for production: their defaults are the product's, and
/// `robopack pack` shows them under --help-all only (docs/experiments.md has the levers that
/// were measured and removed).
struct ExperimentOptions {
  /// A feedback round whose feedback restricts nothing new plans the same restrictions with
  /// the next unused seed (on); off: the rounds stop there.
  bool fresh_seeds = true;
  /// Release gaps of the further physics checks each candidate is rated with besides the
  /// plain one [m], each finite and >= 0; empty: the plain check alone
  /// (sim::ScreenOptions::rating_release_gaps).
  std::vector<double> rating_release_gaps = {0.005, 0.01};
};

/// How to run the whole job. Defaults: the product's (the CLI's).
struct PackOptions {
  PlanOptions plan;                 ///< The arrangement planner (the arrange stage).
  /// Robot cell file (robopack.cell/1); empty: the bundled data/cells/default.json (io::default_cell_path()).
  std::filesystem::path cell;
  /// Offered box sizes W x D x H [m], at most 64, each side in [1 cm, 20 m] (robopack's planner
  /// only): the job packs into the smallest (by volume) in which the planner, at these planning
  /// options and before any screening, packs every item the cup can hold
  /// (arrange::plan_smallest_box), or into the largest when none does; the result's `box` says
  /// which. Empty: the order's own container.
  std::vector<Vec3> boxes;
  /// Split the order over at most this many boxes when one does not take every item the cup
  /// can hold, in [1, 64] (robopack's planner only; pack::run_boxes(), not pack::run()): the
  /// items are shared out box after box (arrange::plan_multi), each box of the size the job
  /// chose (`boxes`, else the order's container), and the whole job runs for each. 1: one box.
  int max_boxes = 1;
  // --- the stages (arrange always runs)
  bool motion = true;   ///< Plan the robot's motions (and check them densely).
  bool verify = true;   ///< The physics check of the kept plan (pictures included).
  bool execute = true;  ///< Execute with the simulated robot (needs motion).
  bool report = true;   ///< The HTML report.
  // --- arrangement and motion together
  int replan_rounds = 3;  ///< robopack: arrangement + motion rounds, an item whose motion failed
                          ///< kept away from that place, >= 1.
  // --- physics-screened candidates (docs/physics.md)
  int candidates = 3;       ///< Candidates with seeds seed, seed + 1, ..., each checked in physics, in [1, 64].
  int feedback_rounds = 8;  ///< Further candidates with the physics feedback, in [0, 16]; with
                            ///< candidates 1 and feedback_rounds 0 nothing is screened.
  /// robopack: when the candidates leave items off target, screen candidates planned at a
  /// smaller clearance too (seeds, then feedback rounds) and keep the best of all.
  bool clearance_fallback = true;
  /// That clearance per side [m], in [0, 0.1) and not plan.clearance; unset: 3/4 of
  /// plan.clearance (1.5 mm at the default; no fallback when plan.clearance is 0).
  std::optional<double> fallback_clearance;
  bool brace_fallback = true;  ///< robopack: screen braced candidates last (not with plan.brace).
  /// The reachability map's cache file; empty: robopack-reachability.bin in the temporary folder.
  std::filesystem::path reach_cache;
  ExperimentOptions experiments;  ///< Study-only options.

  /// Whether candidates are screened in physics (candidates > 1 or feedback_rounds > 0).
  bool screening() const { return candidates > 1 || feedback_rounds > 0; }

  /// Throws robopack::Error naming the bad field and value.
  void validate() const;
};

}  // namespace robopack::pack
