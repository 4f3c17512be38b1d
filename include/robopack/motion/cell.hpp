#pragma once
/// @file
/// The robot cell: where the robot, the container and the pick station stand, and the
/// other obstacles. Read from JSON by robopack/io/cell_json.hpp (`data/cells/default.json`).
///
/// World frame: z up. The container frame is the order's container frame (origin at the
/// inner floor's corner, x along W, y along D). Items arrive one at a time at the pick
/// station standing as they will stand in the box: the item's bottom-face centre at the
/// pick frame's origin, its oriented axes along the pick frame's axes.

#include "robopack/robot/arm_ik.hpp"
#include "robopack/robot/model.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::motion {

using robot::Pose;
using robot::Vec3;
using robot::VecX;

/// A box obstacle (a table, a wall) in the world.
struct BoxObstacle {
  std::string name;                  ///< Shown in collision reports.
  Pose X_world_box = Pose::Identity();  ///< Pose of the box centre.
  Vec3 size = Vec3::Zero();          ///< Full sizes [m].
};

/// A tool rack: the suction cups the cell offers and where the arm changes them. The tool
/// starts with its own cup (the tool URDF's cylinder named "cup"); before an item whose cup
/// (Placement::cup) is another, the arm moves to `q`, rests `change_time` while the coupling
/// swaps the cup, and approaches the item from there.
struct ToolRack {
  std::vector<double> cups;  ///< Lip diameters [m], smallest first, each in [0.005, 0.3]; empty: no rack.
  VecX q;                    ///< The arm's configuration at the rack [rad] (size: the arm's joints).
  double change_time = 0.0;  ///< The rest at the rack per change [s], in [0, 600].
};

/// The fixed description of the cell.
struct Cell {
  std::filesystem::path robot_urdf;  ///< The arm's URDF.
  std::filesystem::path tool_urdf;   ///< The end effector's URDF (its joints held at 0 for top grasps;
                                     ///< a joint named "cup_pitch_joint" turns the cup sideways for side grasps).
  std::string base_link;              ///< First link of the arm's chain (empty: the URDF's root, a `world` root skipped).
  std::string tip_link;               ///< Last link, where the tool is mounted (empty: the only leaf).
  robot::PackageMap packages;         ///< `package://NAME/...` of the URDFs' meshes -> folder.
  robot::IkSolver ik = robot::IkSolver::Auto;  ///< The arm's IK solver (Auto: by its structure).
  Pose X_world_base = Pose::Identity();       ///< Robot base in the world.
  Pose X_world_container = Pose::Identity();  ///< Container frame in the world (z must be up).
  Pose X_world_pick = Pose::Identity();       ///< Pick station frame in the world (z must be up).
  VecX home;                          ///< Start configuration of the arm [rad].
  std::vector<BoxObstacle> obstacles; ///< Tables and other fixed obstacles.
  ToolRack rack;                      ///< The cups the cell offers (empty: the tool's own only).
};

/// The name of the tool joint that sets the cup's direction (the paper's "joint motor to
/// control the direction of the cup"): 0 points the cup along the tool (top grasps), its
/// upper limit sideways (side grasps, the tube kept vertical).
inline constexpr const char* kCupPitchJoint = "cup_pitch_joint";

/// A cell with its robot loaded: the arm with the tool attached and its IK solver.
/// The tool's own joints are held at `q_tool` while the arm moves; `model` and `kin` are
/// those of the arm with the tool at q_tool.
struct RobotCell {
  Cell cell;                  ///< The description.
  robot::Model model;         ///< Arm + tool, tip = tool centre point.
  robot::ArmIk ik;            ///< IK of `model` (the cell's solver, or the one its structure allows).
  robot::SrsKinematics kin;   ///< S-R-S structure of `model` (ik.srs; only meaningful when ik.solver is Srs).
  robot::Model arm;           ///< The arm alone.
  robot::Model tool;          ///< The tool alone (its joints movable).
  VecX q_tool;                ///< The tool's joint values in `model` [rad] (size tool.nq(); load_robot_cell: 0).
  int cup_pitch = -1;         ///< Index of kCupPitchJoint among the tool's joints; -1: the tool has none.
  std::vector<std::string> warnings;  ///< What loading noticed (absent visual meshes).
};

/// The URDF reading options of the cell's arm (its chain ends and package map) or, with
/// `tool`, of its tool (the tool's root to its only leaf).
robot::UrdfOptions urdf_options(const Cell& cell, bool tool, std::vector<std::string>* warnings = nullptr);

/// Load the robot and tool of `cell` and check the cell (home within limits, frames with z
/// up). Throws robopack::Error naming the bad field.
RobotCell load_robot_cell(const Cell& cell);

/// The same cell with the tool's joints held at `q_tool` (model and IK rebuilt). Throws
/// robopack::Error if q_tool has the wrong size or leaves the tool's joint limits.
RobotCell with_tool_joints(const RobotCell& cell, const VecX& q_tool);

/// The tool's joint values of a side grasp: cell.q_tool with the cup pitched to the
/// kCupPitchJoint's upper limit; empty if the tool has no such joint.
VecX side_grasp_tool_joints(const RobotCell& cell);

}  // namespace robopack::motion
