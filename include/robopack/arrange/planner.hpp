#pragma once
/// @file
/// robopack's own arrangement planner (see docs/planner.md).
///
/// Plans hold by construction: every item is *dropped* straight down at a candidate
/// footprint position, so it rests on the highest thing below its footprint; nothing overlaps,
/// nothing sticks out, every item is lowered into free space in the packing order, and a
/// placement is accepted only if its base is supported at least `min_support` (union of the
/// contact patches), its centre of mass lies over the convex hull of those patches, and it
/// breaks no hard rule. Soft-rule penalties are minimised.
///
/// - Candidate positions: the corner points of the 2.5-D height field — every combination of
///   the container walls and the placed items' faces in x and in y (the projection of the
///   extreme points of Crainic, Perboli & Tadei 2008, "Extreme point-based heuristics for
///   three-dimensional bin packing", INFORMS J. Computing 20(3)), plus the centred position;
///   for large instances the per-item extreme points only.
/// - Constructive placement: items in the order given by a chromosome, each at the candidate
///   (position, orientation) of least score (new soft-rule penalty, then top height, contact,
///   centre attraction), a deepest-bottom-left-fill rule.
/// - Improvement: a biased random-key genetic algorithm (Gonçalves & Resende 2011,
///   "Biased random-key genetic algorithms for combinatorial optimization", J. Heuristics
///   17(5); decoder as in Gonçalves & Resende 2013, "A biased random key genetic algorithm
///   for 2D and 3D bin packing problems", IJPE 145) over item order, preferred orientation
///   and the weight of the centre attraction; the population is seeded with classic sort
///   orders (volume, base area, height, rule-driven).

#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/arrange/pso.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace robopack::arrange {

/// What the planner optimises first.
enum class PlannerGoal : std::uint8_t {
  PackAll,    ///< Fewest unpacked items, then least soft-rule penalty, then the secondary goals.
  MaxVolume,  ///< Most packed volume (container loading), then penalty, then secondary goals.
};

/// Veto on a placement: item index and the box it would occupy [m]; false forbids it.
using PlacementFilter = std::function<bool(int item, const Aabb& box)>;

/// Veto on a placement that also sees the arrangement so far: `placed` lists the items placed
/// before it (in placing order), `boxes[j]` is the box of such an item j; false forbids it.
using PlacedFilter =
    std::function<bool(int item, const Aabb& box, const std::vector<int>& placed, const std::vector<Aabb>& boxes)>;

