#pragma once
/// @file
/// What the whole job returns (pack::run): the kept plan and what each stage found, each with
/// its status, and the record of the screened candidates.

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/core/status.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/sim/execute.hpp"
#include "robopack/sim/screen.hpp"
#include "robopack/sim/verify.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robopack::pack {

/// The stages of the whole job, in the order pack::run calls them.
enum class Stage {
  arrange,  ///< Plan the arrangement (and the robot's motions), screening candidates in physics.
  motion,   ///< Check the kept plan's motions densely (collision-free, within limits).
  verify,   ///< The physics check of the kept plan, with pictures.
  execute,  ///< The simulated robot executes the plan.
  report,   ///< The HTML report.
};

/// "arrange", "motion", "verify", "execute" or "report".
std::string_view to_string(Stage s);

/// One progress event of pack::run.
struct Event {
  Stage stage = Stage::arrange;  ///< The stage it belongs to.
  int stage_number = 1;          ///< 1-based number of that stage among those that run.
  int stages = 1;                ///< How many stages run.
  bool stage_started = false;    ///< True: the stage starts (`text` says what it does); false: a line within it.
  std::string text;              ///< What happened, one line a person can read.
};

/// Callbacks of pack::run, each optional. Called on the calling thread.
struct Callbacks {
  std::function<void(const Event&)> progress;  ///< Progress events.
  /// Polled between stages and between screened candidates: true stops the job there; the
  /// result then has `interrupted` set and holds the stages done so far.
  std::function<bool()> cancelled;
};

/// One planner variant the screening may try (robopack: the clearance, then the fallback
/// clearance, then braced at the clearance).
struct Variant {
  double clearance = 0;             ///< Clearance per side [m].
  bool brace = false;               ///< Braced against the transport's last push.
  bool fallback_clearance = false;  ///< The fallback clearance's variant.
};

/// The box the job packed into, chosen from PackOptions::boxes.
struct ChosenBox {
  int index = -1;            ///< Into PackOptions::boxes; -1: no offered box takes every item, so the largest.
  Vec3 size = Vec3::Zero();  ///< Its inner size W x D x H [m].
};

/// The result of pack::run.
struct PackResult {
  Status status = Status::failed;  ///< The worst of the stages' statuses that ran.
  bool interrupted = false;        ///< Callbacks::cancelled stopped the job (the stages below that ran are kept).
  Order order;                     ///< The order as packed: as given, in the chosen box when `box` is set.
  std::optional<ChosenBox> box;    ///< The box chosen from PackOptions::boxes; unset: none offered.
  // --- arrange
  Plan plan;                           ///< The kept arrangement.
  arrange::Metrics metrics;            ///< Its measures (arrange::evaluate).
  std::vector<Variant> variants;       ///< The planner variants (empty for the PSO planners).
  sim::ScreenResult screening;         ///< Every candidate (the kept one's plan and motions moved out).
  bool screened = false;               ///< Candidates were screened in physics.
  std::vector<std::string> candidate_names;  ///< Per candidate, what it is ("candidate 2 of 3 (seed 2)", ...).
  std::vector<double> cups;            ///< The cups the arrangement left faces for [m], smallest first; empty: no cup filter.
  std::string note;                    ///< The re-planning's one-line log of the kept candidate.
  // --- motion
  std::optional<motion::MotionResult> motions;  ///< The kept plan's motions (when the motion stage ran).
  std::optional<nlohmann::json> trajectories;   ///< Those motions as trajectories.json (io::motion_to_json).
  std::string motion_problems;                  ///< The dense re-validation's findings; empty: none.
  // --- verify
  std::optional<sim::VerifyResult> verify;      ///< The physics check.
  sim::VerifyOptions verify_options;            ///< Its options.
  std::vector<sim::Image> pictures;             ///< Its pictures (final views), in memory.
  // --- execute
  std::optional<sim::ExecutionResult> execution;  ///< The simulated robot's execution.
  sim::ExecuteOptions execute_options;            ///< Its options.
  // --- report
  std::optional<std::string> report_html;  ///< The report page (pictures linked as pictures/NAME.png).
  // --- per stage
  std::vector<std::pair<Stage, Status>> stage_status;  ///< Each stage that ran and its status.
  std::vector<std::pair<Stage, double>> stage_wall_time_s;  ///< Each stage's wall time [s].

  /// One line a person can read, e.g. "ok: 11 of 11 packed, 11 motions, physics 11 of 11, robot 11 of 11".
  std::string summary() const;
};

}  // namespace robopack::pack
