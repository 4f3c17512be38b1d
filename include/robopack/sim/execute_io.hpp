#pragma once
/// @file
/// Reading the executor's inputs: the motion planner's trajectory file
/// ("robopack.trajectory/1", docs/motion.md) and the cell file ("robopack.cell/1",
/// data/cells/default.json; lengths in m, angles in degrees, relative URDF paths resolved
/// against the cell file's folder). Errors name the file, the JSON path and the problem.

#include "robopack/core/order.hpp"
#include "robopack/sim/execute.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::sim {

/// The trajectories of the items whose motion succeeded, with grasp/release times and
/// phases from their waypoints (mark_phases()). `order` checks the item indices and ids.
std::vector<ItemTrajectory> parse_trajectories(const std::string& json_text, const Order& order,
                                               const std::string& source = "trajectory");

/// Read a trajectory file (see parse_trajectories()).
std::vector<ItemTrajectory> read_trajectory_file(const std::filesystem::path& path, const Order& order);

/// Parse a cell; relative paths are resolved against `base_dir`.
ExecutionCell parse_execution_cell(const std::string& json_text, const std::filesystem::path& base_dir,
                                   const std::string& source = "cell");

/// Read a cell file (see parse_execution_cell()).
ExecutionCell read_execution_cell(const std::filesystem::path& path);

/// The bundled default cell (`data/cells/default.json` of the source tree).
std::filesystem::path default_execution_cell_path();

}  // namespace robopack::sim
