#include "robopack/io/cell_json.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/data_dir.hpp"
#include "robopack/io/limits.hpp"
#include "robopack/io/order_json.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <sstream>

namespace robopack::io {
namespace {

using motion::Pose;
using motion::Vec3;

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Error(source + ": " + path + ": " + what);
  }
  /// Refuse members of object `j` not in `allowed` (catches typos, as the order reader does).
  void allow_only(const nlohmann::json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!j.is_object()) fail(path.empty() ? "(root)" : path, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) fail(path.empty() ? it.key() : path + "." + it.key(), "unknown field");
    }
  }
  const nlohmann::json& member(const nlohmann::json& j, const std::string& path, const char* key) const {
    if (!j.is_object() || !j.contains(key)) fail(path.empty() ? key : path + "." + key, "missing");
    return j.at(key);
  }
  double number(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    if (!(std::abs(v) <= 1e4)) {
      std::ostringstream o;
      o << v;
      fail(path, "must be within +-10000 (got " + o.str() + ")");
    }
    return v;
  }
  Vec3 vec3(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers");
    return {number(j[0], path + "[0]"), number(j[1], path + "[1]"), number(j[2], path + "[2]")};
  }
  std::string text(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "must be a string");
    return j.get<std::string>();
  }
  // {"xyz": [m], "rpy_deg": [deg]} (rpy optional)
  Pose pose(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, "must be an object with xyz and rpy_deg");
    Pose X = Pose::Identity();
    X.translation() = vec3(member(j, path, "xyz"), path + ".xyz");
    if (!(X.translation().cwiseAbs().maxCoeff() <= limits::kMaxCoordinate))
      fail(path + ".xyz", "must lie within 100 m of the world origin");
    if (j.contains("rpy_deg")) {
      const Vec3 r = vec3(j.at("rpy_deg"), path + ".rpy_deg") * (std::numbers::pi / 180.0);
      X.linear() = (Eigen::AngleAxisd(r.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vec3::UnitY()) *
                    Eigen::AngleAxisd(r.x(), Vec3::UnitX()))
                       .toRotationMatrix();
    }
    return X;
  }
};

/// "tool_rack": {"cups": [m, ...], "q_deg": [deg, ...], "change_s": s}.
motion::ToolRack parse_rack(const Reader& r, const nlohmann::json& j) {
  r.allow_only(j, "tool_rack", {"cups", "q_deg", "change_s"});
  motion::ToolRack rack;
  const auto& cups = r.member(j, "tool_rack", "cups");
  if (!cups.is_array() || cups.empty()) r.fail("tool_rack.cups", "must be a non-empty array of lip diameters [m]");
  if (cups.size() > 16) r.fail("tool_rack.cups", "lists more than 16 cups");
  for (std::size_t k = 0; k < cups.size(); ++k) {
    const std::string path = "tool_rack.cups[" + std::to_string(k) + "]";
    const double d = r.number(cups[k], path);
    if (!(d >= 0.005 && d <= 0.3)) r.fail(path, "must be a lip diameter between 0.005 and 0.3 m (got " + std::to_string(d) + ")");
    for (const double e : rack.cups)
      if (std::abs(e - d) < 1e-9) r.fail(path, "lists the same cup twice");
    rack.cups.push_back(d);
  }
  std::sort(rack.cups.begin(), rack.cups.end());
  const auto& q = r.member(j, "tool_rack", "q_deg");
  if (!q.is_array() || q.empty()) r.fail("tool_rack.q_deg", "must be an array of numbers (the arm's joints at the rack)");
  if (q.size() > limits::kMaxJoints) r.fail("tool_rack.q_deg", "lists more than 64 joints");
  rack.q.resize(static_cast<Eigen::Index>(q.size()));
  for (std::size_t k = 0; k < q.size(); ++k)
    rack.q(static_cast<Eigen::Index>(k)) = r.number(q[k], "tool_rack.q_deg[" + std::to_string(k) + "]") * std::numbers::pi / 180.0;
  rack.change_time = r.number(r.member(j, "tool_rack", "change_s"), "tool_rack.change_s");
  if (!(rack.change_time >= 0 && rack.change_time <= 600)) r.fail("tool_rack.change_s", "must be between 0 and 600 s");
  return rack;
}

}  // namespace

