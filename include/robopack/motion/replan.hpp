#pragma once
/// @file
/// Arrangement and robot motion together: the arrangement learns of the motions that fail.
///
/// plan_with_robot() plans the arrangement with robopack's planner, plans the robot's motions,
/// and, while some item's motion fails, forbids that item the region where it failed and plans
/// again, up to a number of rounds:
///
/// 1. Up front, with a reachability map, the arrangement's placement filter
///    (arrange::PlannerOptions::accept) rejects a placement of a top-grasped item whose grasp
///    poses are unreachable for every cup rotation: the place pose (tool on the top-face
///    centre plus the release gap), the pre-place pose above it (item bottom `clearance`
///    above the rim) and the straight descent between them (a point per map cell) must share
///    a reachable cup rotation in the map (points the map does not cover do not restrict; the
///    motion planner decides). Items grasped from the side (not graspable from above) get
///    SideGraspReach instead, in the filter that sees the items placed before
///    (arrange::PlannerOptions::accept_placed) and, walls only, in `accept`: one vertical face
///    the cup holds must have a free column and a reachable, collision-free descent with the
///    cup pitched sideways (before, far targets of the box and faces whose descent put the
///    camera or the cup against a wall were planned and failed in every round).
/// 2. Each round: arrangement, then plan_motions(). For every packed item whose motion fails,
///    a veto: that item may no longer be placed in a box overlapping its failed box grown by
///    `veto_margin` on every side (overlap with positive volume). Vetoes accumulate over the
///    rounds and are combined with the user's own filter, if any.
/// 3. It stops when every packed item has a valid motion, when a round adds no veto, or after
///    `max_rounds` rounds. Then, if the best round still has failed motions (and
///    `leave_out_failed`), one more round without those items: they are left unpacked with the
///    reason ("left out: the robot's motion failed wherever ...") instead of being planned and
///    failing. The result is the round with the most valid motions, then the fewest failed
///    ones (the latest on a tie), with the log of every round.
///
/// Deterministic when the arrangement is (time_limit_s = 0) and no motion time budget runs out.

#include "robopack/arrange/planner.hpp"
#include "robopack/core/geometry.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/reachability.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace robopack::motion {

/// Options of plan_with_robot().
struct ReplanOptions {
  int max_rounds = 3;            ///< Arrangement + motion rounds, >= 1.
  double veto_margin = 0.05;     ///< A failed box is grown by this much per side for its veto [m], >= 0.
  bool reachability_filter = true;  ///< Use the reachability map (when given) as an up-front filter.
  bool leave_out_failed = true;     ///< After the rounds, one more without the items whose motion failed in
                                    ///< the best round (they are left unpacked with the reason), kept when
                                    ///< it has as many valid motions and fewer failed ones.
  bool side_grasp_filter = true;    ///< Reject a placement of an item not graspable from above unless a
                                    ///< vertical face the cup holds has a free column and a reachable
                                    ///< descent (SideGraspReach); the cell needs a cup-direction joint.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// A region forbidden to one item after its motion failed there.
struct Veto {
  int item = -1;        ///< Index in the order.
  Aabb box;             ///< The failed box grown by veto_margin (container frame) [m].
  int round = 0;        ///< Round whose failure added it (1-based).
  std::string reason;   ///< The motion's status and message.
};

/// What one round did.
struct ReplanRound {
  int round = 0;                  ///< 1-based.
  int packed = 0;                 ///< Items the arrangement packed.
  int attempted = 0;              ///< Packed items whose motion was planned.
  int succeeded = 0;              ///< Of them with a valid motion.
  int filtered = 0;               ///< Placements the reachability filter rejected while planning.
  int side_filtered = 0;          ///< Placements of side-grasped items the side-grasp filter rejected.
  std::vector<int> left_out;      ///< The last round (ReplanOptions::leave_out_failed): items left unpacked.
  std::vector<Veto> new_vetoes;   ///< Vetoes this round's failures added.
  double arrange_time_s = 0.0;    ///< Wall time of the arrangement [s].
  double motion_time_s = 0.0;     ///< Wall time of the motions [s].
};

/// The outcome.
struct RobotPlan {
  Plan plan;                         ///< The chosen round's arrangement.
  MotionResult motion;               ///< Its motions.
  int chosen_round = 0;              ///< Which round (1-based).
  std::vector<ReplanRound> rounds;   ///< Every round, in order.
  std::vector<Veto> vetoes;          ///< All vetoes added.
};

/// Called after each round.
using ReplanProgress = std::function<void(const ReplanRound&)>;

/// Whether the place and pre-place poses of a top grasp of an item occupying `box` (container
/// frame), and the descent between them, are reachable with one cup rotation according to
/// `map`; points the map does not cover count as reachable.
bool top_grasp_reachable(const RobotCell& cell, const Order& order, const ReachabilityMap& map, const Aabb& box,
                         const MotionOptions& options = {});

/// The arrangement's side-grasp filter: whether the robot can lower an item not graspable from
/// above into a box with the cup pitched sideways on one of its vertical faces. A face counts
/// when the cup holds the item's weight on it (side_grasp_static_load() <= suction.max_load, the
/// motion planner's limit), its column is
/// free (arrange::side_access_free() against the walls and `placed`) and
/// side_grasp_descent_check() passes against the container's walls (the pre-place pose and the
/// straight descent have IK without collision; the placed items are the column's part). The
/// descent checks are cached per item, face and box (0.1 mm), so the filter may be called for
/// every placement the arrangement considers. Not thread-safe.
class SideGraspReach {
 public:
  /// `cell` must have a cup-direction joint (RobotCell::cup_pitch >= 0); throws robopack::Error
  /// otherwise. Keeps a reference to `order` (it must outlive this object).
  SideGraspReach(const RobotCell& cell, const Order& order, const MotionOptions& options = {});
  ~SideGraspReach();
  SideGraspReach(const SideGraspReach&) = delete;
  SideGraspReach& operator=(const SideGraspReach&) = delete;

  /// The faces (indices into arrange::kSideFaces) of item `item` occupying `box` that pass;
  /// `why`, if given, gets each failed face's reason when none passes.
  std::vector<int> faces(int item, const Aabb& box, const std::vector<Aabb>& placed, std::string* why = nullptr);
  /// Descent checks run (not answered from the cache).
  long checks() const { return checks_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long checks_ = 0;
};

/// Arrange `order` and plan the robot's motions, re-arranging around failed motions (see the
/// file comment). `reach` (optional) is the reachability map for the filter and for
/// plan_motions(). Throws robopack::Error on bad options.
RobotPlan plan_with_robot(const Order& order, const arrange::PlannerOptions& planner_options, const RobotCell& cell,
                          const MotionOptions& motion_options, const ReachabilityMap* reach = nullptr,
                          const ReplanOptions& options = {}, const ReplanProgress& progress = {},
                          const MotionProgress& motion_progress = {});

}  // namespace robopack::motion
