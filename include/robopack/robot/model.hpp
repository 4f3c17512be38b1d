#pragma once
/// @file
/// A serial kinematic chain read from URDF: the fixed description (`Model`) kept apart from
/// the mutable workspace (`Data`), as in Pinocchio and MuJoCo. Algorithms are free functions
/// `(const Model&, Data&, ...)` that write into the workspace and allocate nothing.
///
/// Frames: every link has a frame; a movable joint k connects link k to link k+1 and sits at
/// `joints[k].X_parent_joint` in link k's frame, rotating about `joints[k].axis`. Fixed URDF
/// joints are merged into their parent link. Poses are named X_AB (pose of B in A), in [m].

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace robopack::robot {

using Vec3 = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;
using VecX = Eigen::VectorXd;

/// A primitive collision shape, in its link's frame. Cylinders and capsules lie along the
/// shape frame's z axis, centred on its origin.
struct Shape {
  enum class Kind { Sphere, Cylinder, Capsule, Box };
  Kind kind = Kind::Sphere;
  Vec3 size = Vec3::Zero();  ///< Sphere: (r, 0, 0); cylinder/capsule: (r, length, 0); box: full sizes [m].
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

/// Build a chain from URDF text, from link `base_link` to link `tip_link` (empty: the root
/// link, and the chain's only leaf). Revolute and continuous joints move; fixed joints are
/// merged; other joint types and mesh collisions throw robopack::Error naming them.
/// Continuous joints get limits of ±π; `source` names the text in error messages.
Model parse_urdf(const std::string& urdf_text, const std::string& base_link = "",
                 const std::string& tip_link = "", const std::string& source = "urdf");

/// Read and parse a URDF file (see parse_urdf()).
Model load_urdf(const std::filesystem::path& path, const std::string& base_link = "",
                const std::string& tip_link = "");

/// The arm with `tool` mounted rigidly at its tip (tool base frame = arm tip frame), the
/// tool's own joints held at `q_tool` (size tool.nq()). The result has the arm's joints,
/// the tool's shapes and mass added to the arm's last link, and the tool's tip as its tip.
Model attach_tool(const Model& arm, const Model& tool, const VecX& q_tool);

}  // namespace robopack::robot
