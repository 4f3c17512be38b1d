#pragma once
/// @file
/// Completing a partly packed box: some items are already in it (placed by the robot, seen by
/// a camera), the planner arranges the rest around and on them and never moves them.
///
/// The fixed items take their space first, as they are (their soft-rule breaks count in the
/// plan's penalty; a hard rule they break is not the planner's to mend). Every other item is
/// dropped into the free space as plan_robopack() drops it, so the plan stays overlap-free,
/// supported and insertable from above after the fixed items. What the fixed items pin down
/// is not moved afterwards: no centring shift, no regrouping, no bracing.

#include "robopack/arrange/planner.hpp"
#include "robopack/core/geometry.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/orientation.hpp"
#include "robopack/core/plan.hpp"

#include <vector>

namespace robopack::arrange {

/// An item already in the box.
struct FixedItem {
  int item = -1;                               ///< Index into order.items.
  Vec3 position = Vec3::Zero();                ///< Its centre, container frame [m].
  Orientation orientation = Orientation::WDH;  ///< Its axis permutation (any, allowed or not:
                                               ///< it is where it is).
  /// Room kept free around it on every side and above it [m], in [0, 0.05]: e.g. what a camera's
  /// pose error and the item's yaw add to its axis-aligned box.
  double margin = 0.0;
};

/// Largest distance a fixed item's box may reach beyond the container's walls or floor [m]: an
/// observed pose is a little off; more is refused.
inline constexpr double kFixedSlack = 0.005;

/// The space fixed item `f` takes [m]: its oriented box grown by its margin.
Aabb fixed_box(const Order& order, const FixedItem& f);

/// Plan the items of `order` that `fixed` does not list around and on the fixed ones, which
/// keep their position and orientation exactly. The plan's sequence lists the fixed items
/// first, in the order given, then the others in the order the robot places them. An item
/// that no longer fits is unpacked with the reason. Throws robopack::Error naming `fixed[k]`
/// for an item index out of range or listed twice, a position that is not finite, a margin
/// out of range, or a box beyond the container by more than kFixedSlack. `options` as for
/// plan_robopack() (PlannerGoal::MaxVolume too; the block planner is not used).
Plan complete_plan(const Order& order, const std::vector<FixedItem>& fixed, const PlannerOptions& options);

/// The packed items of `plan` as fixed items (in its sequence, then any packed item the
/// sequence leaves out), each with `margin`.
std::vector<FixedItem> fixed_items(const Plan& plan, double margin = 0.0);

}  // namespace robopack::arrange
