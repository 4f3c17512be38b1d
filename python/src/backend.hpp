#pragma once
// What the binding calls in the library. Until the public API of issue 25 (robopack/robopack.hpp)
// lands, an interim stand-in with its planned names over the lower modules and the CLI's
// planning code (apps/robopack/planning.cpp), so that plans are the CLI's.

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace robopack::python {

/// The planner's options, with the CLI's defaults (`robopack plan --help`).
struct PlanOptions {
  std::string planner = "robopack";     ///< robopack | pso | pso-compared
  std::uint64_t seed = 1;
  double clearance = 0.002;             ///< [m] per side
  double tip_acceleration = 3.0;        ///< [m/s^2]; 0: no tipping check
  double min_support = 0.75;            ///< supported base fraction
  std::optional<double> cup_diameter;   ///< [m]; unset: 0.040; 0: no cup filter
  double max_suction_load = 0.85;
  bool brace = false;
  std::optional<double> time_limit_s;
  std::optional<int> particles, iterations;
};

class Kwargs;
/// robopack.plan()'s options read from keywords, checked (the rest of `kw` left to the caller;
/// python/src/functions.cpp).
PlanOptions plan_options_from(Kwargs& kw);

/// Plan as `robopack plan` does (cup filter, then the planner). Throws robopack::Error naming
/// the option when an option is out of range or does not apply to the planner.
Plan plan(const Order& order, const PlanOptions& options);

/// Throws robopack::Error naming the option when `options` would be refused by plan().
void validate(const PlanOptions& options);

/// "ok": every item packed; "failed": none packed, or items overlap or stick out; else "partial".
std::string status_of(const Order& order, const arrange::Metrics& metrics);

}  // namespace robopack::python
