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

// What parse_urdf() needs while it walks the links.
struct Reading {
  const UrdfOptions& options;
  const std::string& source;
};

// A collision mesh of `link`, read and scaled.
std::shared_ptr<const Mesh> read_collision_mesh(const urdf::Mesh& m, const urdf::Link& link,
                                                const urdf::Collision& collision, const Reading& r) {
  const std::string where = r.source + ": link '" + link.name + "': collision" +
                            (collision.name.empty() ? "" : " '" + collision.name + "'");
  const Vec3 scale(m.scale.x, m.scale.y, m.scale.z);
  if (!(scale.minCoeff() > 0)) throw Error(where + ": mesh scale must be > 0");
  try {
    return load_mesh(resolve_mesh_path(m.filename, r.options.packages, r.options.base_dir), scale);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
}

// A visual mesh whose file is absent (or whose package is unknown) is only a warning.
void check_visuals(const urdf::Link& link, const Reading& r) {
  if (!r.options.warnings) return;
  for (const auto& visual : link.visual_array) {
    if (!visual || !visual->geometry || visual->geometry->type != urdf::Geometry::MESH) continue;
    const auto& m = dynamic_cast<const urdf::Mesh&>(*visual->geometry);
    std::string problem;
    try {
      const auto path = resolve_mesh_path(m.filename, r.options.packages, r.options.base_dir);
      if (!std::filesystem::exists(path)) problem = "file '" + path.string() + "' is absent";
    } catch (const Error& e) {
      problem = e.what();
    }
    if (!problem.empty()) {
      r.options.warnings->push_back(r.source + ": link '" + link.name + "': visual mesh '" + m.filename +
                                    "': " + problem + " (visual only: ignored)");
    }
  }
}

// Append the collision shapes and mass of URDF link `link`, at pose X_model_link in `out`.
void add_link_contents(const urdf::Link& link, const Pose& X_model_link, Link& out, const Reading& r) {
  if (link.inertial) out.mass += link.inertial->mass;
  check_visuals(link, r);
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
      case urdf::Geometry::MESH: {
        const auto& m = dynamic_cast<const urdf::Mesh&>(g);
        shape.kind = Shape::Kind::Mesh;
        shape.size = Vec3(m.scale.x, m.scale.y, m.scale.z);
        shape.mesh = read_collision_mesh(m, link, *collision, r);
        if (shape.name.empty()) shape.name = std::filesystem::path(m.filename).stem().string();
        break;
      }
      default:
        throw Error(r.source + ": link '" + link.name + "': collision '" + collision->name +
                    "': unknown geometry type");
    }
    out.shapes.push_back(shape);
  }
}

// Merge `link`'s children that hang off the chain through fixed joints (e.g. a camera).
void add_fixed_offchain(const urdf::Link& link, const Pose& X_model_link, const std::string& next_on_chain,
                        Link& out, const Reading& r) {
  for (const auto& child : link.child_links) {
    if (!child || child->name == next_on_chain || !child->parent_joint) continue;
    if (child->parent_joint->type != urdf::Joint::FIXED) continue;  // off-chain moving parts are ignored
    const Pose X = X_model_link * to_pose(child->parent_joint->parent_to_joint_origin_transform);
    add_link_contents(*child, X, out, r);
    add_fixed_offchain(*child, X, "", out, r);
  }
}

// Whether a link has nothing of its own (a `world` or frame link).
bool empty_link(const urdf::Link& l) {
  return l.collision_array.empty() && l.visual_array.empty() && !(l.inertial && l.inertial->mass > 0);
}

// The leaves below `base`, with the number of moving joints on the way to each.
void leaves_below(const urdf::LinkConstSharedPtr& l, int moving,
                  std::vector<std::pair<int, std::string>>& out) {
  if (l->child_links.empty()) {
    out.emplace_back(moving, l->name);
    return;
  }
  for (const auto& c : l->child_links) {
    const bool moves = c->parent_joint && c->parent_joint->type != urdf::Joint::FIXED;
    leaves_below(c, moving + (moves ? 1 : 0), out);
  }
}

