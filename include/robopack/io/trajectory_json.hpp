#pragma once
/// @file
/// The trajectory format (JSON, "robopack.trajectory/1", see docs/motion.md): per item the
/// status (and reason of failure), the chosen cup rotation θz, the key waypoints, the
/// geometric segments and the timed joint trajectory (t, q, q̇) in s, rad and rad/s.

#include "robopack/core/order.hpp"
#include "robopack/motion/planner.hpp"

#include <nlohmann/json.hpp>

namespace robopack::io {

/// The motions as JSON.
nlohmann::json motion_to_json(const Order& order, const motion::RobotCell& cell,
                              const motion::MotionResult& result);

}  // namespace robopack::io
