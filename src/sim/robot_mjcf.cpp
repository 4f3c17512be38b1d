#include "robopack/sim/execute_robot.hpp"

#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/robot/convex_hull.hpp"
#include "robopack/robot/model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <locale>
#include <sstream>

namespace robopack::sim {

namespace {

/// Number formatting independent of the global locale.
std::ostringstream make_stream() {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(9);
  return s;
}

/// MJCF pos="..." quat="..." of a URDF pose.
std::string pose_attrs(const urdf::Pose& p) {
  std::ostringstream s = make_stream();
  double w = 1, x = 0, y = 0, z = 0;
  p.rotation.getQuaternion(x, y, z, w);
  s << "pos=\"" << p.position.x << ' ' << p.position.y << ' ' << p.position.z << "\" quat=\"" << w << ' ' << x << ' '
    << y << ' ' << z << "\"";
  return s.str();
}

std::string pose_attrs(const Eigen::Isometry3d& X) {
  std::ostringstream s = make_stream();
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d t = X.translation();
  s << "pos=\"" << t.x() << ' ' << t.y() << ' ' << t.z() << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y()
    << ' ' << q.z() << "\"";
  return s.str();
}

class Writer {
 public:
  Writer(RobotMjcf& out, const RobotMjcfOptions& options, std::string source, std::string tip)
      : out_(out), options_(options), source_(std::move(source)), tip_(std::move(tip)) {}

  /// Whether the tip link is `link` or below it.
  bool leads_to_tip(const urdf::LinkConstSharedPtr& link) const {
    if (link->name == tip_) return true;
    for (const auto& c : link->child_links)
      if (leads_to_tip(c)) return true;
    return false;
  }

  /// The MuJoCo mesh asset of a URDF collision mesh: its convex hull (the motion planner's
  /// collision shape without margin), named after the geom.
  std::string mesh_asset(const urdf::Mesh& m, const std::string& geom, bool in_tool) {
    const std::filesystem::path file =
        robot::resolve_mesh_path(m.filename, options_.packages, in_tool ? options_.tool_dir : options_.arm_dir);
    const auto mesh = robot::load_mesh(file, robot::Vec3(m.scale.x, m.scale.y, m.scale.z));
    const robot::ConvexHull hull = robot::convex_hull(mesh->vertices);
    const std::string name = "mesh:" + geom;
    std::ostringstream a = make_stream();
    a << "    <mesh name=\"" << name << "\" vertex=\"";
    for (const auto& v : hull.vertices) a << v.x() << ' ' << v.y() << ' ' << v.z() << ' ';
    a << "\" face=\"";
    for (const auto& t : hull.triangles) a << t.x() << ' ' << t.y() << ' ' << t.z() << ' ';
    a << "\"/>\n";
    out_.assets += a.str();
    return name;
  }

