#pragma once
/// @file
/// Reading the executor's inputs: the motion planner's trajectory file
/// ("robopack.trajectory/1", docs/motion.md) and the cell file ("robopack.cell/1",
/// data/cells/default.json; lengths in m, angles in degrees, relative URDF paths resolved
/// against the cell file's folder). Errors name the file, the JSON path and the problem.

#include "robopack/core/order.hpp"
#include "robopack/sim/execute.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace robopack::sim {

/// The trajectories of the items whose motion succeeded, with grasp/release times and
/// phases from their waypoints (mark_phases()). `order` checks the item indices and ids.
std::vector<ItemTrajectory> parse_trajectories(const std::string& json_text, const Order& order,
                                               const std::string& source = "trajectory");

/// The same from the trajectory document as a JSON value (io::motion_to_json() of the motion
/// planner's result): the executor plays the motions exactly as the trajectory file holds them
/// (6 decimals), so `robopack execute` of a run folder's files reproduces `pack`'s execution.
std::vector<ItemTrajectory> trajectories_from_json(const nlohmann::json& document, const Order& order,
                                                   const std::string& source = "trajectory");

/// Read a trajectory file (see parse_trajectories()).
std::vector<ItemTrajectory> read_trajectory_file(const std::filesystem::path& path, const Order& order);

/// The trajectory file's "plan_digest" (io::plan_digest() of the plan `motion` planned for);
/// empty if the file has none (older files). Throws robopack::Error if it is not a string.
std::string parse_trajectory_plan_digest(const std::string& json_text, const std::string& source = "trajectory");

/// Read a trajectory file's plan digest (see parse_trajectory_plan_digest()).
std::string read_trajectory_plan_digest(const std::filesystem::path& path);

/// The motion planner's reason for each item it gave no trajectory: the trajectory file's
/// items with "success" false (not those the plan leaves out), order index -> "<status>:
/// <message>". `order` checks the indices.
std::map<int, std::string> parse_motion_failures(const std::string& json_text, const Order& order,
                                                 const std::string& source = "trajectory");

/// The same from the trajectory document as a JSON value.
std::map<int, std::string> motion_failures_from_json(const nlohmann::json& document, const Order& order,
                                                     const std::string& source = "trajectory");

/// Read a trajectory file's motion failures (see parse_motion_failures()).
std::map<int, std::string> read_motion_failures(const std::filesystem::path& path, const Order& order);

/// Add the motion planner's reason (`why`, by order index) to the explanation of each item of
/// `result` that had no trajectory ("... the motion planner gave no trajectory (<why>)"), and
/// to the same sentence in result.failures.
void explain_missing_motions(ExecutionResult& result, const std::map<int, std::string>& why);

/// Parse a cell; relative paths are resolved against `base_dir`.
ExecutionCell parse_execution_cell(const std::string& json_text, const std::filesystem::path& base_dir,
                                   const std::string& source = "cell");

/// Read a cell file (see parse_execution_cell()).
ExecutionCell read_execution_cell(const std::filesystem::path& path);

/// The bundled default cell (`data/cells/default.json` of the source tree).
std::filesystem::path default_execution_cell_path();

}  // namespace robopack::sim
