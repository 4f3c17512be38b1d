#pragma once
/// @file
/// Per-item motion planning for packing with a suction gripper, after the paper's motion
/// generation: grasp at the top-face centre with the cup axis along the face normal (items not
/// graspable from above: at the centre of a vertical face, cup axis along its normal, the
/// faces with most room first; pre-pick and retreat then back off along the normal and the
/// lift goes straight up); poses
/// pick, pre-place (above the target, clearing the rim and the placed items) and place
/// (target plus a release gap); IK at all of them; an approach (joint-space RRT-Connect,
/// J. J. Kuffner, S. M. LaValle, "RRT-Connect: an efficient approach to single-query path
/// planning", ICRA 2000, via OMPL) to above the pick; a straight descent to the pick and the
/// straight lift; RRT-Connect to pre-place; a straight descent to place, checked in fine
/// steps; the retreat (the descent reversed, without the item). The cup rotation θz is tried
/// in discrete steps until a collision-free motion exists; the box's symmetry (a cuboid looks
/// the same turned by π, a square footprint by π/2) lets the tool's yaw at the pick differ from
/// that at the place by those turns. Paths are shortcut and time-parameterised (timing.hpp).
///
/// Determinism: OMPL's own generator is not used for sampling; the planner's state sampler
/// draws from a std::mt19937_64 seeded from MotionOptions::seed and the item index, and nearest
/// neighbours are found by linear search, so results repeat for a seed unless a planning
/// time budget runs out. OMPL's logger is silenced (a process-wide OMPL setting) because
/// library code does not print.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/core/status.hpp"
#include "robopack/motion/cell.hpp"
#include "robopack/motion/collision.hpp"
#include "robopack/motion/reachability.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/motion/timing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace robopack::motion {