  /// Write link `link` and its chain below; `tool` continues at the arm's leaf.
  void link(const urdf::LinkConstSharedPtr& link, const urdf::ModelInterface* tool, bool in_tool, int depth,
            std::ostringstream& s, bool off_chain = false) {
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    // Inertia: mass and full tensor about the inertial frame.
    if (link->inertial && link->inertial->mass > 0.0) {
      const urdf::Inertial& in = *link->inertial;
      // MJCF's fullinertia is in the body frame (no orientation allowed): I_body = R I Rᵀ.
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      double qx = 0, qy = 0, qz = 0, qw = 1;
      in.origin.rotation.getQuaternion(qx, qy, qz, qw);
      const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      const Eigen::Matrix3d Ib = R * I * R.transpose();
      s << indent << "  <inertial pos=\"" << in.origin.position.x << ' ' << in.origin.position.y << ' '
        << in.origin.position.z << "\" mass=\"" << in.mass << "\" fullinertia=\"" << Ib(0, 0) << ' ' << Ib(1, 1) << ' '
        << Ib(2, 2) << ' ' << Ib(0, 1) << ' ' << Ib(0, 2) << ' ' << Ib(1, 2) << "\"/>\n";
      out_.mass += in.mass;
    }
    int k = 0;
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      const std::string name = link->name + "/" + (c->name.empty() ? std::to_string(k) : c->name);
      ++k;
      s << indent << "  <geom name=\"" << name << "\" " << pose_attrs(c->origin) << ' ';
      switch (c->geometry ? c->geometry->type : urdf::Geometry::MESH) {
        case urdf::Geometry::BOX: {
          const auto& b = dynamic_cast<const urdf::Box&>(*c->geometry);
          s << "type=\"box\" size=\"" << 0.5 * b.dim.x << ' ' << 0.5 * b.dim.y << ' ' << 0.5 * b.dim.z << "\"";
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cy = dynamic_cast<const urdf::Cylinder&>(*c->geometry);
          s << "type=\"cylinder\" size=\"" << cy.radius << ' ' << 0.5 * cy.length << "\"";
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sp = dynamic_cast<const urdf::Sphere&>(*c->geometry);
          s << "type=\"sphere\" size=\"" << sp.radius << "\"";
          break;
        }
        case urdf::Geometry::MESH:
          s << "type=\"mesh\" mesh=\"" << mesh_asset(dynamic_cast<const urdf::Mesh&>(*c->geometry), name, in_tool) << "\"";
          break;
        default:
          throw Error(source_ + ": link '" + link->name + "' collision '" + name + "': unknown geometry type");
      }
      // Mass comes from <inertial>; geoms are massless. Grey arm, dark tool.
      s << " mass=\"0\" friction=\"" << options_.friction << " 0.005 0.0001\" contype=\"" << CollisionBits::robot_type
        << "\" conaffinity=\"" << CollisionBits::robot_affinity << "\" rgba=\""
        << (in_tool ? "0.25 0.25 0.28 1" : "0.85 0.55 0.20 1") << "\"/>\n";
      out_.geoms.push_back(name);
      if (in_tool) out_.tool_geoms.push_back(name);
    }
    // The chain goes on through the child that leads to the tip; other children hanging by
    // fixed joints are written as fixed bodies (no tool), off-chain moving parts are left out.
    const bool at_tip = !in_tool && !off_chain && link->name == tip_;
    urdf::JointSharedPtr next;
    urdf::LinkConstSharedPtr next_link;
    for (std::size_t c = 0; c < link->child_joints.size(); ++c) {
      const urdf::JointSharedPtr& cj = link->child_joints[c];
      const urdf::LinkConstSharedPtr child = link->child_links[c];
      if (!at_tip && !off_chain && (in_tool || leads_to_tip(child))) {
        next = cj;
        next_link = child;
        continue;
      }
      if (cj->type != urdf::Joint::FIXED) continue;
      s << indent << "  <body name=\"" << child->name << "\" " << pose_attrs(cj->parent_to_joint_origin_transform) << ">\n";
      this->link(child, nullptr, in_tool, depth + 1, s, true);
      s << indent << "  </body>\n";
    }
    if (in_tool && link->child_joints.size() > 1) {
      throw Error(source_ + ": link '" + link->name + "' branches: only serial tools are supported");
    }
    if (!next) {
      if (tool == nullptr || !at_tip) return;
      // The tool's root at the tip, identity mount.
      const urdf::LinkConstSharedPtr root = tool->getRoot();
      s << indent << "  <body name=\"" << root->name << "\">\n";
      this->link(root, nullptr, true, depth + 1, s);
      s << indent << "  </body>\n";
      return;
    }
    const urdf::Joint& j = *next;
    const urdf::LinkConstSharedPtr child = next_link;
    s << indent << "  <body name=\"" << child->name << "\" " << pose_attrs(j.parent_to_joint_origin_transform) << ">\n";
    if (!in_tool && (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)) {
      RobotJoint rj;
      rj.name = j.name;
      if (j.type == urdf::Joint::REVOLUTE && j.limits) {
        rj.lower = j.limits->lower;
        rj.upper = j.limits->upper;
      } else {
        rj.lower = -3.14159265358979;
        rj.upper = 3.14159265358979;
      }
      rj.velocity = j.limits ? j.limits->velocity : 0.0;
      rj.effort = j.limits ? j.limits->effort : 0.0;
      if (!(rj.effort > 0.0)) throw Error(source_ + ": joint '" + j.name + "': effort limit must be > 0");
      s << indent << "    <joint name=\"" << j.name << "\" type=\"hinge\" axis=\"" << j.axis.x << ' ' << j.axis.y << ' '
        << j.axis.z << "\" range=\"" << rj.lower << ' ' << rj.upper << "\" limited=\"true\" armature=\""
        << options_.armature << "\" damping=\"" << options_.joint_damping << "\"/>\n";
      std::ostringstream a = make_stream();
      a << "    <motor name=\"" << j.name << "\" joint=\"" << j.name << "\" ctrllimited=\"true\" ctrlrange=\""
        << -rj.effort << ' ' << rj.effort << "\"/>\n";
      out_.actuators += a.str();
      out_.joints.push_back(rj);
    } else if (in_tool && j.type == urdf::Joint::REVOLUTE) {
      ToolJoint tj;
      tj.name = j.name;
      tj.body = child->name;
      const urdf::Pose& o = j.parent_to_joint_origin_transform;
      double qx = 0, qy = 0, qz = 0, qw = 1;
      o.rotation.getQuaternion(qx, qy, qz, qw);
      tj.X_parent_joint.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      tj.X_parent_joint.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
      tj.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
      if (tj.axis.norm() < 1e-12) throw Error(source_ + ": joint '" + j.name + "': axis is zero");
      tj.axis.normalize();
      if (j.limits) tj.lower = j.limits->lower, tj.upper = j.limits->upper, tj.velocity = j.limits->velocity;
      out_.tool_joints.push_back(tj);
    } else if (j.type != urdf::Joint::FIXED) {
      throw Error(source_ + ": joint '" + j.name + "': only revolute, continuous and fixed joints are supported");
    }
    this->link(child, tool, in_tool, depth + 1, s);
    s << indent << "  </body>\n";
  }

