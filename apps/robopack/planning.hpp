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
  bool quiet = false;                ///< No progress on stderr.
};

/// Add --planner, --seed, --time-limit, --particles, --iterations, --min-support, --quiet to
/// `cmd`.
void add_planning_options(CLI::App& cmd, PlanningArgs& args);

/// robopack's planner options from `args` (progress on `err` unless quiet). Throws
/// robopack::Error naming the option if an option does not apply to the chosen planner.
arrange::PlannerOptions robopack_options(const PlanningArgs& args, std::ostream& err);

/// Run the chosen planner on `order`, showing progress on `err` unless quiet.
Plan run_planner(const Order& order, const PlanningArgs& args, std::ostream& err);

}  // namespace robopack::cli