/// Options of plan_motions().
struct MotionOptions {
  CollisionOptions collision;          ///< Margins.
  double release_gap = 0.005;          ///< Place pose: item this far above its target [m].
  double clearance = 0.03;             ///< Pre-place: item bottom this far above the rim and placed items [m].
  double lift_height = 0.10;           ///< Pre-pick: tool this far above the pick; the side grasp's lift [m].
  double side_standoff = 0.05;         ///< Side grasps: pre-pick and retreat this far out from the face [m].
  double side_backoff = 0.01;          ///< Side grasps: the retreat backs off only this far when backing off
                                       ///< side_standoff collides (a wall or item beyond the free column
                                       ///< beside the face) [m], in (0, side_standoff].
  int theta_steps = 8;                 ///< Cup rotations tried, k 2π / theta_steps.
  // Budgets are counted in work, not wall time, so that a seed gives the same motions on a busy
  // machine as on a quiet one; the wall-time caps are only a safety net. The defaults are the
  // work the former wall-time budgets (0.5 s, 3 s, 0.2 s) allowed on one core of this machine
  // (about 25,000 planner iterations and 190,000 collision checks per CPU second).
  int rrt_iterations = 12500;          ///< Budget of one RRT-Connect query [planner iterations].
  long item_collision_checks = 600000; ///< No further cup rotation is tried on an item after this many
                                       ///< collision checks on it (every collision world's queries).
  double planning_time = 0.0;          ///< Wall-time cap of one RRT-Connect query [s]; 0: none (the budget is rrt_iterations).
  double item_time_limit = 0.0;        ///< Wall-time cap of one item's cup rotations [s]; 0: none (the budget is item_collision_checks).
  double motion_resolution = 0.01;     ///< Planner checks: no robot point moves more than this between checks [m].
  double cartesian_step = 0.005;       ///< Straight moves: tool step between IK solutions [m].
  double max_joint_jump = 0.1;         ///< Straight moves: largest joint change between steps [rad].
  double descent_tool_margin = 0.0005; ///< Top grasps: the tool's margin on the part of the straight descent
                                       ///< (and so of the retreat, its reverse) with the cup lip less than
                                       ///< `clearance` above the rim, used only when the descent with the full
                                       ///< collision.tool_margin collides: the cup grown by 5 mm is 50 mm wide,
                                       ///< wider than the 42-50 mm top faces the arrangement's cup filter
                                       ///< accepts, next to a wall or a taller neighbour [m], in [0, tool_margin].
  int shortcut_attempts = 25;          ///< Random shortcuts tried per planned path.
  double acceleration_ratio = 2.0;     ///< Joint acceleration limit = ratio × velocity limit [1/s].
  double velocity_scale = 1.0;         ///< Fraction of the velocity limits used, in (0, 1].
  double sample_dt = 0.02;             ///< Trajectory sampling period [s].
  std::uint64_t seed = 1;              ///< Seed of the planners' samplers.
  // Held-item motions (transfer.hpp, suction.hpp).
  bool upright_transfer = true;        ///< Transfer first as the upright Cartesian move (up, across, down):
                                       ///< every rotation and turn with it first, then with the fallbacks.
  int upright_attempts = 4;            ///< Failed upright transfers per item (or side face) before the fallbacks.
  double max_tilt = 0.0872664626;      ///< Fallback transfer planner: held item's tilt limit (5°) [rad].
  int tilt_rrt_iterations = 5000;      ///< Budget of the tilt-constrained RRT-Connect [planner iterations].
  double tilt_planning_time = 0.0;     ///< Wall-time cap of the tilt-constrained RRT-Connect [s]; 0: none (the budget is tilt_rrt_iterations).
  double transfer_yaw_step = 0.035;    ///< Upright transfer: largest yaw turn between IK solutions [rad].
  bool payload_timing = true;          ///< Slow held-item segments down until the cup holds the item.
  SuctionModel suction{0.0};           ///< The cup: its vacuum, friction, margins; its cup_diameter holds the
                                       ///< items whose placement names no cup (Placement::cup 0); 0: the
                                       ///< tool's cylinder named "cup", else 40 mm.
  double max_time_scale = 20.0;        ///< Payload timing: largest slow-down of a segment.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// Outcome of one item's motion.
enum class MotionStatus {
  Success,
  NotPacked,          ///< The plan leaves the item out.
  Unreachable,        ///< The reachability map rejects the target.
  NoIk,               ///< No inverse kinematics at a key pose for any θz.
  CollisionInDescent, ///< Every θz collides on a straight move (or at a key pose).
  PlanningTimeout,    ///< RRT-Connect found no path within its budget for any θz.
  Overloaded,         ///< The cup cannot hold the item: on every side face it could grasp, its weight
                      ///< alone, or the motion at the slowest time scale, exceeds the holding force.
};

/// "success", "not-packed", "unreachable", "no-ik", "collision-in-descent", "planning-timeout",
/// "overloaded".
std::string_view to_string(MotionStatus s);

/// A named configuration along the motion.
struct Waypoint {
  std::string name;  ///< "start", "pre-pick", "pick", "pre-place", "place", "retreat".
  VecX q;            ///< [rad].
};

/// One piece of the motion: a joint-space polyline.
struct Segment {
  std::string name;          ///< ("tool-change",) "approach", "pick-descent", "lift", "transfer", "descent", "retreat".
  bool with_item = false;    ///< Whether the item is held.
  bool planned = false;      ///< Planned by RRT-Connect (else a straight Cartesian move).
  std::vector<VecX> path;    ///< Vertices [rad].
  std::vector<std::size_t> stops;  ///< Inner vertices where the motion rests (the upright transfer's corners).
  double max_tilt = 0.0;     ///< With the item: largest tilt of the item from upright (top grasp: cup axis from vertical) [rad].
  double time_scale = 1.0;   ///< With the item: the payload timing's slow-down.
  double peak_item_acceleration = 0.0;  ///< With the item: peak acceleration of its centre of mass [m/s²].
  double peak_suction_load = 0.0;       ///< With the item: peak cup load / (F_hold / safety factor).
};

/// The motion of one item.
struct ItemMotion {
  int item = -1;                  ///< Index in the order.
  std::string item_id;            ///< The item's id.
  MotionStatus status = MotionStatus::NotPacked;
  std::string message;            ///< Why it failed (empty on success).
  std::string grasp_face = "top";  ///< Face the cup holds: "top", or for items not graspable
                                  ///< from above a vertical face "+x", "-x", "+y", "-y" (container axes).
  double theta_z = 0.0;           ///< Chosen cup rotation at the place [rad] (side grasps: about the horizontal cup axis).
  double theta_z_pick = 0.0;      ///< Cup rotation at the pick [rad] (θz plus a symmetry turn).
  int theta_tried = 0;            ///< Rotations tried.
  std::string transfer_method;    ///< "upright", "tilt-constrained" or "unconstrained" (the fallbacks).
  std::string upright_failure;    ///< Why the upright transfer was not taken (empty when it was).
  Pose X_world_tip_pick = Pose::Identity();       ///< Key tool poses.
  Pose X_world_tip_preplace = Pose::Identity();
  Pose X_world_tip_place = Pose::Identity();
  VecX tool_q;                    ///< The tool's joint values during this motion [rad] (cup pitched sideways
                                  ///< for a side grasp); they change only at its start, before the approach.
  double tool_turn_time = 0.0;    ///< The trajectory starts with the arm at rest this long while the tool's
                                  ///< joints turn from the previous item's values (0: no turn) [s].
  double cup_diameter = 0.0;      ///< The cup that holds the item [m] (Placement::cup, else
                                  ///< suction.cup_diameter, else the tool's own cup).
  double tool_change_time = 0.0;  ///< A cup change: the motion starts with the segment "tool-change" to
                                  ///< the cell's tool rack (Cell::rack), where the arm rests this long
                                  ///< while the cup is swapped, then approaches from there (0: no change) [s].
  std::vector<Waypoint> waypoints;             ///< Key configurations.
  std::vector<Segment> segments;               ///< The geometric motion.
  std::vector<TrajectoryPoint> trajectory;     ///< Timed, from t = 0.
  double planning_time_s = 0.0;                ///< Wall time spent on this item [s].
};

/// The motions of a whole plan.
struct MotionResult {
  std::vector<ItemMotion> items;  ///< In packing sequence order.
  int succeeded = 0;              ///< Items with status Success.
  int attempted = 0;              ///< Packed items tried.
  double time_s = 0.0;            ///< Wall time [s].
  long collision_checks = 0;      ///< Collision queries.
};

/// The motions' status (core/status.hpp): ok when every attempted item has a valid motion,
/// failed when none has (or none was attempted), partial in between.
Status status_of(const MotionResult& result);

/// Progress: called after each item.
using MotionProgress = std::function<void(const ItemMotion&)>;

/// Plan the motion of every packed item of `plan`, in its sequence. Items whose motion fails
/// are not placed (later items plan without them) and keep their failure status. `reach`
/// (optional) rejects unreachable targets before planning.
MotionResult plan_motions(const RobotCell& cell, const Order& order, const Plan& plan,
                          const MotionOptions& options = {}, const ReachabilityMap* reach = nullptr,
                          const MotionProgress& progress = {});

/// Independent check of one item's motion: its segments re-validated densely (steps of at
/// most 5 mm of conservative robot travel and 0.005 rad) against a fresh collision world with
/// the given placed boxes and no safety margins, plus joint position and velocity limits of the
/// trajectory. Returns an empty string if valid, else what is wrong.
std::string validate_item_motion(const RobotCell& cell, const Order& order, const Plan& plan,
                                 const ItemMotion& motion, const std::vector<int>& placed_before,
                                 const MotionOptions& options = {});

/// The load of an item of `mass` and placed `size` hanging at rest from a horizontal cup on the
/// centre of its vertical face with outward normal `normal` (container axes), as a share of
/// the cup's holding force without the safety factor (the executor's drop criterion): the
/// weight is the shear, its moment about the lip (half the item's depth behind the face) peels
/// the cup. plan_motions() does not try a side face over SuctionModel::max_load (0.85).
double side_grasp_static_load(const SuctionModel& suction, double mass, const Vec3& size, const Vec3& normal);

/// The arrangement's cheap test of a side grasp (robopack/motion/replan.hpp): whether the cup
/// pitched sideways (`side_cell`: the cell with the tool's joints at
/// side_grasp_tool_joints()) on the centre of vertical face `face` (index into
/// arrange::kSideFaces: +x, -x, +y, -y) of an item occupying `box` (container frame) reaches
/// the pre-place pose (the item's bottom options.clearance above the rim; plan_motions() also
/// clears the placed items), free of collision in `world` (the side cell's, with what it
/// holds: the container for the arrangement), and the straight descent from there to the
/// place, and the retreat (backing off the face, then up), as plan_motions() plans them (IK
/// seeded from home, then by the previous step; the descent with IK every `step` [m], joint
/// jumps allowed in proportion). Returns "" when it does, else the reason ("no IK at the
/// pre-place pose", "descent to the place: ...", "retreat from the face: ...").
std::string side_grasp_descent_check(const RobotCell& side_cell, CollisionWorld& world, const Order& order, const Aabb& box,
                                     int face, const MotionOptions& options = {}, double step = 0.01);

/// validate_item_motion() over a whole result (items placed in turn). Empty if all valid.
std::string validate_motions(const RobotCell& cell, const Order& order, const Plan& plan,
                             const MotionResult& result, const MotionOptions& options = {});

}  // namespace robopack::motion
