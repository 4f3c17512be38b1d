#pragma once
/// @file
/// Options of the physics check (`robopack verify`): how the packing is simulated in
/// MuJoCo, what counts as "as planned", and which pictures to render. SI units, radians.

#include "robopack/core/geometry.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace robopack::sim {

/// One phase of the transport profile: the container is accelerated horizontally with a
/// constant acceleration for a while. Consecutive phases form a piecewise-constant
/// acceleration profile that must bring the container back to rest.
struct TransportPhase {
  Vec2 acceleration = Vec2::Zero();  ///< Container acceleration along (x, y) [m/s^2].
  double duration = 0.0;             ///< How long the acceleration is held [s], > 0.
};

/// The default transport: 3 m/s^2 along +x for 0.3 s, -3 m/s^2 back to rest, then the same
/// along y (a conveyor start and stop, then a turn). Peak speed 0.9 m/s.
std::vector<TransportPhase> default_transport();

/// Per axis (x, y), the side the last phase of `profile` with an acceleration along that axis
/// throws the items towards, relative to the container: -sign of that acceleration (+1: towards
/// +x / +y), 0 if no phase accelerates along the axis. The default transport ends both axes
/// braking, (+1, +1). For arrange::PlannerOptions::tip_last_push.
Vec2 last_push(const std::vector<TransportPhase>& profile);

/// Which pictures to render (headless, EGL). Off by default.
struct RenderOptions {
  bool final_views = false;  ///< Render the final state from a few viewpoints.
  bool per_step = false;     ///< Also render one picture after each item has settled.
  int width = 800;           ///< Picture width [px], 16..4096.
  int height = 600;          ///< Picture height [px], 16..4096.

  bool enabled() const { return final_views || per_step; }
};

/// How the plan is checked in simulation. Defaults follow a careful robot placing items on
/// a cardboard floor and a box moved on a conveyor.
struct VerifyOptions {
  // --- physics
  double timestep = 0.002;        ///< Simulation time step [s], in (0, 0.01].
  double friction = 0.5;          ///< Sliding friction coefficient, item-item and item-container [-], > 0.
  /// Ratio of the frictional to the normal contact impedance (MuJoCo's `impratio`) [-], >= 1.
  /// MuJoCo's contacts are soft; at its default 1 the friction is as soft as the normal
  /// contact, and a box stacked on a light one creeps by millimetres under a transport far
  /// below the friction limit (a 373 g box on a 20 g one: 4 mm in the default transport).
  /// 10 makes such sticking contacts hold (< 0.1 mm) without changing the friction limit,
  /// so what should slide still slides (docs/physics.md, "Contact softness"). Shared by
  /// verify() and execute(): both build their model with build_scene().
  double impratio = 10.0;
  std::optional<double> wall_thickness;  ///< Container wall and floor thickness [m]; unset: the order's.
  double container_mass = 1000.0; ///< Mass of the container body on its slide joints [kg], > 0 (large: the profile is imposed).

  // --- placing
  double release_gap = 0.002;     ///< Height above its planned pose an item is released from [m], >= 0.
  double settle_min_time = 0.1;   ///< Minimum time simulated after each release [s], >= 0.
  double settle_max_time = 1.0;   ///< Maximum time simulated after each release [s], >= settle_min_time.
  double rest_linear_speed = 0.005;   ///< An item is at rest below this speed [m/s], > 0.
  double rest_angular_speed = 0.05;   ///< ... and below this angular speed [rad/s], > 0.

  // --- transport
  std::vector<TransportPhase> transport = default_transport();  ///< Acceleration profile; may be empty.
  double final_settle_time = 0.5;  ///< Time simulated after the transport [s], >= 0; then up to settle_max_time more until all items are at rest.

  // --- verdict
  double position_tolerance = 0.005;       ///< "Within tolerance": position error at most this [m], > 0.
  double orientation_tolerance = 0.05236;  ///< ... and orientation error at most this [rad] (3 deg), > 0.
  double topple_tilt = 0.2618;             ///< An item toppled if its tilt exceeds this [rad] (15 deg), > 0.
  double stable_displacement = 0.02;       ///< The packing is stable if no item moved more than this [m], > 0 (and none toppled, all at rest).

  // --- pictures
  RenderOptions render;  ///< Pictures to render; none by default.

  /// Throws robopack::Error naming the first bad field and its value.
  void validate() const;
};

/// The most simulation steps the physics check runs (docs/validation.md): about 100x those of
/// a 40-item plan at the default time step and settling.
inline constexpr double kMaxVerifySteps = 5e6;

/// The most steps verify() of `items` items with `options` can take (each item's settling at
/// most settle_max_time, the transport, the final settling). Throws robopack::Error if it is
/// above kMaxVerifySteps, naming the time step.
double verify_steps(std::size_t items, const VerifyOptions& options);

}  // namespace robopack::sim
