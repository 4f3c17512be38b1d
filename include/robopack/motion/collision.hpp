#pragma once
/// @file
/// The collision world (FCL): the robot's links and tool as their URDF primitives grown by a
/// safety margin, an item held by the tool, and box obstacles (tables, the container's walls
/// and floor, items already placed). Broad phase: fixed lists of candidate pairs (robot shapes
/// against boxes, robot shape pairs for self-collision) culled by axis-aligned bounding boxes,
/// the boxes' computed once (the scene is small and static between queries; FCL's dynamic AABB
/// trees spent more on their per-query refit than the narrow phase cost); narrow phase FCL's
/// GJK. Self-collision skips link pairs fewer than `self_collision_skip` + 1 apart along the
/// chain (adjacent links always).
///
/// Source: J. Pan, S. Chitta, D. Manocha, "FCL: A general purpose library for collision and
/// proximity queries", ICRA 2012.

#include "robopack/motion/cell.hpp"

#include <memory>
#include <optional>
#include <string>

namespace robopack::motion {

/// Options of the collision world.
struct CollisionOptions {
  double link_margin = 0.01;        ///< Growth of the arm's link shapes [m].
  double tool_margin = 0.005;       ///< Growth of the tool's shapes [m].
  double held_item_shrink = 0.001;  ///< The held item is checked this much smaller per side [m], so
                                    ///< that touching neighbours (plans put items face to face) do not count.
  double held_item_margin = 0.01;   ///< Growth of the held item on free-space moves (set_held_item(.., true)) [m].
  int self_collision_skip = 2;      ///< Link pairs at most this far apart along the chain are not checked.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// An item held by the tool: a box, in the tool-tip frame.
struct HeldItem {
  Pose X_tip_item = Pose::Identity();  ///< Pose of the item's centre in the tip frame.
  Vec3 size = Vec3::Zero();            ///< Full sizes [m].
  std::string name;                    ///< Shown in collision reports.
};

/// A collision world for one robot. Not thread-safe: a query moves the robot's FCL objects.
class CollisionWorld {
 public:
  /// The robot of `cell` with its obstacles (the container is added by add_container()).
  CollisionWorld(const RobotCell& cell, const CollisionOptions& options = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Add a box obstacle; returns its index.
  int add_box(const BoxObstacle& box);
  /// Remove the obstacles added after the first `count` (to undo placed items).
  void truncate_boxes(int count);
  /// Number of box obstacles.
  int box_count() const;
  /// The container's floor and four walls (of the container's wall thickness, up to its
  /// height) at the cell's container pose.
  void add_container(const Vec3& inner_size, double wall_thickness);

  /// Give the tool's collision cylinder named "cup" (motion::tool_cup_diameter()) the lip
  /// diameter `diameter` [m], in (0, 1] (its length and place unchanged; the tool margin
  /// still grows it): the cup the next motions hold their item with (motion::Cell::rack).
  /// Returns the diameter it had, or 0 if the tool has no such cylinder (then nothing changes).
  double set_cup_diameter(double diameter);

  /// Attach an item to the tool, or detach it (nullopt). The item is checked shrunk by
  /// held_item_shrink, or, with `free_space` (moves far from other items), grown by held_item_margin.
  void set_held_item(const std::optional<HeldItem>& item, bool free_space = false);

  /// Whether configuration q collides (with the world or itself). When `what` is given and
  /// there is a collision, it receives "<object> vs <object>".
  bool in_collision(const VecX& q, std::string* what = nullptr);

  /// The same answer as in_collision() without the broad phase: every checked pair goes through
  /// the narrow phase (a slow reference for tests; not counted in queries()).
  bool in_collision_exhaustive(const VecX& q, std::string* what = nullptr);

  /// Number of in_collision() queries so far.
  long queries() const;

  /// An upper bound of how far any point of the robot or a held item of diagonal up to
  /// `reach_extra` moves per radian of each joint [m/rad]: the conservative travel of a joint
  /// step dq is sum_k bound(k) |dq(k)|.
  VecX travel_bound(double reach_extra = 0.3) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robopack::motion
