#pragma once
/// @file
/// A packing plan: where each item goes, in what order, and how it was found.

#include "robopack/core/geometry.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/orientation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace robopack {

/// Where one item goes.
struct Placement {
  bool packed = false;                        ///< False: the item is left out.
  Vec3 position = Vec3::Zero();               ///< Item centre in the container frame [m].
  Orientation orientation = Orientation::WDH; ///< One of the 6 axis permutations.
  std::string reason;                         ///< Why it is unpacked (empty when packed).
  /// Lip diameter of the suction cup that holds the item [m] (the largest of the cell's cups
  /// whose grasp face the orientation leaves: arrange::assign_cups()); 0: the tool's own cup
  /// (no cup filter, or a planner that chooses none).
  double cup = 0.0;
};

/// How a planner found the plan: the summary a person can read.
struct PlannerSummary {
  std::string planner;        ///< "robopack", "pso", "pso-compared", ...
  std::uint64_t seed = 0;     ///< Seed of the random number generator.
  double time_s = 0.0;        ///< Wall time spent planning [s].
  std::int64_t iterations = 0;   ///< Planner iterations (PSO iterations, search rounds, ...).
  std::int64_t evaluations = 0;  ///< Objective or placement evaluations.
  bool success = true;        ///< False when the planner itself reports failure (e.g. overlap).
  std::string message;        ///< Free text: status, why it failed.
};

struct Plan {
  std::vector<Placement> placements;  ///< One per order item, same index.
  std::vector<int> sequence;          ///< Packing order: indices of packed items, first placed first.
  PlannerSummary summary;

  /// The box occupied by item `i` of `order` (meaningful only when packed).
  Aabb box(const Order& order, int i) const;
  /// Oriented size of item `i`.
  Vec3 placed_size(const Order& order, int i) const;
  int packed_count() const;
};

}  // namespace robopack
