#pragma once
/// @file
/// The guarded, force-limited descent of the place motion (docs/execute.md, "Guarded
/// descent"), as a real robot cell does it with a wrist force/torque sensor: while the held
/// item goes down into the box, the sensed contact wrench on the tool and the item is
/// watched. Where the plan says a contact may come (the item's bottom passing the planned top
/// of a neighbour or a wall within GuardedDescentOptions::near of its sides, and the last
/// `final_zone` above the release) the tool goes down at `approach_speed`, braking towards
/// it. When a force above `contact_force` appears before the planned release the descent
/// stops, and the centre of pressure (where the force's line of action meets the item's
/// bottom face) tells what it is:
///
/// - from below, inside the middle of the footprint, within `support_zone` of the planned
///   release height: its support, met early (the items below are taller than planned): the
///   item is released there instead of being pushed on;
/// - towards an edge of the footprint (a neighbour's or a wall's top edge), or a side force
///   (one more horizontal than vertical: a side face's, whose direction, not its centre of
///   pressure, says the way out): the tool backs up by `backoff`, moves away from that side by
///   `step` along the box's x or y axis (touched on both sides along an axis: to the middle of
///   the room between the two contacts), comes back down and the descent goes on; at most `max_tries` times and
///   `max_offset` along an axis. If the contact persists after that, the force reaches
///   `force_limit`, or the item rests flat on something far above its planned height, it is
///   not released (releasing it there tilts it or leaves it high): the arm lifts it back up
///   the descent and the executor reports it (the operator takes it from the cup).
///
/// Only sensed quantities drive it (the contact wrench, the planned path, the joint
/// encoders' tool pose and where the item sits in the cup as the grasp planned it) and the
/// plan's own geometry (for the approach zones). The corrections are a rigid translation of
/// the tool, solved on the arm's kinematics like the pick correction
/// (robopack/sim/pick_correction.hpp) and ramped with its quintic; the planned path's timing
/// is slowed, stopped or reversed by changes of its rate, so the joint reference stays
/// smooth and on the planned path (plus the offset). The lift after a stop (and the retreat
/// after an early release) goes back up the planned descent. A top grasp's retreat is the
/// descent reversed, so it ends where the trajectory ends. A side grasp's retreat backs the
/// released cup off the face and then goes straight up: after an early release the tool backs
/// off by that same horizontal move first (the cup off the face), goes back up the descent
/// with that offset, and ends with a short joint-space blend (a quintic) to the trajectory's
/// last configuration (the same tool pose up to the arm's redundancy); after an abort (the
/// item still held) it goes back up the descent and blends.

#include "robopack/sim/guarded_descent_options.hpp"
#include "robopack/sim/pick_correction.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace robopack::sim {

/// What the sensors give each control period.
struct DescentSense {
  bool held = false;                          ///< The cup holds the item (vacuum gauge).
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< Contact force on tool and item, world [N].
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< Its moment about item_centre [N m].
  Eigen::Vector3d item_centre = Eigen::Vector3d::Zero();  ///< Where the item's centre is by the grasp (world) [m].
  Eigen::Vector2d half = Eigen::Vector2d::Zero();  ///< The item's horizontal half sizes along world x, y [m].
  double bottom = 0.0;                        ///< Its bottom face's height from item_centre [m] (< 0).
  std::string other;                          ///< The strongest contact's other body (report only).
};

/// The guard of one item's motion. Time: the executor's clock runs on; the guard keeps the
/// planned path's own time (time()), which advances with the rate it sets.
class GuardedDescent {
 public:
  /// `trajectory` with the executor's phases (mark_phases()); `kinematics` the tool's;
  /// `dt` the control period [s]. Inactive (the path played unchanged) when options are off,
  /// the trajectory has no descent starting at rest, or its retreat ends more than 0.2 m from
  /// where the descent began (neither a top grasp's nor a side grasp's).
  GuardedDescent(const GuardedDescentOptions& options, const ItemTrajectory& trajectory, ToolKinematicsFn kinematics,
                 double dt, Eigen::VectorXd lower = {}, Eigen::VectorXd upper = {});

  bool active() const { return active_; }
  /// Where a contact may come, as tool heights above the planned release [m] (low, high):
  /// the descent goes at the approach speed there (GuardedDescentOptions::approach_speed).
  void set_slow_zones(std::vector<std::pair<double, double>> zones) { zones_ = std::move(zones); }
  /// The plan's room beside the item (side_room()): room(axis, side), axis 0 x or 1 y, side 0
  /// (-) or 1 (+) [m]. With it, a contact the sensed force puts on a side where the plan has
  /// nothing within 2 `near`, while something stands within `near` of a side along the other
  /// axis, is taken for that neighbour's: the item moves away from the nearer one along that
  /// axis. An edge-on-edge contact's force, or a yawed corner's, can point along the free axis.
  void set_side_room(const Eigen::Matrix2d& room) { side_room_ = room; }
  /// The planned path's time now [s].
  double time() const { return tau_; }
  /// Advance one control period; returns the planned path's time for the next reference.
  double advance();
  /// Done when the path's time passed its end by `dwell` and the corrections are ramped out.
  bool finished(double dwell) const;
  /// Correct the planned reference at time() (q, q̇, q̈ of the path at that time) for the
  /// path's rate and the tool's offset.
  void modify(Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd);
  /// Read the sensors after a period; returns true once when the item is to be released
  /// now (its support met early).
  bool sense(const DescentSense& s);
  /// Going back up the descent (after an early release or an abort): the retreat.
  bool reversing() const {
    return state_ == State::Retreat || state_ == State::Lift || state_ == State::BackOff || state_ == State::Blend;
  }
  /// The retreat is the descent reversed (a top grasp); false: a side grasp's (back off, up).
  bool reversible() const { return reversible_; }
  /// The attempt was given up: the item is still held, lifted back to the pre-place.
  bool aborted() const { return aborted_; }

