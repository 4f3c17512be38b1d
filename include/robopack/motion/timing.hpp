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
/// moves): at rest at its ends, and through each inner vertex no faster than
/// min_j(a_max,j dt / |Δu_j|, sqrt(a_max,j ℓ / |Δu_j|)) (Δu: the change of the unit joint
/// direction there, ℓ: the mean length of its two pieces, dt: the sample period), so that a
/// joint whose direction turns or reverses at a vertex changes its sampled velocity by at most
/// its acceleration limit over one period (the samples spread the polyline's instantaneous
/// velocity change over one period) and no faster than the vertex's curvature allows;
/// between the vertices the speed follows the largest profile within these caps
/// (accelerate, cruise, decelerate per piece). On a polyline without direction changes this
/// is the single trapezoid.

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
