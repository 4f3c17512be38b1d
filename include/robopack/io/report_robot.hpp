#pragma once
/// @file
/// The robot in the HTML report: the arm's links as simple shapes (its URDF collision
/// geometry: boxes, cylinders, capsules, spheres) and, for every item's timed joint
/// trajectory of a trajectory file ("robopack.trajectory/1", docs/motion.md), the links'
/// poses in the container frame sampled at a fixed interval, computed by forward kinematics
/// (robot::forward_kinematics). The viewer animates the arm with them (docs/viewer.md).

#include "robopack/motion/cell.hpp"

#include <nlohmann/json.hpp>

namespace robopack::io {

/// The arm's drawing and animation: {"name", "links": [{"name", "shapes": [{"kind", "size",
/// "pose"}]}], "obstacles": [{"name", "size", "pose"}], "dt", "items": [{"id", "duration_s",
/// "frames": [[pose of every link] every dt]}]}; a pose is [x, y, z, qw, qx, qy, qz] in the
/// container frame [m]. Items without a trajectory are left out. Throws robopack::Error
/// naming the JSON path if a trajectory's joint values do not match the arm, or if
/// `sample_dt` [s] is not > 0.
nlohmann::json robot_animation_json(const motion::RobotCell& cell,
                                    const nlohmann::json& trajectories, double sample_dt = 0.1);

}  // namespace robopack::io
