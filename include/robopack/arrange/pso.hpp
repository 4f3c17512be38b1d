#pragma once
/// @file
/// The reference method: particle-swarm optimisation of the paper's objective F
/// (Kennedy & Eberhart 1995; the paper's Sec. 3, restated in shared/reference/method.md).
/// `compared = true` gives the paper's "compared method" (Li et al.): F_overlap + F_COG only.

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace robopack::arrange {

/// Called now and then during long work with the fraction done in [0, 1].
using ProgressFn = std::function<void(double fraction)>;

struct PsoOptions {
  std::uint64_t seed = 1;      ///< Random seed; same seed, same plan.
  int particles = 100;         ///< Swarm size.
  int iterations = 1000;       ///< Iterations per run.
  bool compared = false;       ///< The paper's compared method: F_overlap + F_COG only.
  double time_limit_s = 0.0;   ///< Stop early after this wall time [s]; 0: no limit.
  MetricsOptions metrics;      ///< Constants, weights and tolerances of the objective.
  ProgressFn progress;         ///< Optional progress callback.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// Run PSO on `order`. A plan whose V_overlap > 0 is returned with summary.success = false
/// and the reason in summary.message (the paper rejects such results).
Plan plan_pso(const Order& order, const PsoOptions& options);

}  // namespace robopack::arrange
