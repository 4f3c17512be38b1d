#pragma once
/// @file
/// What a suction cup can hold, and the payload-aware time scaling of held-item motions.
///
/// Model (the same as the MuJoCo executor's, src/sim/execute.cpp): the cup holds with
/// F_hold = vacuum × lip area (π d² / 4). The cup exerts on the held item the force
/// F = m (a − g) (a: acceleration of the item's centre of mass); with n the cup axis (pointing
/// from the cup into the item) it carries the pull T = −F·n, the shear S = |F − (F·n) n| and,
/// the centre of mass lying on the cup axis at the lever L from the lip, the bending moment
/// B = L S. The cup lets go when T + 2 B / r > F_hold (r: lip radius) or S > μ (F_hold − T).
/// With a safety factor k, the capacity used is F_hold / k (industrial practice for vacuum
/// grippers: k ≥ 1.5 for horizontal and k ≥ 2 for vertical or tilting moves, e.g. Schmalz's
/// and Festo's gripper sizing guides; default 2).
///
/// With the cup vertical and a lateral acceleration a, T = m g and S = m a, so the allowed
/// lateral acceleration is a = min((F_hold/k − m g) r / (2 m L), μ (F_hold/k − m g) / m).
/// A tilt θ at rest loads the cup with S = m g sin θ and B = m g L sin θ.

#include "robopack/arrange/grasp_filter.hpp"
#include "robopack/motion/cell.hpp"
#include "robopack/motion/timing.hpp"
#include "robopack/robot/model.hpp"

#include <functional>
#include <vector>

namespace robopack::motion {

using robot::Pose;
using robot::Vec3;

/// Standard gravity [m/s²].
inline constexpr double kGravity = 9.81;

/// A suction cup's capacity.
struct SuctionModel {
  double cup_diameter = 0.040;  ///< Lip diameter [m] (see tool_cup_diameter()).
  double vacuum = 60e3;         ///< Vacuum (pressure difference) [Pa].
  double friction = 0.5;        ///< Lip friction coefficient μ.
  double safety_factor = 2.0;   ///< Capacity used = F_hold / safety_factor (≥ 1).
  /// The largest load a held motion may put on the cup, as a share of F_hold itself (without
  /// the safety factor), in (0, 1]: the margin for the dynamics this model leaves out (the
  /// servos' tracking error, the item's rotational inertia, the lip's torsion). A motion the
  /// safety factor cannot be kept on (a side grasp's or tilted item's weight alone over the
  /// capacity) is slowed down to at most this and is not emitted above it; a side face whose
  /// static load is over it is not used (and the arrangement's cup filter, arrange::CupOptions::
  /// max_load, keeps no orientation that needs one). 0.85: in MuJoCo the side grasps, the
  /// motions planned near the limit, peaked at 1.05–1.09 × this model's load (docs/motion.md
  /// "Suction load margin").
  double max_load = 0.85;

