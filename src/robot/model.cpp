#include "robopack/robot/model.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace robopack::robot {
namespace {

Pose to_pose(const urdf::Pose& p) {
  Pose X = Pose::Identity();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return X;
}

// Append the collision shapes and mass of URDF link `link`, at pose X_model_link in `out`.
void add_link_contents(const urdf::Link& link, const Pose& X_model_link, Link& out,
                       const std::string& source) {
  if (link.inertial) out.mass += link.inertial->mass;
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) continue;
    Shape shape;
    shape.name = collision->name;
    shape.X_link_shape = X_model_link * to_pose(collision->origin);
    const auto& g = *collision->geometry;
    switch (g.type) {
      case urdf::Geometry::SPHERE:
        shape.kind = Shape::Kind::Sphere;
        shape.size = Vec3(dynamic_cast<const urdf::Sphere&>(g).radius, 0, 0);
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& c = dynamic_cast<const urdf::Cylinder&>(g);
        shape.kind = Shape::Kind::Cylinder;
        shape.size = Vec3(c.radius, c.length, 0);
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = dynamic_cast<const urdf::Box&>(g);
        shape.kind = Shape::Kind::Box;
        shape.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      default:
        throw Error(source + ": link '" + link.name + "': collision '" + collision->name +
                    "': only sphere, cylinder and box geometry are supported");
    }
    out.shapes.push_back(shape);
  }
}

// Merge `link`'s children that hang off the chain through fixed joints (e.g. a camera).
void add_fixed_offchain(const urdf::Link& link, const Pose& X_model_link, const std::string& next_on_chain,
                        Link& out, const std::string& source) {
  for (const auto& child : link.child_links) {
    if (!child || child->name == next_on_chain || !child->parent_joint) continue;
    if (child->parent_joint->type != urdf::Joint::FIXED) continue;  // off-chain moving parts are ignored
    const Pose X = X_model_link * to_pose(child->parent_joint->parent_to_joint_origin_transform);
    add_link_contents(*child, X, out, source);
    add_fixed_offchain(*child, X, "", out, source);
  }
}

}  // namespace

VecX Model::lower() const {
  VecX v(nq());
  for (int k = 0; k < nq(); ++k) v(k) = joints[k].lower;
  return v;
}

VecX Model::upper() const {
  VecX v(nq());
  for (int k = 0; k < nq(); ++k) v(k) = joints[k].upper;
  return v;
}

VecX Model::velocity_limits() const {
  VecX v(nq());
  for (int k = 0; k < nq(); ++k) v(k) = joints[k].velocity;
  return v;
}

bool Model::within_limits(const VecX& q, double tolerance) const {
  if (q.size() != nq()) return false;
  for (int k = 0; k < nq(); ++k) {
    if (!(q(k) >= joints[k].lower - tolerance && q(k) <= joints[k].upper + tolerance)) return false;
  }
  return true;
}

int Model::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  throw Error("robot '" + name + "': no link named '" + link_name + "'");
}

int Model::joint_index(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  throw Error("robot '" + name + "': no movable joint named '" + joint_name + "'");
}

Data make_data(const Model& model) {
  Data data;
  data.X_base_link.assign(model.links.size(), Pose::Identity());
  data.X_base_joint.assign(model.joints.size(), Pose::Identity());
  data.J.setZero(6, model.nq());
  return data;
}

