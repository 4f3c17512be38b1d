#include "robopack/io/report_robot.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace robopack::io {

namespace {

using nlohmann::json;
using robot::Pose;

double round_to(double x, double step) { return std::round(x / step) * step; }

json pose_json(const Pose& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  return json::array({round_to(p.x(), 1e-4), round_to(p.y(), 1e-4), round_to(p.z(), 1e-4),
                      round_to(q.w(), 1e-4), round_to(q.x(), 1e-4), round_to(q.y(), 1e-4),
                      round_to(q.z(), 1e-4)});
}

const char* kind_name(robot::Shape::Kind k) {
  switch (k) {
    case robot::Shape::Kind::Sphere:
      return "sphere";
    case robot::Shape::Kind::Cylinder:
      return "cylinder";
    case robot::Shape::Kind::Capsule:
      return "capsule";
    case robot::Shape::Kind::Box:
    case robot::Shape::Kind::Mesh:  // drawn as its bounding box (mesh_box())
      return "box";
  }
  return "sphere";
}

// A mesh shape as the viewer draws it: its axis-aligned bounding box in the shape frame.
robot::Shape mesh_box(const robot::Shape& s) {
  if (s.kind != robot::Shape::Kind::Mesh || !s.mesh) return s;
  Eigen::AlignedBox3d b;
  for (const auto& v : s.mesh->vertices) b.extend(v);
  robot::Shape out = s;
  out.kind = robot::Shape::Kind::Box;
  out.size = b.sizes();
  out.X_link_shape = s.X_link_shape * Eigen::Translation3d(b.center());
  return out;
}

}  // namespace

json robot_animation_json(const motion::RobotCell& cell, const json& trajectories,
                          double sample_dt) {
  if (!(sample_dt > 0))
    throw Error("robot_animation_json: sample_dt = " + std::to_string(sample_dt) +
                " s, must be > 0");
  const robot::Model& model = cell.model;
  const Pose X_container_world = cell.cell.X_world_container.inverse();
  const Pose X_container_base = X_container_world * cell.cell.X_world_base;

  json out;
  out["name"] = model.name;
  out["dt"] = sample_dt;
  out["links"] = json::array();
  for (const robot::Link& link : model.links) {
    json shapes = json::array();
    for (const robot::Shape& shape : link.shapes) {
      const robot::Shape s = mesh_box(shape);
      shapes.push_back({{"kind", kind_name(s.kind)},
                        {"size", {s.size.x(), s.size.y(), s.size.z()}},
                        {"pose", pose_json(s.X_link_shape)}});
    }
    out["links"].push_back({{"name", link.name}, {"shapes", shapes}});
  }
  out["obstacles"] = json::array();
  for (const motion::BoxObstacle& b : cell.cell.obstacles)
    out["obstacles"].push_back({{"name", b.name},
                                {"size", {b.size.x(), b.size.y(), b.size.z()}},
                                {"pose", pose_json(X_container_world * b.X_world_box)}});

  robot::Data data = robot::make_data(model);
  const int nq = model.nq();
  auto frame = [&](const robot::VecX& q) {
    robot::forward_kinematics(model, data, q);
    json links = json::array();
    for (const Pose& X_base_link : data.X_base_link)
      links.push_back(pose_json(X_container_base * X_base_link));
    return links;
  };
  out["items"] = json::array();
  const json empty = json::array();
  const json& items = trajectories.contains("items") && trajectories["items"].is_array()
                          ? trajectories["items"]
                          : empty;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const json& it = items[k];
    const std::string path = "trajectories: items[" + std::to_string(k) + "].trajectory";
    if (!it.is_object() || !it.contains("trajectory") || !it["trajectory"].is_object()) continue;
    const json& tr = it["trajectory"];
    if (!tr.contains("t") || !tr.contains("q") || !tr["t"].is_array() || !tr["q"].is_array() ||
        tr["t"].size() != tr["q"].size())
      throw Error(path + ": needs arrays \"t\" and \"q\" of the same length");
    const std::size_t n = tr["t"].size();
    if (n == 0) continue;
    std::vector<double> t(n);
    std::vector<robot::VecX> q(n, robot::VecX::Zero(nq));
    for (std::size_t i = 0; i < n; ++i) {
      if (!tr["t"][i].is_number())
        throw Error(path + ".t[" + std::to_string(i) + "]: must be a number [s]");
      t[i] = tr["t"][i].get<double>();
      if (!std::isfinite(t[i]) || std::abs(t[i]) > 1e5)
        throw Error(path + ".t[" + std::to_string(i) + "]: must be a finite time within 1e5 s");
      if (i > 0 && t[i] < t[i - 1])
        throw Error(path + ".t[" + std::to_string(i) + "]: times must not decrease");
      const json& qi = tr["q"][i];
      if (!qi.is_array() || static_cast<int>(qi.size()) != nq)
        throw Error(path + ".q[" + std::to_string(i) + "]: must hold " + std::to_string(nq) +
                    " joint angles [rad]");
      for (int a = 0; a < nq; ++a) {
        if (!qi[a].is_number())
          throw Error(path + ".q[" + std::to_string(i) + "]: must hold numbers [rad]");
        q[i][a] = qi[a].get<double>();
        if (!std::isfinite(q[i][a])) throw Error(path + ".q[" + std::to_string(i) + "]: must hold finite numbers [rad]");
      }
    }
    // Sample every sample_dt, joint values interpolated linearly, and the last point.
    json frames = json::array();
    std::size_t seg = 0;
    const double duration = t.back() - t.front();
    const int samples = static_cast<int>(std::floor(duration / sample_dt));
    for (int s = 0; s <= samples; ++s) {
      const double ts = t.front() + s * sample_dt;
      while (seg + 1 < n - 1 && t[seg + 1] < ts) ++seg;
      if (n == 1) {
        frames.push_back(frame(q[0]));
        continue;
      }
      const double span = t[seg + 1] - t[seg];
      const double u = span > 0 ? std::clamp((ts - t[seg]) / span, 0.0, 1.0) : 1.0;
      frames.push_back(frame(q[seg] + u * (q[seg + 1] - q[seg])));
    }
    if (duration > samples * sample_dt + 1e-9) frames.push_back(frame(q.back()));
    out["items"].push_back(
        {{"id", it.value("id", std::string())}, {"duration_s", duration}, {"frames", frames}});
  }
  return out;
}

}  // namespace robopack::io
