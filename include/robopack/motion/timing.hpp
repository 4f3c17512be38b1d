#pragma once
/// @file
/// Time parameterisation of joint-space polylines within velocity and acceleration limits.
///
/// Method: the path is followed along its arc length s (Euclidean in joint space) with a
/// trapezoidal velocity profile ṡ(t) (accelerate at the largest feasible rate, cruise,
/// decelerate; a triangle when the path is too short to reach the cruise speed). All joints
/// follow the same s(t), so they are synchronised and move along the polyline exactly. The
/// bounds of ṡ and s̈ are the tightest over all pieces and joints of v_max,j / |dq_j/ds| and
/// a_max,j / |dq_j/ds|, so joint velocities and, within each piece, accelerations respect the
/// limits. With `stop_at_vertices` every piece gets its own profile (rest at each vertex:
/// exact limits everywhere, used for the planned paths that have few vertices); without,
/// one profile spans the whole polyline (used for the finely sampled straight Cartesian
/// moves, whose direction changes between pieces are small).

#include "robopack/robot/model.hpp"

#include <vector>

namespace robopack::motion {

using robot::VecX;

/// One sample of a timed trajectory.
struct TrajectoryPoint {
  double t = 0.0;  ///< Time [s].
  VecX q;          ///< Positions [rad].
  VecX qd;         ///< Velocities [rad/s].
};

/// Time-parameterise `path` (at least one vertex) starting at time `t0`, sampled every `dt`
/// [s] plus the last vertex. Appends to `out` (without repeating a point at t0 if `out`
/// already ends there). Returns the duration [s]. Throws robopack::Error on bad limits.
double time_parameterize(const std::vector<VecX>& path, const VecX& v_max, const VecX& a_max,
                         bool stop_at_vertices, double t0, double dt,
                         std::vector<TrajectoryPoint>& out);

}  // namespace robopack::motion
