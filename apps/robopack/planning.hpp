#pragma once
/// @file
/// Shared by the CLI's planning subcommands: the planner choice and its options.

#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/geometry.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/pack/plan.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace robopack::cli {

/// Planner choice and budget, as given on the command line; a negative number or an empty
/// string means "not given" (the library's default, pack::PlanOptions, applies).
struct PlanningArgs {
  std::string planner = "robopack";  ///< robopack | pso | pso-compared
  std::uint64_t seed = 1;            ///< Random seed.
  double time_limit_s = -1;          ///< Budget [s]; < 0: the planner's default.
  int particles = -1;                ///< PSO swarm size; < 0: default.
  int iterations = -1;               ///< PSO iterations; < 0: default.
  double min_support = -1;           ///< robopack: minimum supported base fraction; < 0: default.
  double deformable_min_support = -1;  ///< robopack: the same for deformable items; < 0: default.
  std::string clearance;             ///< robopack: gap per side, e.g. "1mm"; empty: kDefaultClearance.
  double tip_acceleration = -1;      ///< robopack: transport acceleration for the tipping check
                                     ///< [m/s^2]; < 0: kDefaultTipAcceleration.
  bool brace = false;                ///< robopack: brace against the default transport's last push
                                     ///< (PlannerOptions::tip_last_push); off by default.
  std::string cup_diameter;          ///< robopack: the suction cup the arrangement leaves a face for, a length
                                     ///< with a unit suffix (e.g. 40mm); empty: not given (the command's default);
                                     ///< 0: no cup filter.
  double max_suction_load = -1;      ///< The share of the cup's holding force a held motion
                                     ///< may reach (motion::SuctionModel::max_load, also the cup
                                     ///< filter's for side faces); < 0: not given (its default).
  bool quiet = false;                ///< No progress on stderr.
};


/// Remove a trailing unit suffix "mm", "cm" or "m" from `body`; returns its factor to metres
/// (1 without a suffix).
double strip_length_unit(std::string& body);

/// Parse a length for `option`: a number in metres or with a unit suffix mm, cm or m (e.g.
/// "1mm", "0.1cm", "0.001"). Throws robopack::Error naming the option if it is not a finite
/// number >= 0.
double parse_length(const std::string& text, const std::string& option);

/// parse_length() of a suction cup's lip diameter, at most 1 m; a bare number is in metres, so
/// "40" is refused with the hint "did you mean 40mm?". Throws robopack::Error naming `option`.
double parse_cup_diameter(const std::string& text, const std::string& option);

/// Parse a pressure for `option`: a number in Pa or with a unit suffix Pa or kPa (e.g. "60kPa").
/// A vacuum (below ambient) must be in [1 kPa, 100 kPa]: a bare "60" (60 Pa) is refused with
/// the hint "did you mean 60kPa?". Throws robopack::Error naming `option`.
double parse_vacuum(const std::string& text, const std::string& option);

/// parse_length() of a clearance per side, which must also be below 0.1 m (--clearance,
/// --fallback-clearance); throws robopack::Error naming `option`.
double parse_clearance(const std::string& text, const std::string& option);

/// Parse a list of box sizes for `option` (--boxes): comma-separated W x D x H, in metres or
/// with a unit suffix mm, cm or m (e.g. "320x270x360mm,0.4x0.3x0.3"). Throws robopack::Error
/// naming the option and the entry.
std::vector<Vec3> parse_box_list(const std::string& text, const std::string& option = "--boxes");

/// A box size as "320 x 270 x 360 mm".
std::string size_mm(const Vec3& size);

/// Add --planner, --seed, --time-limit, --particles, --iterations, --min-support, --clearance,
/// --tip-acceleration, --brace, --cup-diameter, --max-suction-load, --quiet to `cmd`, in the
/// group "Planner"; with `hide_advanced` the finer ones (--time-limit, --particles,
/// --iterations, --min-support, --brace, --max-suction-load) only under --help-all.
void add_planning_options(CLI::App& cmd, PlanningArgs& args, bool hide_advanced = false);

/// The library's plan options from `args` (progress on `err` unless quiet): what is not given
/// keeps pack::PlanOptions' default. Throws robopack::Error naming the option if an option
/// does not apply to the chosen planner or is out of range.
pack::PlanOptions plan_options(const PlanningArgs& args, std::ostream& err);

/// robopack's planner options from `args` (progress on `err` unless quiet), with the side-grasp
/// access veto on (PlannerOptions::side_grasp_access: items not graspable from above keep a
/// free column beside a vertical face for the cup and tube, in every box plan tries). Throws
/// robopack::Error naming the option if an option does not apply to the chosen planner.
arrange::PlannerOptions robopack_options(const PlanningArgs& args, std::ostream& err);

/// The share of the cup's holding force a held motion may reach: --max-suction-load if given,
/// else motion::SuctionModel's default. Throws robopack::Error naming the option if it is 0.
double max_suction_load(const PlanningArgs& args);

/// `order` restricted to the orientations that leave some cup of pack::cups() (--cup-diameter,
/// else the default cell's cups) a face to hold (arrange::filter_for_cups, 1 mm margin per
/// side); the order unchanged when the filter is off.
arrange::CupFilter cup_filter(const Order& order, const PlanningArgs& args);

/// Run the chosen planner on `order`, showing progress on `err` unless quiet (pack::plan:
/// robopack's planner plans cup_filter(order, args).order and gives each item its cup, and the
/// items the filter left without an orientation their reason).
Plan run_planner(const Order& order, const PlanningArgs& args, std::ostream& err);

}  // namespace robopack::cli
