#pragma once
/// @file
/// Whether a cell can work at all, checked before any planning: the arm reaches the box (some
/// corner of it; corners out of reach while others are not are warnings) and the pick station
/// top-down, its joint limits leave a top-down pose over the box, and the robot at home (with
/// its tool) is free of collision. `robopack cell check` prints the report;
/// the planner's callers refuse a cell with problems (refuse_unworkable_cell()).

#include "robopack/motion/cell.hpp"
#include "robopack/motion/collision.hpp"

#include <string>
#include <vector>

namespace robopack::motion {

/// Options of check_cell().
struct CellCheckOptions {
  double corner_inset = 0.03;      ///< Box corners checked this far in from the walls [m] (an item's centre is never nearer).
  double low_item = 0.035;         ///< The tool centre point this far above the box floor / pick frame for the lowest grasp [m].
  double high_item = 0.25;         ///< ... and this far for the tallest item [m].
  double share_step = 0.04;        ///< Grid step of the reachable share of the box [m].
  int yaw_steps = 8;               ///< Tool yaws about the vertical tried at each point.
  int reach_samples = 20000;       ///< Random configurations for the reach estimate (seeded).
  std::uint64_t seed = 1;          ///< Seed of the reach estimate.
};

/// What check_cell() found.
struct CellReport {
  std::string robot;               ///< The arm's URDF robot name.
  int joints = 0;                  ///< Moving joints of the arm.
  std::string ik_solver;           ///< "srs", "ur" or "numeric".
  std::string ik_why;              ///< Why the analytical solvers did not fit (numeric only).
  double reach = 0.0;              ///< Largest distance of the tool flange from the first joint's axis point [m] (sampled).
  double reach_tool = 0.0;         ///< ... of the tool centre point [m].
  double box_share = 0.0;          ///< Share of the box's grid points (tool centre from low_item above the floor to
                                   ///< high_item above the rim) with a top-down IK solution at some yaw.
  Vec3 rack_tip = Vec3::Zero();    ///< The cup's lip centre (the tool centre point) with the arm at the tool rack, world [m].
  std::vector<std::string> problems;  ///< Why the cell cannot work (empty: it can).
  std::vector<std::string> warnings;  ///< What loading noticed, and box corners out of reach while others are not.
};

/// Check `cell` for a container of inner size `container_size` [m].
CellReport check_cell(const RobotCell& cell, const Vec3& container_size, const CollisionOptions& collision = {},
                      const CellCheckOptions& options = {});

/// Throw robopack::Error listing check_cell()'s problems, if any ("cell '<source>' cannot work: ...").
void refuse_unworkable_cell(const RobotCell& cell, const Vec3& container_size, const std::string& source,
                            const CollisionOptions& collision = {});

}  // namespace robopack::motion
