#pragma once
/// @file
/// The settings and the report of the guarded descent (robopack/sim/guarded_descent.hpp),
/// apart so that robopack/sim/execute.hpp can hold them.

#include <Eigen/Core>

#include <string>

namespace robopack::sim {

/// One reaction of the guard.
struct DescentCorrection {
  enum class Kind {
    Touch,    ///< A contact before the planned height: stopped, moved away, went on.
    Support,  ///< The support met early: stopped and released there.
    Abort,    ///< The contact persisted (or the force reached the limit): lifted, not released.
  } kind = Kind::Touch;
  double time = 0.0;          ///< Time in the item's motion when the force crossed the threshold [s].
  double force = 0.0;         ///< Peak sensed force of this contact [N].
  double height = 0.0;        ///< The planned tool height above the planned release then [m].
  Eigen::Vector2d move = Eigen::Vector2d::Zero();  ///< Horizontal tool move (world) [m] (Touch).
  std::string other;          ///< What was touched (for the report only: the sensor does not know it).
  std::string reason;         ///< Abort: why.
};

/// The guard's settings.
struct GuardedDescentOptions {
  bool enabled = true;          ///< Off: the planned descent is played as it is.
  /// Sensed upward force (the item blocked from below: an edge or its support) that stops the
  /// descent [N], > 0. A side force alone (the item sliding down along a neighbour's or a
  /// wall's face) does not: it does not push the cup on.
  double contact_force = 3.0;
  double force_limit = 80.0;    ///< A force this large (the cup's holding force) ends the attempt (lift, report) [N], > contact_force.
  double step = 0.0015;         ///< Horizontal move per try [m], > 0.
  double max_offset = 0.004;    ///< Bound of the total horizontal move along each axis [m], >= step.
  int max_tries = 5;            ///< Touches corrected before giving up, >= 1.
  double backoff = 0.003;       ///< The tool backs up this much before moving sideways [m], >= 0.
  double support_zone = 0.015;  ///< A force from below within this of the planned release height may be the support [m], >= 0.
  double stop_time = 0.03;      ///< Time to stop the planned path's progress [s], > 0.
  double move_time = 0.12;      ///< Time of each correcting move (up, sideways, down) [s], > 0.
  /// The approach speed where a contact may come: the tool goes down at most this fast
  /// [m/s] (> 0) while the item's bottom passes the planned top of a neighbour or a wall
  /// within `near` of its sides, and in the last `final_zone` above the release; elsewhere the
  /// planned speed, braking at `braking` [m/s^2] (> 0) towards these zones.
  double approach_speed = 0.02;
  double braking = 1.0;
  double near = 0.004;          ///< [m], >= 0.
  double final_zone = 0.008;    ///< [m], >= 0.
  /// Below the top of such a neighbour or wall the item slides down along its face (or just
  /// off it): with slide_speed > 0 the tool goes down at most this fast there [m/s] (>= 0;
  /// 0: the planned speed). MuJoCo's pyramidal friction cone turns a sliding contact's speed
  /// into a push off the face (about m mu v 2/timeconst: 44 N on a 1.9 kg bottle sliding down
  /// a wall at 0.45 m/s, in one step), which the cup's weld takes as a peel. 0.1 m/s by
  /// default since 24 Dec 2026 (0 before): over three noise seeds of the 100-order study it
  /// placed 10 more items per seed on average (no drop in any), for 11 % more robot time
  /// (docs/execute.md, "Guarded descent" and "Three noise seeds").
  double slide_speed = 0.1;
  /// Touched on both sides with no room left between the contacts (less than a fifth of a
  /// step): with squeeze_force > 0 the item goes to the middle and down again, stopping only at
  /// this sensed upward force [N] (> contact_force and < force_limit, or 0), so that it pushes
  /// apart the neighbours it is a fraction of a millimetre too wide for; stopped again, it gives
  /// up. 0: it gives up at once (the behaviour before 24 Dec 2026). 20 N by default: a quarter
  /// of the cup's holding force, four times what slides a 1 kg neighbour (mu 0.5); over three
  /// noise seeds of the 100-order study it placed 3.3 items more per seed (docs/execute.md).
  double squeeze_force = 20.0;

  /// Throws robopack::Error naming the first bad field and its value.
  void validate() const;
};

}  // namespace robopack::sim