struct PlannerOptions {
  std::uint64_t seed = 1;         ///< Random seed; same seed, same plan (see time_limit_s).
  double time_limit_s = 1.0;      ///< Wall-time cap [s]; 0: none. The best plan so far is
                                  ///< returned. Stopping on time breaks determinism: for a
                                  ///< reproducible plan set 0 and bound max_generations.
  int max_generations = 40;       ///< Iteration budget: BRKGA generations (>= 0).
  /// While the best arrangement leaves out an item that fits the box in some allowed
  /// orientation (PlannerGoal::PackAll), the search goes on past max_generations up to this many
  /// generations in all (>= 0; at most max_generations: no more). 0 here (plain container
  /// loading's budget); the product's planning (pack::planner_options) uses
  /// pack::kUnpackedGenerations (docs/planner.md, "Budget").
  int unpacked_generations = 0;
  int stall_generations = 1;      ///< Stop after this many generations without improvement once
                                  ///< every item is packed with no penalty (>= 1).
  int perfect_generations = 2;    ///< With the tipping check on (tip_acceleration > 0): once every
                                  ///< item is packed with no penalty, at most this many more
                                  ///< generations (>= 0). The tipping risk in the secondary cost
                                  ///< keeps improving by small steps that restart the stall counter
                                  ///< (36-340 decodes on the paper order at the CLI's settings;
                                  ///< docs/planner.md, "Budget").
  int population = 20;            ///< BRKGA population size (>= 4).
  int max_local_moves = 300;      ///< Iteration budget of the final local search (>= 0): swaps
                                  ///< of two items' order, changes of a preferred shape.
  int polish_moves = 0;           ///< Iteration budget of the polishing (>= 0; 0: none): once every
                                  ///< item is packed without soft-rule penalty, the same moves and
                                  ///< other centre-attraction weights, kept if the secondary cost
                                  ///< (COG offset weighted more, fill height, unsupported area,
                                  ///< tipping) falls and the tipping risk does not rise. 150 on the
                                  ///< paper order: COG offset 0.0095 -> 0.0013 m but 4x the time
                                  ///< (docs/planner.md), hence off by default.
  bool regroup = true;            ///< Polish the final arrangement's COG offset by moves of whole
                                  ///< groups of items (columns and rows kept intact, laid out in
                                  ///< another order or mirrored), kept only if the secondary cost
                                  ///< falls and neither the tipping risk, the soft-rule penalty nor
                                  ///< a placement filter gets worse (docs/planner.md, "Regrouping").
  double elite_fraction = 0.2;    ///< Share of elite individuals, in (0, 1).
  double mutant_fraction = 0.15;  ///< Share of fresh random individuals per generation, [0, 1).
  double elite_bias = 0.7;        ///< Probability a child inherits a key from its elite parent.
  double min_support = 0.75;      ///< Minimum supported fraction of every item's base, [0, 1].
  /// Minimum supported fraction of a deformable item's base (a soft bag rests on what is under
  /// it and drapes over the rest), [0, 1]: the lower of this and min_support applies to items
  /// whose types include HandlingType::Deformable; its centre of mass must still lie over the
  /// hull of its support. Negative (the library default): min_support, as for every item.
  /// The product's planning uses pack::PlanOptions::deformable_min_support (0.5).
  double deformable_min_support = -1.0;
  double contact_tolerance = 0.001;  ///< Gap still counted as touching [m].
  /// Horizontal gap kept between an item and every other item beside it and the container
  /// walls, per side [m], [0, 0.1): the robot lowers an item without flush faces rubbing.
  /// Only the no-overlap and inside-the-container checks use the shapes grown by it; an item
  /// still rests on what is under its real base, and its support is the real overlap of the
  /// footprints. 0 (the default): plain container loading.
  double clearance = 0.0;
  /// Horizontal acceleration of the packed box in transport [m/s^2], [0, 50]: items that
  /// could tip over their support edge at 1.3 times this (half support width over centre-of-
  /// mass height below 1.3 a / g) on a side no wall or stable neighbour holds within
  /// clearance + 3 mm are avoided (placement score and plan cost, see docs/planner.md).
  /// 0 (the library default, plain container loading): no tipping check. The CLI's default
  /// is 3 m/s^2, the physics check's transport (robopack plan --tip-acceleration).
  double tip_acceleration = 0.0;
  /// With the tipping check on: an item's tipping ratio on a side is also that of its
  /// *column*, the item with the load it carries (what rests on it, and on that, each by its
  /// share of contact area) tipping as one body over the item's support (docs/planner.md,
  /// "Columns"). false: each item alone, as before 21 Dec 2026.
  bool tip_columns = true;
  /// Per axis (x, y), the side the transport's *last* push along that axis throws items
  /// towards: +1 (towards +x / +y), -1, or 0 (not known, the default). The box is brought to
  /// rest by its last phase along each axis, so an item that may tip and is held only on the
  /// other side falls into the gap on this one, while one held on this side rocks back against
  /// its holder (measured in MuJoCo, docs/planner.md "Bracing against the last push"). With a
  /// side given (and tip_acceleration > 0), the final arrangement is *braced*: whole regions
  /// (as in `regroup`) are mirrored or slid to that side while that lowers the tipping risk of
  /// the sides facing the push. The physics check's transport (sim::default_transport: +x and
  /// back, then +y and back) ends with pushes towards +x and +y (sim::last_push; the CLI's
  /// --brace passes it). The COG offset may rise (measured: docs/planner.md).
  Vec2 tip_last_push = Vec2::Zero();
  PlannerGoal goal = PlannerGoal::PackAll;  ///< What to optimise first.
  bool center_cog = true;         ///< Shift the finished packing in x/y towards the floor centre.
  int max_grid_candidates = 1;    ///< Above this many corner points (all x by all y
                                  ///< combinations), use the extreme points only (default: always).
  ProgressFn progress;            ///< Optional progress callback (fraction of the budget used).
  /// Optional veto on placements: called with an item index and the box it would occupy
  /// (container frame, as in Plan::box) once the placement passed every other check; return
  /// false to forbid it (e.g. a target the robot cannot reach, or one where its motion
  /// failed). The final centring shift is dropped if it would move an item into a vetoed box.
  /// Must be deterministic for the plan to be.
  PlacementFilter accept;
  /// Optional veto like `accept`, called after it, that also sees the items placed before
  /// (e.g. arrange/grasp_access.hpp's side-grasp access). plan_robopack() honours it;
  /// plan_blocks() does not (it honours `accept`). Must be deterministic for the plan to be.
  PlacedFilter accept_placed;
  /// Keep a free column beside a vertical face of every item not graspable from above, at its
  /// turn, for the robot's side grasp: plan_robopack() adds arrange::add_side_grasp_access()'s
  /// veto (default GraspAccessOptions) for the order it plans, so the veto follows the container
  /// of each box plan_multi() and plan_smallest_box() try. Off by default; the CLI turns it on.
  bool side_grasp_access = false;
  /// The cell's cups (filter_for_cups(): CupFilter::cups). With side_grasp_access, each side
  /// grasp's column is sized for the cup cup_for() gives the item as placed (access_for_cup());
  /// empty: for the default tool's 40 mm cup (GraspAccessOptions' defaults).
  std::vector<CupOptions> cups;

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// Plan `order` with robopack's planner. Every item not packed has Placement::reason set;
/// summary.iterations counts generations, summary.evaluations decoded arrangements.
/// With PlannerGoal::MaxVolume and no rule that applies to the order's items, this is
/// plan_blocks() (container loading).
Plan plan_robopack(const Order& order, const PlannerOptions& options);

/// Container loading by block building: the most packed volume, every item fully supported.
/// Blocks of identical items (nx x ny x nz in one allowed orientation, so a block on a
/// supported base is fully supported) are put into the maximal rectangles of the equal-height
/// regions of the top surface (the full-support form of the maximal spaces of Parreño et al.
/// 2008, "A maximal-space algorithm for the container loading problem", INFORMS J. Computing
/// 20(3)), at the corner nearest a container corner; the space nearest a container corner is
/// filled first. A greedy construction, then a seeded GRASP (random choice among the best
/// blocks, two space rules, volume or best-fit value) for at most
/// max_generations x population constructions or time_limit_s. Rules are not checked (use it
/// for orders without rules); `accept`, `center_cog` and `seed` are honoured; insertable from
/// above in the returned sequence; min_support holds as every item is fully supported.
Plan plan_blocks(const Order& order, const PlannerOptions& options);

/// A plan split over several boxes.
struct MultiPlan {
  std::vector<Order> orders;  ///< One sub-order per box used (its items are a subset).
  std::vector<std::vector<int>> item_index;  ///< For each box, original item index of each item.
  std::vector<Plan> plans;    ///< One plan per box, for orders[k].
  std::vector<int> unpacked;  ///< Original indices of items no box can take.
};

/// Split `order` over as few boxes of its container's size as possible, at most `max_boxes`
/// (>= 1): plan the first box, then the left-over items in the next, and so on. Items that do
/// not fit an empty box are listed in MultiPlan::unpacked.
MultiPlan plan_multi(const Order& order, const PlannerOptions& options, int max_boxes = 16);

/// Result of choosing a box.
struct BoxChoice {
  int box = -1;   ///< Index into the offered sizes of the chosen box; -1 if none takes all.
  Plan plan;      ///< The plan in the chosen box (or in the largest one if none takes all).
};

/// Choose the smallest box (by volume) from `sizes` [m] in which the planner packs every item
/// of `order` that has an allowed orientation (an item the cup filter left none cannot go in
/// any box); boxes are tried in increasing volume. Throws robopack::Error if `sizes` is
/// empty or a size is not positive.
BoxChoice plan_smallest_box(const Order& order, const std::vector<Vec3>& sizes,
                            const PlannerOptions& options);

}  // namespace robopack::arrange