  const std::vector<DescentCorrection>& corrections() const { return corrections_; }
  /// The tool's horizontal offset now (world) [m].
  Eigen::Vector3d offset() const { return offset_; }
  /// Largest residual of the offset's kinematic solution [m].
  double max_residual() const { return max_residual_; }

 private:
  enum class State { Follow, Stopping, Up, Side, Down, Resume, Released, BackOff, Retreat, Lift, Blend, End };
  double height_at(double tau) const;
  void set_rate(double target, double duration);
  void start_offset(const Eigen::Vector3d& target, double duration);
  Eigen::Vector3d offset_at(double t, Eigen::Vector3d* v, Eigen::Vector3d* a) const;
  void begin_retreat(State s);
  void give_up(const std::string& why);            // an Abort correction; lift away
  void touch(double force, const DescentSense& s);  // the descent met something: stop
  /// Stopped on a contact: released on support (true), given up, or moved aside (false).
  bool classify_stop();
  /// Aside along `axis` towards `sign` by a step, or to the middle of the room found so far.
  void move_aside(int axis, double sign);

  GuardedDescentOptions opt_;
  const ItemTrajectory* tr_;
  ToolKinematicsFn kin_;
  double dt_;
  Eigen::VectorXd lower_, upper_;
  bool active_ = false;
  // A side grasp's retreat: not the descent reversed. backoff_: the retreat's horizontal move
  // off the face (world) [m]; the blend: q from blend_from_ to the trajectory's last q.
  bool reversible_ = true;
  Eigen::Vector3d backoff_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd last_q_, blend_from_;
  double blend_t0_ = 0.0, blend_T_ = 1.0;
  double t_descent_ = 0.0, t_release_ = 0.0, t_end_ = 0.0;
  std::vector<std::pair<double, double>> zones_;
  std::optional<Eigen::Matrix2d> side_room_;
  double speed_cap(double tau) const;
  double path_speed(double tau) const;  // the planned path's vertical speed per unit of its time
  std::vector<double> h_t_, h_z_;  // planned tool height above the release along the descent
  // clock and path time
  long steps_ = 0;
  double clock_ = 0.0, tau_ = 0.0;
  bool pristine_ = true;  // τ = steps·dt exactly until the first reaction
  // the rate of the path's time: a quintic change from rate0_ to rate1_ over [rate_t0_, rate_t0_ + rate_T_]
  double rate0_ = 1.0, rate1_ = 1.0, rate_t0_ = 0.0, rate_T_ = 1.0;
  double rate_ = 1.0, rate_dot_ = 0.0;
  // speed_cap() low-passed: the planned path's vertical speed it divides by is piecewise
  // constant between the trajectory's samples, so the raw cap jumps at every sample.
  double cap_ = 1.0;
  // the tool's offset (world translation): quintic from off0_ to off1_ over [off_t0_, off_t0_ + off_T_]
  Eigen::Vector3d side_target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d off0_ = Eigen::Vector3d::Zero(), off1_ = Eigen::Vector3d::Zero(), offset_ = Eigen::Vector3d::Zero();
  double off_t0_ = 0.0, off_T_ = 1.0;
  Eigen::VectorXd dq_;  // the offset's joint correction at the last modify() (warm start)
  double max_residual_ = 0.0;
  State state_ = State::Follow;
  double state_t0_ = 0.0;
  int tries_ = 0;
  // The room found along x, y: blocked at and below lo_, at and above hi_ (offsets) [m].
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(-2.0), hi_ = Eigen::Vector2d::Constant(2.0);
  bool aborted_ = false, ramped_out_ = false;
  bool squeezing_ = false;  // no room found: going down between the contacts (squeeze_force)
  double peak_ = 0.0;
  DescentSense peak_sense_;
  double touch_time_ = 0.0, touch_height_ = 0.0;
  std::vector<DescentCorrection> corrections_;
};

/// A box of the plan: centre and full sizes, container frame [m].
struct PlannedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// Where the item `item` (its planned box) may meet something on its way down, from the plan
/// alone: the planned tops of the `placed` boxes and of the container's walls (inner sizes
/// `container`, walls at x = 0, X and y = 0, Y) that stand within `near` of its sides, as tool
/// heights above its planned release (its bottom `release_gap` above its planned pose), each
/// widened by 4 mm below and 8 mm above (the heights of real stacks vary).
std::vector<std::pair<double, double>> contact_zones(const PlannedBox& item, const std::vector<PlannedBox>& placed,
                                                     const Eigen::Vector3d& container, double release_gap, double near);

/// The planned gap beside `item` on each side [m]: room(axis, side) for axis 0 (x) or 1 (y),
/// side 0 (towards -) or 1 (towards +), to the nearest container wall (inner sizes `container`)
/// or `placed` box that overlaps it along the other axis and reaches above its bottom (a box
/// entirely below it is not beside it, one diagonal to it neither); the wall's when nothing is
/// nearer. A box the plan puts into it (overlapping it along both axes) counts, with a
/// negative gap, along the axis of the smaller overlap, on the side of its centre.
Eigen::Matrix2d side_room(const PlannedBox& item, const std::vector<PlannedBox>& placed,
                          const Eigen::Vector3d& container);

/// The reactions in words: "item 8 (Tissue box) touched item 5 (Snack) during descent at
/// t = 41.2 s, 3.1 N, 12.0 mm above the planned release; moved 1.5 mm away (-y)", joined by
/// "; then" ("subject" is the item's label).
std::string describe_corrections(const std::string& subject, const std::vector<DescentCorrection>& corrections);

}  // namespace robopack::sim
