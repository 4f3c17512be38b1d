#pragma once
/// @file
/// The arm and its tool as MJCF, written from their URDFs (urdfdom): one body per link
/// (fixed joints become nested bodies without a joint), the links' masses and full inertia
/// tensors, hinge joints with their position limits, motors limited to the URDF efforts,
/// and the collision primitives (box, cylinder, sphere) as geoms. MJCF angles are written
/// in radians (the model must use `<compiler angle="radian"/>`).

#include "robopack/robot/mesh.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace robopack::sim {

/// Collision classes of the execution model (MuJoCo contype/conaffinity bits): robot geoms
/// touch items, the container and fixed boxes but not each other; the container does not
/// touch the fixed boxes (it is moved kinematically).
struct CollisionBits {
  static constexpr int robot_type = 2, robot_affinity = 0;
  static constexpr int item_type = 1, item_affinity = 7;
  static constexpr int container_type = 1, container_affinity = 3;
  static constexpr int fixed_type = 4, fixed_affinity = 2;
};

/// One actuated joint of the MJCF arm.
struct RobotJoint {
  std::string name;      ///< The URDF joint name (also the MJCF joint and motor name).
  double lower = 0.0;    ///< [rad]
  double upper = 0.0;    ///< [rad]
  double velocity = 0.0; ///< Velocity limit [rad/s].
  double effort = 0.0;   ///< Torque limit [N m].
};

/// A joint of the tool (written as a fixed body; the executor sets its angle by turning the
/// body, e.g. the cup's direction for a side grasp).
struct ToolJoint {
  std::string name;       ///< The URDF joint name.
  std::string body;       ///< The MJCF body it moves (the joint's child link).
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();  ///< The body's pose in its parent at angle 0.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< Unit rotation axis in the joint frame.
  double lower = 0.0;     ///< [rad]
  double upper = 0.0;     ///< [rad]
  double velocity = 0.0;  ///< Velocity limit [rad/s].
};

/// The arm as MJCF fragments.
struct RobotMjcf {
  std::string bodies;            ///< `<body>` tree to put in `<worldbody>`.
  std::string assets;            ///< `<mesh>` elements to put in `<asset>` (the collision meshes' convex hulls).
  std::string actuators;         ///< `<motor>` elements to put in `<actuator>`.
  std::vector<RobotJoint> joints;  ///< Actuated joints, root to tip.
  std::vector<std::string> geoms;  ///< Names of all robot geoms.
  std::vector<std::string> tool_geoms;  ///< Names of the tool's geoms (the cup end).
  std::vector<ToolJoint> tool_joints;   ///< The tool's revolute joints, root to tip (bodies at angle 0).
  std::string root_body;         ///< MJCF name of the arm's root link body.
  double cup_diameter = 0.0;     ///< Diameter of the tool's collision cylinder named "cup" [m]; 0 if there is none.
  double mass = 0.0;             ///< Total mass [kg].
};

/// Options of the MJCF arm.
struct RobotMjcfOptions {
  double armature = 0.1;       ///< Added to every actuated joint [kg m^2].
  double joint_damping = 0.5;  ///< [N m s/rad]
  double friction = 0.5;       ///< Geom sliding friction [-].
  std::string base_link;       ///< The arm's first link (empty: the root, a `world` root skipped, as robot::parse_urdf()).
  std::string tip_link;        ///< The arm's link the tool is mounted at (empty: the only leaf).
  robot::PackageMap packages;  ///< `package://` folders of the meshes.
  std::filesystem::path arm_dir;   ///< Relative mesh paths of the arm against this folder.
  std::filesystem::path tool_dir;  ///< ... of the tool.
};

/// Write the arm of `arm_urdf` (URDF text; its chain from options.base_link to options.tip_link,
/// by default the root link and its only leaf) with the tool of `tool_urdf` mounted at the tip
/// (tool root frame = tip frame; tool joints as fixed bodies at 0, listed in
/// RobotMjcf::tool_joints), its base at `X_world_base`. Revolute joints become hinges; fixed
/// joints nested bodies; links off the chain hanging by fixed joints are kept as bodies; a
/// collision mesh becomes a MuJoCo mesh of its convex hull (as the motion planner's collision
/// world sees it) in RobotMjcf::assets. Other joint types throw robopack::Error naming them.
/// `source` names the texts in errors.
RobotMjcf robot_mjcf(const std::string& arm_urdf, const std::string& tool_urdf,
                     const Eigen::Isometry3d& X_world_base, const RobotMjcfOptions& options = {},
                     const std::string& source = "urdf");

}  // namespace robopack::sim
