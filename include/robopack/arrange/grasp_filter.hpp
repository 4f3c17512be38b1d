#pragma once
/// @file
/// The suction cup's orientation filter: only orientations that leave the cup a face to hold.
///
/// The robot grasps an item graspable from above at the centre of its top face, the cup axis
/// vertical (motion/planner.hpp); an item not graspable from above at the centre of one of its
/// vertical faces. The cup seals only when its whole lip lies on that face (the executor's seal
/// check, sim/execute.hpp), so a face narrower than the lip cannot be held. This filter keeps,
/// for each item, the allowed orientations whose grasp face holds a circle of the cup's
/// diameter plus a margin on every side: for an item graspable from above, the top face (both
/// horizontal sides at least d + 2 m); otherwise at least one vertical face (its horizontal
/// side and its height at least d + 2 m). An item left with none gets an empty orientation
/// set, which every planner of this library leaves unpacked, and a reason the caller puts on
/// its placement (apply_cup_filter()).
///
/// With CupOptions::holding_force set, a vertical face must also hold the item's weight (a
/// heavy item deep behind the face peels the horizontal cup off): an item not graspable from
/// above keeps the orientations with such a face; with none it is left unpacked with the
/// reason (before, the motion planner lifted it and the cup dropped it, docs/execute.md).
///
/// A cell may offer several cups (a tool rack: motion::Cell::cups): filter_for_cups() keeps
/// the orientations some cup can hold, and apply_cup_filter() gives each packed item the
/// largest cup its placed orientation leaves a face for (Placement::cup), which the motion
/// planner and the executor then use.
///
/// Every generated product's second-smallest dimension is at least 40 mm, so with free
/// orientations some orientation's top face holds a 40 mm lip with up to 0 mm margin; the
/// items the default margin (1 mm) excludes are those with a second-smallest side under 42 mm,
/// or an upright one whose top face is that narrow.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <string>
#include <vector>

namespace robopack::arrange {

/// The cup the arrangement leaves a face for.
struct CupOptions {
  double diameter = 0.040;  ///< Lip diameter d [m], > 0.
  double margin = 0.001;    ///< Room kept beyond the lip on every side of the face [m], >= 0.
  /// The cup's holding force F_hold [N] (vacuum × lip area), >= 0. When > 0, a vertical face
  /// (an item not graspable from above) holds the item only if its weight alone, hanging from
  /// the horizontal cup with its centre of mass half the item's depth behind the face, is
  /// within max_load of it: max(2 (depth/2) m g / (d/2), m g / μ) <= max_load × F_hold
  /// (motion::suction_load_ratio() at rest without the safety factor, the executor's drop
  /// criterion, with the motion planner's margin). 0: not checked.
  double holding_force = 0.0;
  double friction = 0.5;    ///< The lip's friction coefficient μ for that check, > 0.
  /// The share of holding_force the weight may load the cup with, in (0, 1]: the motion
  /// planner's margin for the dynamics its load model leaves out (motion::SuctionModel::
  /// max_load, whose default this is), so that the arrangement plans no side grasp the motion
  /// planner would then reject. The check is max(...) <= max_load × F_hold.
  double max_load = 0.85;

  /// The smallest face side that holds the lip: d + 2 margin [m].
  double min_face() const { return diameter + 2.0 * margin; }
  /// Throws robopack::Error naming the bad field ("cup.<field>").
  void validate() const;
};

/// The orientations of `item`'s allowed ones whose grasp face holds the cup (see the file
/// comment). Pure.
OrientationSet cup_orientations(const Item& item, const CupOptions& cup);

/// Outcome of filter_for_cup().
struct CupFilter {
  Order order;                       ///< The order with each item's orientations restricted
                                     ///< (same items, same indices; an item with no orientation
                                     ///< left has an empty set).
  std::vector<std::string> reasons;  ///< Per item: why no orientation is left; empty if some is.
  int restricted = 0;                ///< Items that lost at least one orientation.
  int excluded = 0;                  ///< Items with no orientation left.
  std::vector<CupOptions> cups;      ///< The cups filtered for, smallest first (filter_for_cups()).
};

/// Restrict every item of `order` to cup_orientations(). Throws robopack::Error if `cup` is
/// invalid. Pure.
CupFilter filter_for_cup(const Order& order, const CupOptions& cup);

/// The cell's cups (a tool rack): every item of `order` restricted to the orientations that
/// leave a face for at least one of `cups` (the union of cup_orientations()); an item no cup
/// can hold gets the reasons of the smallest cup (the smallest face) and, when it is the
/// weight, of the largest (the most force). `cups` must not be empty; the filter keeps them
/// smallest first. With one cup, filter_for_cup(). Throws robopack::Error if a cup is invalid.
CupFilter filter_for_cups(const Order& order, std::vector<CupOptions> cups);

/// The lip diameter of the cup of `cups` that holds `item` in orientation `o` [m], among those
/// whose cup_orientations() keep `o` (one of the item's allowed orientations): for an item graspable from above the largest (it holds
/// the most force and seals over the most face), for a side grasp the smallest (the narrowest
/// column beside the face: arrange/grasp_access.hpp); 0 when none does. Pure.
double cup_for(const Item& item, Orientation o, const std::vector<CupOptions>& cups);


/// Every packed item of `plan` (a plan of `order`) gets its cup: Placement::cup = cup_for()
/// (nothing changes when `cups` is empty).
void assign_cups(const Order& order, const std::vector<CupOptions>& cups, Plan& plan);

/// Give a plan of filter.order (or of `order`, the order it was made from: same items) what
/// the filter knows: every item it left without an orientation and `plan` leaves unpacked gets
/// the filter's reason (the planner's own for an empty orientation set is the generic "does
/// not fit the container in any allowed orientation"), and every packed item its cup
/// (Placement::cup = cup_for(); unchanged when filter.cups is empty).
void apply_cup_filter(const CupFilter& filter, const Order& order, Plan& plan);

}  // namespace robopack::arrange
