#pragma once
/// @file
/// robopack's own arrangement planner (see docs/planner.md).

#include "robopack/arrange/pso.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>

namespace robopack::arrange {

struct PlannerOptions {
  std::uint64_t seed = 1;         ///< Random seed; same seed, same plan.
  double time_limit_s = 0.1;      ///< Wall-time budget [s]; the best plan so far is returned.
  double min_support = 0.75;      ///< Minimum supported fraction of every item's base.
  double contact_tolerance = 0.001;  ///< Gap still counted as touching [m].
  ProgressFn progress;            ///< Optional progress callback.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// Plan `order` with robopack's planner.
Plan plan_robopack(const Order& order, const PlannerOptions& options);

}  // namespace robopack::arrange
