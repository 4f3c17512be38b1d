#pragma once
/// @file
/// A serial kinematic chain read from URDF: the fixed description (`Model`) kept apart from
/// the mutable workspace (`Data`), as in Pinocchio and MuJoCo. Algorithms are free functions
/// `(const Model&, Data&, ...)` that write into the workspace and allocate nothing.
///
/// Frames: every link has a frame; a movable joint k connects link k to link k+1 and sits at
/// `joints[k].X_parent_joint` in link k's frame, rotating about `joints[k].axis`. Fixed URDF
/// joints are merged into their parent link. Poses are named X_AB (pose of B in A), in [m].

#include "robopack/robot/mesh.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace robopack::robot {

using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;
using VecX = Eigen::VectorXd;

/// A collision shape, in its link's frame: a primitive or a triangle mesh. Cylinders and
/// capsules lie along the shape frame's z axis, centred on its origin.
struct Shape {
  enum class Kind { Sphere, Cylinder, Capsule, Box, Mesh };
  Kind kind = Kind::Sphere;
  Vec3 size = Vec3::Zero();  ///< Sphere: (r, 0, 0); cylinder/capsule: (r, length, 0); box: full sizes [m];
                             ///< mesh: the URDF scale.
  std::shared_ptr<const Mesh> mesh;  ///< Mesh: its triangles in the shape frame, scaled.
  Pose X_link_shape = Pose::Identity();  ///< Pose of the shape in its link's frame.
  std::string name;          ///< The URDF collision element's name (may be empty).
  bool from_tool = false;    ///< Added by attach_tool() (an end-effector shape).
};

/// A movable (revolute) joint.
struct Joint {
  std::string name;                        ///< URDF joint name.
  Pose X_parent_joint = Pose::Identity();  ///< Joint frame in the parent link's frame (at q = 0).
  Vec3 axis = Vec3::UnitZ();               ///< Unit rotation axis in the joint frame.
  double lower = 0.0;                      ///< Position limit [rad].
  double upper = 0.0;                      ///< Position limit [rad].
  double velocity = 0.0;                   ///< Velocity limit [rad/s].
  double effort = 0.0;                     ///< Torque limit [N m].
};

/// A rigid body of the chain (a URDF link plus the links fixed to it).
struct Link {
  std::string name;           ///< URDF name of the link.
  double mass = 0.0;          ///< Mass of the link and its fixed children [kg].
  std::vector<Shape> shapes;  ///< Collision shapes in this link's frame.
};

/// The fixed description of a serial chain: links 0..n, joints 0..n-1, a tip frame on link n.
struct Model {
  std::string name;            ///< URDF robot name.
  std::vector<Link> links;     ///< n+1 links, base first.
  std::vector<Joint> joints;   ///< n movable joints; joint k moves link k+1.
  Pose X_last_tip = Pose::Identity();  ///< The tip frame in the last link's frame.
  std::string tip_name;        ///< Name of the tip frame.

  /// Number of movable joints.
  int nq() const { return static_cast<int>(joints.size()); }
  /// Lower position limits [rad].
  VecX lower() const;
  /// Upper position limits [rad].
  VecX upper() const;
  /// Velocity limits [rad/s].
  VecX velocity_limits() const;
  /// Whether every q(k) lies within [lower, upper] up to `tolerance` [rad].
  bool within_limits(const VecX& q, double tolerance = 1e-9) const;
  /// Index of the link named `name`; throws robopack::Error if there is none.
  int link_index(const std::string& name) const;
  /// Index of the movable joint named `name`; throws robopack::Error if there is none.
  int joint_index(const std::string& name) const;
};

/// The mutable workspace of the kinematics algorithms; size it once with make_data().
struct Data {
  std::vector<Pose> X_base_link;  ///< Pose of every link in the base frame (after forward_kinematics()).
  std::vector<Pose> X_base_joint; ///< Pose of every joint frame (after its rotation) in the base frame.
  Pose X_base_tip = Pose::Identity();  ///< Pose of the tip in the base frame.
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;  ///< Tip Jacobian (linear rows first), base frame.
};

/// A workspace sized for `model`.
Data make_data(const Model& model);

/// How to read a URDF: the chain's ends and where its mesh files lie.
struct UrdfOptions {
  std::string base_link;           ///< First link of the chain (empty: the root link, or below a root
                                   ///< without geometry fixed to a single child, e.g. `world`, that child).
  std::string tip_link;            ///< Last link (empty: the only leaf below the base).
  PackageMap packages;             ///< `package://NAME/...` -> folder.
  std::filesystem::path base_dir;  ///< Relative mesh paths are resolved against it (load_urdf(): the file's folder).
  std::vector<std::string>* warnings = nullptr;  ///< Receives warnings (a visual mesh file that is absent).
};

/// Build a chain from URDF text, from link `base_link` to link `tip_link`. A tree is reduced
/// to that chain: links off it hanging by fixed joints are merged into their chain link, off-chain
/// moving parts are ignored; with no tip link named and more than one leaf below the base the
/// error lists the candidate tips. Revolute and continuous joints move; fixed joints are merged;
/// other joint types throw robopack::Error naming them. Collision meshes are read (mesh.hpp) and
/// scaled; a collision mesh that cannot be read is an error, a visual mesh file that is absent only a
/// warning. Continuous joints get limits of ±π; `source` names the text in error messages.
Model parse_urdf(const std::string& urdf_text, const UrdfOptions& options, const std::string& source = "urdf");

/// parse_urdf() with only the chain's ends given (meshes relative to the working directory).
Model parse_urdf(const std::string& urdf_text, const std::string& base_link = "",
                 const std::string& tip_link = "", const std::string& source = "urdf");

/// Read and parse a URDF file (see parse_urdf()); relative mesh paths against its folder when
/// options.base_dir is empty.
Model load_urdf(const std::filesystem::path& path, const UrdfOptions& options);

/// load_urdf() with only the chain's ends given.
Model load_urdf(const std::filesystem::path& path, const std::string& base_link = "",
                const std::string& tip_link = "");

/// The arm with `tool` mounted rigidly at its tip (tool base frame = arm tip frame), the
/// tool's own joints held at `q_tool` (size tool.nq()). The result has the arm's joints,
/// the tool's shapes and mass added to the arm's last link, and the tool's tip as its tip.
Model attach_tool(const Model& arm, const Model& tool, const VecX& q_tool);

}  // namespace robopack::robot