 private:
  RobotMjcf& out_;
  const RobotMjcfOptions& options_;
  std::string source_;
  std::string tip_;  // the arm's link the tool is mounted at
};

// The leaves below `link`.
void leaves(const urdf::LinkConstSharedPtr& link, std::vector<std::string>& out) {
  if (link->child_links.empty()) out.push_back(link->name);
  for (const auto& c : link->child_links) leaves(c, out);
}

bool empty_link(const urdf::Link& l) {
  return l.collision_array.empty() && l.visual_array.empty() && !(l.inertial && l.inertial->mass > 0);
}

}  // namespace

RobotMjcf robot_mjcf(const std::string& arm_urdf, const std::string& tool_urdf, const Eigen::Isometry3d& X_world_base,
                     const RobotMjcfOptions& options, const std::string& source) {
  if (!(options.armature >= 0.0)) throw Error("robot_mjcf: armature must be >= 0");
  if (!(options.joint_damping >= 0.0)) throw Error("robot_mjcf: joint_damping must be >= 0");
  const urdf::ModelInterfaceSharedPtr arm = urdf::parseURDF(arm_urdf);
  if (!arm) throw Error(source + ": the arm URDF cannot be parsed");
  urdf::ModelInterfaceSharedPtr tool;
  if (!tool_urdf.empty()) {
    tool = urdf::parseURDF(tool_urdf);
    if (!tool) throw Error(source + ": the tool URDF cannot be parsed");
  }
  RobotMjcf out;
  // The chain's base: the named link, or the root (a geometry-less root fixed to one child at
  // the identity, such as `world`, skipped as robot::parse_urdf() does).
  urdf::LinkConstSharedPtr root = options.base_link.empty() ? arm->getRoot() : arm->getLink(options.base_link);
  if (!root) throw Error(source + ": base_link: no link named '" + options.base_link + "'");
  while (options.base_link.empty() && empty_link(*root) && root->child_links.size() == 1 &&
         root->child_joints.front()->type == urdf::Joint::FIXED) {
    const urdf::Pose& o = root->child_joints.front()->parent_to_joint_origin_transform;
    double qx = 0, qy = 0, qz = 0, qw = 1;
    o.rotation.getQuaternion(qx, qy, qz, qw);
    if (std::abs(o.position.x) + std::abs(o.position.y) + std::abs(o.position.z) > 1e-12 || std::abs(qw) < 1 - 1e-12) break;
    root = root->child_links.front();
  }
  std::string tip = options.tip_link;
  if (tip.empty()) {
    std::vector<std::string> found;
    leaves(root, found);
    if (found.size() != 1) throw Error(source + ": link '" + root->name + "' branches: name the tip link");
    tip = found.front();
  } else if (!arm->getLink(tip)) {
    throw Error(source + ": tip_link: no link named '" + tip + "'");
  }
  out.root_body = root->name;
  std::ostringstream s = make_stream();
  s << "    <body name=\"" << root->name << "\" " << pose_attrs(X_world_base) << ">\n";
  Writer w(out, options, source, tip);
  w.link(root, tool.get(), false, 2, s);
  s << "    </body>\n";
  out.bodies = s.str();
  if (out.joints.empty()) throw Error(source + ": the arm has no revolute joint");
  // The cup as the motion planner finds it: the tool's collision cylinder named "cup".
  if (tool) {
    robot::UrdfOptions ao;
    ao.base_link = options.base_link;
    ao.tip_link = options.tip_link;
    ao.packages = options.packages;
    ao.base_dir = options.arm_dir;
    robot::UrdfOptions to;
    to.packages = options.packages;
    to.base_dir = options.tool_dir;
    const robot::Model arm_model = robot::parse_urdf(arm_urdf, ao, source);
    const robot::Model tool_model = robot::parse_urdf(tool_urdf, to, source);
    out.cup_diameter = motion::tool_cup_diameter(
        robot::attach_tool(arm_model, tool_model, robot::VecX::Zero(tool_model.nq())), 0.0);
  }
  return out;
}

}  // namespace robopack::sim
