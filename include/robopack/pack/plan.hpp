#pragma once
/// @file
/// Planning an arrangement the way the product does (`robopack plan`, and the arrange stage of
/// `robopack pack`): the planner, its options with the product's defaults, the suction-cup
/// filter of the items' orientations, and the plan.
///
/// These defaults are the ones the command line shows: one source of truth. They are those
/// of a robot cell (2 mm of clearance per side, the 3 m/s^2 tipping check, only faces the cup
/// can hold); arrange::PlannerOptions, the algorithm's own configuration below them, keeps
/// plain container loading's (no clearance, no tipping check), as `robopack bench` uses it.

#include "robopack/arrange/complete.hpp"
#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robopack::pack {

/// The arrangement planners.
enum class Planner {
  robopack,      ///< robopack's own planner (arrange::plan_robopack).
  pso,           ///< The paper's particle-swarm optimisation, its full objective (arrange::plan_pso).
  pso_compared,  ///< The paper's "compared method": PSO of overlap and COG only.
};

/// "robopack", "pso" or "pso-compared".
std::string_view to_string(Planner p);

/// The planner named `name` ("robopack", "pso", "pso-compared"); throws robopack::Error.
Planner parse_planner(std::string_view name);

/// The bundled tool's own cup [m]: 40 mm (data/robots/suction_tool.urdf; a test checks that
/// they agree).
inline constexpr double kDefaultCupDiameter = 0.040;

/// The suction cups the arrangement leaves a face for when no cell says otherwise [m],
/// smallest first: the default cell's tool rack (data/cells/default.json, "tool_rack"; a test
/// checks that they agree): 20, 30, 40 and 60 mm.
std::vector<double> default_cups();

/// The product's search budget while items that fit are left out (arrange::PlannerOptions::
/// unpacked_generations): 160 BRKGA generations in all instead of 40. Measured on generated
/// orders 1-200 and the 100 external orders (bench/packing_bench.py, docs/planner.md "Budget").
inline constexpr int kUnpackedGenerations = 160;

/// How to plan an arrangement. Defaults: the product's (the CLI's).
struct PlanOptions {
  Planner planner = Planner::robopack;  ///< Which planner.
  std::uint64_t seed = 1;               ///< Random seed: same seed, same plan.
  /// Wall-time cap of the planning [s], >= 0; unset: none, the planner's work budget
  /// (robopack: BRKGA generations; PSO: iterations) bounds it, so that the same seed gives the
  /// same plan however loaded the machine is. A cap that binds makes the plan depend on the
  /// machine's speed.
  std::optional<double> time_limit_s;
  std::optional<int> particles;   ///< PSO: swarm size, >= 2; unset: arrange::PsoOptions' 100.
  std::optional<int> iterations;  ///< PSO: iterations, >= 1; unset: arrange::PsoOptions' 2000.
  // robopack's planner only (the PSO planners ignore these):
  double min_support = 0.75;      ///< Minimum supported fraction of every item's base, in [0, 1].
  /// Minimum supported fraction of a deformable item's base, in [0, 1]: the lower of this and
  /// min_support applies to it (arrange::PlannerOptions::deformable_min_support; measured in
  /// docs/planner.md, "Support of deformable items").
  double deformable_min_support = 0.5;
  double clearance = 0.002;       ///< Gap kept per side between items and to the walls [m], in [0, 0.1).
  double tip_acceleration = 3.0;  ///< Transport acceleration the packing must bear without tipping
                                  ///< [m/s^2], in [0, 50]; 0: no tipping check.
  bool brace = false;             ///< Brace tippable items against the transport's last push.
  /// One suction cup lip diameter the orientations must leave a face for [m], in [0, 1],
  /// instead of the cell's cups: a grasp face at least this plus 1 mm per side; 0: no cup
  /// filter; unset: the cell's cups (motion::cell_cups()) in `pack`, default_cups() in plan().
  std::optional<double> cup_diameter;
  /// Largest load a held motion may put on the cup, as a share of its holding force, in (0, 1]
  /// (motion::SuctionModel::max_load; side faces whose static load is over it are not used).
  double max_suction_load = 0.85;
  /// Progress of the planner, a fraction in [0, 1]; may be empty. Called from the planning thread.
  std::function<void(double)> progress;

  /// Throws robopack::Error naming the bad field and value.
  void validate() const;
};

/// robopack's planner options for `options` (seed, budget, support, clearance, tipping check,
/// bracing against sim::default_transport()'s last push, side-grasp access on). Validates.
/// `cups`: the cup filter's (arrange::CupFilter::cups), which size each side grasp's column
/// (arrange::PlannerOptions::cups).
arrange::PlannerOptions planner_options(const PlanOptions& options, const std::vector<arrange::CupOptions>& cups = {});

/// The cups the filter uses [m], smallest first: {options.cup_diameter} if set (none if it is
/// 0), else `cell_cups`.
std::vector<double> cups(const PlanOptions& options, const std::vector<double>& cell_cups = default_cups());

/// `order` with each item's orientations restricted to those whose grasp face some cup of
/// cups() holds (arrange::filter_for_cups; top and side faces must hold the item's weight at
/// the motion planner's and the executor's default vacuum within options.max_suction_load);
/// unchanged, with no cups, when cups() is empty or the planner is not robopack's.
arrange::CupFilter cup_filter(const Order& order, const PlanOptions& options,
                              const std::vector<double>& cell_cups = default_cups());

/// Plan `order`: robopack's planner on the cup-filtered order (the items the filter leaves
/// without an orientation are unpacked with the reason; each packed item gets its cup,
/// arrange::apply_cup_filter), or PSO. Throws robopack::Error on bad options.
Plan plan(const Order& order, const PlanOptions& options = {}, const std::vector<double>& cell_cups = default_cups());

/// Complete a partly packed box: the items `fixed` lists stay exactly where they are (e.g. what
/// a camera saw), the others of `order` are planned around and on them by robopack's planner on
/// the cup-filtered order (arrange::complete_plan; the sequence lists the fixed items first).
/// Throws robopack::Error on bad options, a planner other than robopack's, or bad fixed items.
Plan complete(const Order& order, const std::vector<arrange::FixedItem>& fixed, const PlanOptions& options = {},
              const std::vector<double>& cell_cups = default_cups());

}  // namespace robopack::pack
