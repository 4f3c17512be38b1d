#pragma once
/// @file
/// The whole job as named stages (the way MuJoCo's mj_forward is a list of named stages):
///
///     Setup s = prepare(order, options);   // the cell, the reachability map, the cup filter
///     arrange(s, result, callbacks);       // candidates planned and screened in physics
///     check_motions(s, result, callbacks); // the kept plan's motions re-validated densely
///     verify(s, result, callbacks);        // the physics check, with pictures
///     execute(s, result, callbacks);       // the simulated robot executes the plan
///     report(s, result, callbacks);        // the HTML report
///
/// run() calls them in order (the stages the options turn off are skipped) and is the only
/// implementation of the whole job: `robopack pack`, the Python module and the service call
/// it. Each stage is a plain function over typed values that reads the set-up and what the
/// earlier stages put in the result, and adds its own part with its status. Writing the run
/// folder is a separate step (run_folder.hpp).

#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/core/order.hpp"
#include "robopack/motion/cell.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/reachability.hpp"
#include "robopack/pack/options.hpp"
#include "robopack/pack/result.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace robopack::pack {

/// A job's fixed inputs once set up (prepare()): immutable while the stages run.
struct Setup {
  Order order;                                 ///< The order as given, in the chosen box if boxes are offered.
  std::optional<ChosenBox> box;                ///< The chosen box (PackOptions::boxes); unset: the order's container.
  PackOptions options;                         ///< The options, validated.
  std::filesystem::path cell_path;             ///< The cell file used.
  std::optional<motion::RobotCell> robot_cell; ///< The cell with its robot loaded (motion or robopack's planner).
  std::optional<motion::ReachabilityMap> reach;  ///< The reachability map (motion stage).
  std::vector<double> cell_cups = default_cups();  ///< The cell's cups [m] (motion::cell_cups()).
  std::optional<arrange::CupFilter> cup_filtered;  ///< robopack: the order restricted to cup-holdable orientations.
  std::vector<Variant> variants;               ///< robopack: the planner variants the screening may try.
  sim::ScreenOptions screen;                   ///< The screening's options.

  /// The number of stages run() calls with these options, and the 1-based number of `stage`.
  int stages() const;
  int number(Stage stage) const;
};

/// Validate the options, load the cell, set up the cup filter, choose the box when boxes are
/// offered (PackOptions::boxes), load the reachability map and set up the planner variants. Throws robopack::Error on bad options or a bad cell.
Setup prepare(const Order& order, const PackOptions& options);

/// The motion planner's options of a candidate planned with `seed`: the options' cup (if they
/// name one: it holds the items whose placement names none) and suction load limit.
motion::MotionOptions motion_options(const Setup& setup, std::uint64_t seed);

/// Stage 1: plan the arrangement, with robopack's planner together with the robot's motions
/// (motion::plan_with_robot), screening candidates in physics when options.screening(); sets
/// result.plan, .metrics, .screening, .motions, .trajectories.
void arrange(const Setup& setup, PackResult& result, const Callbacks& callbacks = {});

/// Stage 2: re-validate the kept motions densely (motion::validate_motions). Throws
/// robopack::Error when a trajectory collides or leaves its limits (a planner bug, not an
/// outcome); sets the motion stage's status from the motions found.
void check_motions(const Setup& setup, PackResult& result, const Callbacks& callbacks = {});

/// Stage 3: the physics check of the kept plan (sim::verify, the final views rendered).
void verify(const Setup& setup, PackResult& result, const Callbacks& callbacks = {});

/// Stage 4: execute the plan with the simulated robot (sim::execute of the motions as
/// trajectories.json holds them).
void execute(const Setup& setup, PackResult& result, const Callbacks& callbacks = {});

/// Stage 5: the HTML report, in memory (the pictures linked as pictures/NAME.png).
void report(const Setup& setup, PackResult& result, const Callbacks& callbacks = {});

/// The whole job in one box: prepare() then the stages in order. Throws robopack::Error on bad
/// input, or when options.max_boxes > 1 (pack::run_boxes() packs several boxes).
/// When callbacks.cancelled() returns true, the stages after the current one are skipped and
/// the result has `interrupted` set.
PackResult run(const Order& order, const PackOptions& options = {}, const Callbacks& callbacks = {});

/// The stages in order on a job already prepared (prepare()).
PackResult run(const Setup& setup, const Callbacks& callbacks = {});

}  // namespace robopack::pack