Model parse_urdf(const std::string& urdf_text, const std::string& base_link,
                 const std::string& tip_link, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
  if (!urdf_model) throw Error(source + ": not a valid URDF document");
  const auto base = base_link.empty() ? urdf_model->getRoot() : urdf_model->getLink(base_link);
  if (!base) throw Error(source + ": base_link: no link named '" + base_link + "'");

  // The tip: the named link, or the only leaf below the base.
  urdf::LinkConstSharedPtr tip;
  if (!tip_link.empty()) {
    tip = urdf_model->getLink(tip_link);
    if (!tip) throw Error(source + ": tip_link: no link named '" + tip_link + "'");
  } else {
    tip = base;
    while (!tip->child_links.empty()) {
      if (tip->child_links.size() > 1) {
        throw Error(source + ": link '" + tip->name + "' branches: name the tip link");
      }
      tip = tip->child_links.front();
    }
  }

  // The URDF links from the base to the tip.
  std::vector<const urdf::Link*> chain;
  for (auto l = tip; l; l = l->getParent()) {
    chain.push_back(l.get());
    if (l == base) break;
  }
  std::reverse(chain.begin(), chain.end());
  if (chain.empty() || chain.front() != base.get()) {
    throw Error(source + ": link '" + tip->name + "' is not below link '" + base->name + "'");
  }

  Model model;
  model.name = urdf_model->getName();
  model.tip_name = tip->name;
  model.links.push_back(Link{base->name, 0.0, {}});
  Pose X_cur = Pose::Identity();  // current URDF link in the current model link's frame
  add_link_contents(*base, X_cur, model.links.back(), source);
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const auto& urdf_link = *chain[i];
    const auto& joint = *urdf_link.parent_joint;
    add_fixed_offchain(*chain[i - 1], X_cur, urdf_link.name, model.links.back(), source);
    const Pose X_origin = to_pose(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      X_cur = X_cur * X_origin;
    } else if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
      Joint j;
      j.name = joint.name;
      j.X_parent_joint = X_cur * X_origin;
      j.axis = Vec3(joint.axis.x, joint.axis.y, joint.axis.z);
      if (j.axis.norm() < 1e-12) throw Error(source + ": joint '" + joint.name + "': axis is zero");
      j.axis.normalize();
      if (joint.type == urdf::Joint::CONTINUOUS) {
        j.lower = -std::numbers::pi;
        j.upper = std::numbers::pi;
      }
      if (joint.limits) {
        if (joint.type == urdf::Joint::REVOLUTE) {
          j.lower = joint.limits->lower;
          j.upper = joint.limits->upper;
        }
        j.velocity = joint.limits->velocity;
        j.effort = joint.limits->effort;
      }
      if (!(j.lower <= j.upper)) {
        throw Error(source + ": joint '" + joint.name + "': lower limit above upper limit");
      }
      model.joints.push_back(j);
      model.links.push_back(Link{urdf_link.name, 0.0, {}});
      X_cur = Pose::Identity();
    } else {
      throw Error(source + ": joint '" + joint.name + "': only revolute, continuous and fixed joints are supported");
    }
    add_link_contents(urdf_link, X_cur, model.links.back(), source);
  }
  add_fixed_offchain(*chain.back(), X_cur, "", model.links.back(), source);
  model.X_last_tip = X_cur;
  return model;
}

Model load_urdf(const std::filesystem::path& path, const std::string& base_link,
                const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read URDF file '" + path.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), base_link, tip_link, path.string());
}

Model attach_tool(const Model& arm, const Model& tool, const VecX& q_tool) {
  if (q_tool.size() != tool.nq()) {
    throw Error("attach_tool: q_tool has " + std::to_string(q_tool.size()) + " values, tool '" +
                tool.name + "' has " + std::to_string(tool.nq()) + " joints");
  }
  Model out = arm;
  out.name = arm.name + "+" + tool.name;
  Data tool_data = make_data(tool);
  forward_kinematics(tool, tool_data, q_tool);
  Link& last = out.links.back();
  for (std::size_t i = 0; i < tool.links.size(); ++i) {
    last.mass += tool.links[i].mass;
    for (Shape s : tool.links[i].shapes) {
      s.X_link_shape = arm.X_last_tip * tool_data.X_base_link[i] * s.X_link_shape;
      s.from_tool = true;
      last.shapes.push_back(s);
    }
  }
  out.X_last_tip = arm.X_last_tip * tool_data.X_base_tip;
  out.tip_name = tool.tip_name;
  return out;
}

}  // namespace robopack::robot