// The chain's tip: the named link, or the only leaf below the base.
urdf::LinkConstSharedPtr find_tip(const urdf::ModelInterface& urdf_model, const urdf::LinkConstSharedPtr& base,
                                  const std::string& tip_link, const std::string& source) {
  if (!tip_link.empty()) {
    auto tip = urdf_model.getLink(tip_link);
    if (!tip) throw Error(source + ": tip_link: no link named '" + tip_link + "'");
    return tip;
  }
  std::vector<std::pair<int, std::string>> leaves;
  leaves_below(base, 0, leaves);
  if (leaves.size() == 1) return urdf_model.getLink(leaves.front().second);
  // Most moving joints first: the likely tips.
  std::stable_sort(leaves.begin(), leaves.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string list;
  for (const auto& [moving, name] : leaves) {
    list += (list.empty() ? "" : ", ") + name + " (" + std::to_string(moving) + " moving joints)";
  }
  throw Error(source + ": link '" + base->name + "' branches: name the tip link (the cell's robot.tip_link); " +
              "the leaves below it: " + list);
}

// A movable joint of the chain at `X_parent_joint` in its parent model link.
Joint make_joint(const urdf::Joint& joint, const Pose& X_parent_joint, const std::string& source) {
  Joint j;
  j.name = joint.name;
  j.X_parent_joint = X_parent_joint;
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
  if (!(j.lower <= j.upper)) throw Error(source + ": joint '" + joint.name + "': lower limit above upper limit");
  return j;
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

Model parse_urdf(const std::string& urdf_text, const UrdfOptions& options, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_text);
  if (!urdf_model) throw Error(source + ": not a valid URDF document");
  const Reading reading{options, source};
  auto base = options.base_link.empty() ? urdf_model->getRoot() : urdf_model->getLink(options.base_link);
  if (!base) throw Error(source + ": base_link: no link named '" + options.base_link + "'");
  // A root that is only a frame (`world`) fixed to a single child where it is: the chain starts at the child.
  while (options.base_link.empty() && empty_link(*base) && base->child_links.size() == 1 &&
         base->child_links.front()->parent_joint->type == urdf::Joint::FIXED &&
         to_pose(base->child_links.front()->parent_joint->parent_to_joint_origin_transform).isApprox(Pose::Identity(), 1e-12)) {
    base = base->child_links.front();
  }
  const urdf::LinkConstSharedPtr tip = find_tip(*urdf_model, base, options.tip_link, source);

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
  add_link_contents(*base, X_cur, model.links.back(), reading);
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const auto& urdf_link = *chain[i];
    const auto& joint = *urdf_link.parent_joint;
    add_fixed_offchain(*chain[i - 1], X_cur, urdf_link.name, model.links.back(), reading);
    const Pose X_origin = to_pose(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      X_cur = X_cur * X_origin;
    } else if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
      model.joints.push_back(make_joint(joint, X_cur * X_origin, source));
      model.links.push_back(Link{urdf_link.name, 0.0, {}});
      X_cur = Pose::Identity();
    } else {
      throw Error(source + ": joint '" + joint.name + "': only revolute, continuous and fixed joints are supported");
    }
    add_link_contents(urdf_link, X_cur, model.links.back(), reading);
  }
  add_fixed_offchain(*chain.back(), X_cur, "", model.links.back(), reading);
  model.X_last_tip = X_cur;
  return model;
}

Model parse_urdf(const std::string& urdf_text, const std::string& base_link, const std::string& tip_link,
                 const std::string& source) {
  UrdfOptions options;
  options.base_link = base_link;
  options.tip_link = tip_link;
  return parse_urdf(urdf_text, options, source);
}

Model load_urdf(const std::filesystem::path& path, const UrdfOptions& options) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read URDF file '" + path.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  UrdfOptions o = options;
  if (o.base_dir.empty()) o.base_dir = path.parent_path();
  return parse_urdf(text.str(), o, path.string());
}

Model load_urdf(const std::filesystem::path& path, const std::string& base_link, const std::string& tip_link) {
  UrdfOptions options;
  options.base_link = base_link;
  options.tip_link = tip_link;
  return load_urdf(path, options);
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