  /// F_hold = vacuum × π d² / 4 [N] (without the safety factor).
  double holding_force() const;
  /// The largest suction_load_ratio() (the load over F_hold / safety_factor) a held motion may
  /// reach: max_load × safety_factor.
  double load_limit() const { return max_load * safety_factor; }
  /// Throws robopack::Error naming the bad field ("suction.<field>").
  void validate() const;
};

/// The diameter of the tool's collision cylinder named "cup" (2 r) in `model`, or `fallback`
/// when there is none [m].
double tool_cup_diameter(const robot::Model& model, double fallback = 0.040);

/// The cups `cell` offers, smallest first [m]: its tool rack's (Cell::rack), or the tool's own
/// cup (tool_cup_diameter()) when it has no rack.
std::vector<double> cell_cups(const RobotCell& cell);

/// The arrangement's cup filter options (arrange::CupOptions) of each lip diameter of
/// `diameters` [m], with the holding force `suction` gives at that diameter: the vertical faces
/// and the top faces must hold the item's weight within suction.max_load of it, as
/// plan_motions() and the executor judge it.
std::vector<arrange::CupOptions> cup_options(const std::vector<double>& diameters, const SuctionModel& suction);

/// The cup's load as a share of its capacity F_hold / safety_factor (≤ 1 holds) for an item of
/// `mass` [kg] whose centre of mass lies `lever` [m] from the lip along the cup axis `axis`
/// (unit, from the cup into the item), accelerating at `acceleration` [m/s², world, z up].
/// Infinite when the pull alone exceeds the capacity.
double suction_load_ratio(const SuctionModel& suction, double mass, double lever, const Vec3& axis,
                          const Vec3& acceleration);

/// The lateral acceleration of the item's centre of mass the cup holds with its axis vertical
/// (see the file comment) [m/s²]; 0 when the weight alone exceeds the capacity.
double allowed_acceleration(const SuctionModel& suction, double mass, double lever);

/// The held item, for timing and tilt checks.
struct HeldPayload {
  Pose X_tip_com = Pose::Identity();  ///< Pose of the item's centre of mass (box centre) in the tip frame.
  double mass = 0.0;                  ///< [kg].
};

/// The angle of the held item's up axis (its z) from the world's up [rad]: for a top grasp
/// the cup axis's tilt from vertical. `X_world_tip` is the tool pose.
double item_tilt(const Pose& X_world_tip, const HeldPayload& payload);

/// Largest item_tilt() along a joint-space polyline, checked at the vertices and in between
/// at joint steps of at most `max_step` [rad].
double max_item_tilt(const robot::Model& model, const Pose& X_world_base, const std::vector<VecX>& path,
                     const HeldPayload& payload, double max_step = 0.01);

/// Outcome of time_parameterize_held().
struct HeldTiming {
  double duration = 0.0;           ///< [s].
  double time_scale = 1.0;         ///< Uniform time scaling s applied (accelerations scale by 1/s²).
  double peak_acceleration = 0.0;  ///< Peak acceleration of the item's centre of mass after scaling [m/s²].
  double peak_load_ratio = 0.0;    ///< Peak suction_load_ratio() after scaling (≤ 1 holds).
  double static_load_ratio = 0.0;  ///< Peak load ratio of the poses alone (at rest; from the tilt).
};

/// time_parameterize() of a segment along which the item is held, slowed down uniformly
/// until the cup holds it: the trajectory is sampled, the acceleration of the item's centre
/// of mass is found as measure_held_load() does, on the executor's reference, and the
/// smallest time scale s in [1, max_time_scale] is searched (bisection) for which the peak
/// suction_load_ratio() of the sampled accelerations divided by s² is at most 1 (or, when the
/// poses alone overload the cup, at most 1.1 × that static load, capped at
/// SuctionModel::load_limit() when the static load is below it; the result reports it). The
/// scaled segment is time_parameterize() with limits v/s and a/s², which is the same profile
/// s times slower. The scaled segment is measured again; where the path's joint velocity
/// turns at a vertex the sampled acceleration falls only as 1/s, so while the measured load is
/// over the target s grows by 15 % steps (up to max_time_scale). `stops`: vertices (increasing, inside the path) where the motion comes to
/// rest, each stretch between them timed on its own. Appends to `out` like time_parameterize().
HeldTiming time_parameterize_held(const robot::Model& model, const Pose& X_world_base, const std::vector<VecX>& path,
                                  const std::vector<std::size_t>& stops, const VecX& v_max, const VecX& a_max,
                                  bool stop_at_vertices, double t0, double dt,
                                  const SuctionModel& suction, const HeldPayload& payload, double max_time_scale,
                                  std::vector<TrajectoryPoint>& out);

/// Peak acceleration of the item's centre of mass [m/s²] and peak suction_load_ratio() along a
/// sampled trajectory as the executor plays it: its joint reference is the cubic Hermite curve
/// through the samples' positions and velocities (src/sim/execute.cpp), taken at 4 points per
/// sample period, and the accelerations are second differences of forward kinematics over those
/// points (non-uniform spacing allowed).
void measure_held_load(const robot::Model& model, const Pose& X_world_base, const std::vector<TrajectoryPoint>& traj,
                       const SuctionModel& suction, const HeldPayload& payload, double& peak_acceleration,
                       double& peak_load_ratio);

/// The tool's pose in the world at joint configuration q: the forward kinematics the load of a
/// held motion is measured on (robot::forward_kinematics of the planner's model, or the
/// executor's own model of the same arm).
using ToolPoseFn = std::function<Pose(const VecX& q)>;

/// What measure_held_load() measures, kept to be evaluated at other time scales: the
/// acceleration of the item's centre of mass and the cup axis at every point of the executor's
/// reference (4 per sample period), the item's mass and its lever.
struct HeldLoadTrack {
  std::vector<Vec3> acceleration;  ///< Of the centre of mass [m/s², world].
  std::vector<Vec3> axis;          ///< The cup axis (unit, world).
  double mass = 0.0;               ///< [kg].
  double lever = 0.0;              ///< The centre of mass's distance from the lip [m].
};

/// The track of `traj` with the tool poses `X_world_tool` (see measure_held_load()).
HeldLoadTrack held_load_track(const ToolPoseFn& X_world_tool, const std::vector<TrajectoryPoint>& traj,
                              const HeldPayload& payload);

/// Peak suction_load_ratio() along the track played `time_scale` (≥ 1) times slower along the
/// same path (every time stretched by it: the accelerations divided by its square).
double peak_load_ratio(const HeldLoadTrack& track, const SuctionModel& suction, double time_scale = 1.0);

/// The smallest time scale s in [1, max_time_scale] with peak_load_ratio(track, suction, s) at
/// most `target` (bisection to 1e-3, the upper end kept); max_time_scale when even that is
/// over it (the poses alone, at rest, overload the cup), 1 when the track is within it.
double time_scale_for_load(const HeldLoadTrack& track, const SuctionModel& suction, double target,
                           double max_time_scale);

}  // namespace robopack::motion
