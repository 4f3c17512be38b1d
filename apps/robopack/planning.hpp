#pragma once
/// @file
/// Shared by the CLI's planning subcommands: the planner choice and its options.

#include "robopack/arrange/planner.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <iosfwd>
#include <string>

namespace robopack::cli {

/// Planner choice and budget, as given on the command line.
struct PlanningArgs {
  std::string planner = "robopack";  ///< robopack | pso | pso-compared
  std::uint64_t seed = 1;            ///< Random seed.
  double time_limit_s = -1;          ///< Budget [s]; < 0: the planner's default.
  int particles = -1;                ///< PSO swarm size; < 0: default.
  int iterations = -1;               ///< PSO iterations; < 0: default.
  double min_support = -1;           ///< robopack: minimum supported base fraction; < 0: default.
  std::string clearance;             ///< robopack: gap per side, e.g. "1mm"; empty: kDefaultClearance.
  double tip_acceleration = -1;      ///< robopack: transport acceleration for the tipping check
                                     ///< [m/s^2]; < 0: kDefaultTipAcceleration.
  bool quiet = false;                ///< No progress on stderr.
};

/// robopack's clearance per side on the command line when --clearance is not given [m]: a
/// robot lowers items into the gaps (the library's default is 0, plain container loading).
inline constexpr double kDefaultClearance = 0.001;

/// robopack's tipping check on the command line when --tip-acceleration is not given [m/s^2]:
/// the physics check's transport (the library's default is 0, no check).
inline constexpr double kDefaultTipAcceleration = 3.0;

/// Remove a trailing unit suffix "mm", "cm" or "m" from `body`; returns its factor to metres
/// (1 without a suffix).
double strip_length_unit(std::string& body);

/// Parse a length for `option`: a number in metres or with a unit suffix mm, cm or m (e.g.
/// "1mm", "0.1cm", "0.001"). Throws robopack::Error naming the option if it is not a finite
/// number >= 0.
double parse_length(const std::string& text, const std::string& option);

/// Add --planner, --seed, --time-limit, --particles, --iterations, --min-support, --clearance,
/// --tip-acceleration, --quiet to `cmd`.
void add_planning_options(CLI::App& cmd, PlanningArgs& args);

/// robopack's planner options from `args` (progress on `err` unless quiet). Throws
/// robopack::Error naming the option if an option does not apply to the chosen planner.
arrange::PlannerOptions robopack_options(const PlanningArgs& args, std::ostream& err);

/// Run the chosen planner on `order`, showing progress on `err` unless quiet.
Plan run_planner(const Order& order, const PlanningArgs& args, std::ostream& err);

/// robopack_options() for `order`, with the side-grasp access veto
/// (arrange::add_side_grasp_access: items not graspable from above keep a free column beside a
/// vertical face for the cup and tube).
arrange::PlannerOptions robopack_options_for(const Order& order, const PlanningArgs& args, std::ostream& err);

}  // namespace robopack::cli