motion::Cell parse_cell(const nlohmann::json& j, const std::filesystem::path& base_dir, const std::string& source) {
  const Reader r{source};
  if (!j.is_object()) r.fail("(root)", "must be an object");
  r.allow_only(j, "", {"format", "description", "units", "angle_units", "robot", "container", "pick_station", "obstacles",
                      "tool_rack"});
  if (j.contains("format") && j.at("format") != "robopack.cell/1") r.fail("format", "must be \"robopack.cell/1\"");
  if (j.contains("units") && j.at("units") != "m") r.fail("units", "must be \"m\"");
  if (j.contains("angle_units") && j.at("angle_units") != "deg") r.fail("angle_units", "must be \"deg\"");
  if (j.contains("description")) r.text(j.at("description"), "description");
  motion::Cell cell;
  const auto& robot = r.member(j, "", "robot");
  r.allow_only(robot, "robot", {"urdf", "tool_urdf", "base", "home_deg", "base_link", "tip_link", "packages", "ik"});
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path path(p);
    return (path.is_absolute() ? path : base_dir / path).lexically_normal();
  };
  cell.robot_urdf = resolve(r.text(r.member(robot, "robot", "urdf"), "robot.urdf"));
  cell.tool_urdf = resolve(r.text(r.member(robot, "robot", "tool_urdf"), "robot.tool_urdf"));
  if (robot.contains("base_link")) cell.base_link = r.text(robot.at("base_link"), "robot.base_link");
  if (robot.contains("tip_link")) cell.tip_link = r.text(robot.at("tip_link"), "robot.tip_link");
  if (robot.contains("packages")) {
    const auto& p = robot.at("packages");
    if (!p.is_object()) r.fail("robot.packages", "must be an object {\"package name\": \"folder\"}");
    for (const auto& [name, dir] : p.items()) {
      const std::string path = "robot.packages." + name;
      if (name.empty() || name.front() == '/' || name.back() == '/') r.fail(path, "a package name must not be empty or start or end with '/'");
      const std::filesystem::path folder = resolve(r.text(dir, path));
      if (!std::filesystem::is_directory(folder)) r.fail(path, "folder '" + folder.string() + "' does not exist");
      cell.packages[name] = folder;
    }
  }
  if (robot.contains("ik")) {
    const std::string ik = r.text(robot.at("ik"), "robot.ik");
    try {
      cell.ik = robot::ik_solver_from_string(ik);
    } catch (const Error& e) {
      r.fail("robot.ik", e.what());
    }
  }
  if (robot.contains("base")) {
    r.allow_only(robot.at("base"), "robot.base", {"xyz", "rpy_deg"});
    cell.X_world_base = r.pose(robot.at("base"), "robot.base");
  }
  if (robot.contains("home_deg")) {
    const auto& h = robot.at("home_deg");
    if (!h.is_array() || h.empty()) r.fail("robot.home_deg", "must be an array of numbers");
    if (h.size() > limits::kMaxJoints) r.fail("robot.home_deg", "lists more than 64 joints");
    cell.home.resize(static_cast<Eigen::Index>(h.size()));
    for (std::size_t k = 0; k < h.size(); ++k) {
      cell.home(static_cast<Eigen::Index>(k)) =
          r.number(h[k], "robot.home_deg[" + std::to_string(k) + "]") * std::numbers::pi / 180.0;
    }
  }
  r.allow_only(r.member(j, "", "container"), "container", {"xyz", "rpy_deg"});
  cell.X_world_container = r.pose(r.member(j, "", "container"), "container");
  r.allow_only(r.member(j, "", "pick_station"), "pick_station", {"xyz", "rpy_deg"});
  cell.X_world_pick = r.pose(r.member(j, "", "pick_station"), "pick_station");
  if (j.contains("obstacles")) {
    const auto& obs = j.at("obstacles");
    if (!obs.is_array()) r.fail("obstacles", "must be an array");
    if (obs.size() > limits::kMaxObstacles) r.fail("obstacles", "lists more than 1000 obstacles");
    for (std::size_t k = 0; k < obs.size(); ++k) {
      const std::string path = "obstacles[" + std::to_string(k) + "]";
      r.allow_only(obs[k], path, {"name", "xyz", "rpy_deg", "size"});
      motion::BoxObstacle b;
      b.name = obs[k].contains("name") ? r.text(obs[k].at("name"), path + ".name") : path;
      b.X_world_box = r.pose(obs[k], path);
      b.size = r.vec3(r.member(obs[k], path, "size"), path + ".size");
      if (!(b.size.minCoeff() > 0)) r.fail(path + ".size", "every size must be > 0");
      if (!(b.size.maxCoeff() <= 1000)) r.fail(path + ".size", "every size must be <= 1000 m");
      cell.obstacles.push_back(b);
    }
  }
  if (j.contains("tool_rack")) cell.rack = parse_rack(r, j.at("tool_rack"));
  return cell;
}

motion::Cell read_cell_file(const std::filesystem::path& path) {
  const nlohmann::json j = parse_json_text(read_text_file(path), path.string());
  return parse_cell(j, path.parent_path(), path.string());
}

std::filesystem::path default_cell_path() { return data_dir() / "cells" / "default.json"; }

}  // namespace robopack::io
