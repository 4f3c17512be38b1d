#include "robopack/sim/execute_io.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace robopack::sim {

namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot read the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json parse_text(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
}

const json& at(const json& j, const std::string& key, const std::string& where, const std::string& source) {
  if (!j.is_object() || !j.contains(key)) throw Error(source + ": " + where + ": missing '" + key + "'");
  return j.at(key);
}

Eigen::VectorXd vec(const json& j, const std::string& where, const std::string& source) {
  if (!j.is_array()) throw Error(source + ": " + where + ": must be an array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t k = 0; k < j.size(); ++k) {
    if (!j[k].is_number()) throw Error(source + ": " + where + "[" + std::to_string(k) + "]: must be a number");
    v(static_cast<Eigen::Index>(k)) = j[k].get<double>();
    if (!std::isfinite(v(static_cast<Eigen::Index>(k)))) throw Error(source + ": " + where + ": not finite");
  }
  return v;
}

/// The checked "items" array of a robopack.trajectory/1 document `j` (read from `source`).
const json& trajectory_items(const json& j, const std::string& source) {
  if (!j.is_object() || j.value("format", "") != "robopack.trajectory/1")
    throw Error(source + ": format: expected \"robopack.trajectory/1\"");
  const json& items = at(j, "items", "$", source);
  if (!items.is_array()) throw Error(source + ": items: must be an array");
  return items;
}

}  // namespace

std::vector<ItemTrajectory> parse_trajectories(const std::string& json_text, const Order& order,
                                               const std::string& source) {
  return trajectories_from_json(parse_text(json_text, source), order, source);
}

std::vector<ItemTrajectory> trajectories_from_json(const json& j, const Order& order, const std::string& source) {
  const json& items = trajectory_items(j, source);
  std::vector<ItemTrajectory> out;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string where = "items[" + std::to_string(k) + "]";
    const json& it = items[k];
    if (!it.value("success", false)) continue;
    ItemTrajectory tr;
    tr.item = at(it, "index", where, source).get<int>();
    if (tr.item < 0 || tr.item >= static_cast<int>(order.items.size()))
      throw Error(source + ": " + where + ".index: " + std::to_string(tr.item) + " is not an item of the order");
    const std::string id = it.value("id", "");
    if (id != order.items[tr.item].id)
      throw Error(source + ": " + where + ".id: '" + id + "', the order's item " + std::to_string(tr.item) + " is '" +
                  order.items[tr.item].id + "'");
    const json& traj = at(it, "trajectory", where, source);
    const json& t = at(traj, "t", where + ".trajectory", source);
    const json& q = at(traj, "q", where + ".trajectory", source);
    const json& qd = at(traj, "qd", where + ".trajectory", source);
    if (!t.is_array() || !q.is_array() || !qd.is_array() || q.size() != t.size() || qd.size() != t.size())
      throw Error(source + ": " + where + ".trajectory: t, q and qd must be arrays of the same length");
    for (std::size_t s = 0; s < t.size(); ++s) {
      const double ts = t[s].get<double>();
      Eigen::VectorXd qs = vec(q[s], where + ".trajectory.q[" + std::to_string(s) + "]", source);
      Eigen::VectorXd qds = vec(qd[s], where + ".trajectory.qd[" + std::to_string(s) + "]", source);
      // A repeated sample (the same time and configuration, as the file's 6 decimals can make
      // of a zero-length piece at a rest vertex) is the same point: kept once.
      if (!tr.t.empty() && std::abs(ts - tr.t.back()) <= 1e-9 && qs.size() == tr.q.back().size() &&
          (qs - tr.q.back()).cwiseAbs().maxCoeff() <= 1e-6 && (qds - tr.qd.back()).cwiseAbs().maxCoeff() <= 1e-5)
        continue;
      tr.t.push_back(ts);
      tr.q.push_back(std::move(qs));
      tr.qd.push_back(std::move(qds));
    }
    if (it.contains("tool_q")) tr.tool_q = vec(it["tool_q"], where + ".tool_q", source);
    if (it.contains("tool_turn_s")) {
      if (!it["tool_turn_s"].is_number() || !(it["tool_turn_s"].get<double>() >= 0))
        throw Error(source + ": " + where + ".tool_turn_s: must be a number >= 0");
      tr.tool_turn = it["tool_turn_s"].get<double>();
    }
    std::map<std::string, Eigen::VectorXd> wp;
    for (const json& w : at(it, "waypoints", where, source))
      wp[w.value("name", "")] = vec(at(w, "q", where + ".waypoints", source), where + ".waypoints.q", source);
    for (const char* name : {"pre-pick", "pick", "pre-place", "place"})
      if (!wp.count(name)) throw Error(source + ": " + where + ".waypoints: missing '" + name + "'");
    // The lift's end: the last vertex of the "lift" segment when it is not pre-pick (a side grasp).
    std::optional<Eigen::VectorXd> lifted;
    const auto segs = it.find("segments");
    if (segs != it.end() && segs->is_array())
      for (const json& sg : *segs) {
        const auto nm = sg.find("name");
        const auto path = sg.find("path");
        if (nm == sg.end() || !nm->is_string() || *nm != "lift" || path == sg.end() || !path->is_array() || path->empty())
          continue;
        Eigen::VectorXd e = vec(path->back(), where + ".segments.lift.path", source);
        if (e.size() == wp["pre-pick"].size() && (e - wp["pre-pick"]).cwiseAbs().maxCoeff() > 1e-4) lifted = std::move(e);
      }
    // The file keeps 6 decimals: match within 1e-4 rad.
    if (lifted)
      mark_phases(tr, {wp["pre-pick"], wp["pick"], *lifted, wp["pre-place"], wp["place"]}, 1e-4);
    else
      mark_phases(tr, {wp["pre-pick"], wp["pick"], wp["pre-place"], wp["place"]}, 1e-4);
    out.push_back(std::move(tr));
  }
  return out;
}

std::vector<ItemTrajectory> read_trajectory_file(const std::filesystem::path& path, const Order& order) {
  return parse_trajectories(read_text(path), order, path.string());
}

std::map<int, std::string> parse_motion_failures(const std::string& json_text, const Order& order,
                                                 const std::string& source) {
  return motion_failures_from_json(parse_text(json_text, source), order, source);
}

std::map<int, std::string> motion_failures_from_json(const json& j, const Order& order, const std::string& source) {
  const json& items = trajectory_items(j, source);
  std::map<int, std::string> out;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string where = "items[" + std::to_string(k) + "]";
    const json& it = items[k];
    if (!it.is_object() || it.value("success", false)) continue;
    const std::string status = it.value("status", "failed");
    if (status == "not-packed") continue;
    const json& index = at(it, "index", where, source);
    if (!index.is_number_integer() || index.get<int>() < 0 || index.get<int>() >= static_cast<int>(order.items.size()))
      throw Error(source + ": " + where + ".index: not an item of the order");
    const std::string message = it.contains("message") && it["message"].is_string() ? it["message"].get<std::string>() : "";
    out[index.get<int>()] = message.empty() ? status : status + ": " + message;
  }
  return out;
}

std::map<int, std::string> read_motion_failures(const std::filesystem::path& path, const Order& order) {
  return parse_motion_failures(read_text(path), order, path.string());
}

void explain_missing_motions(ExecutionResult& result, const std::map<int, std::string>& why) {
  for (ItemExecution& ex : result.items) {
    if (ex.has_trajectory || ex.explanation.empty()) continue;
    const auto w = why.find(ex.order_index);
    if (w == why.end()) continue;
    const std::string before = ex.explanation;
    ex.explanation += " (" + w->second + ")";
    for (std::string& f : result.failures)
      if (f == before) f = ex.explanation;
  }
}

ExecutionCell parse_execution_cell(const std::string& json_text, const std::filesystem::path& base_dir,
                                   const std::string& source) {
  // The motion planner's reader (validation, units, relative paths); the executor keeps
  // what it needs.
  const motion::Cell c = io::parse_cell(parse_text(json_text, source), base_dir, source);
  ExecutionCell cell;
  cell.robot_urdf = c.robot_urdf;
  cell.tool_urdf = c.tool_urdf;
  cell.base_link = c.base_link;
  cell.tip_link = c.tip_link;
  cell.packages = c.packages;
  cell.X_world_base = c.X_world_base;
  cell.X_world_container = c.X_world_container;
  cell.X_world_pick = c.X_world_pick;
  for (const motion::BoxObstacle& b : c.obstacles) cell.obstacles.push_back({b.name, b.X_world_box, b.size});
  return cell;
}

ExecutionCell read_execution_cell(const std::filesystem::path& path) {
  return parse_execution_cell(read_text(path), path.parent_path(), path.string());
}

std::filesystem::path default_execution_cell_path() { return io::default_cell_path(); }

}  // namespace robopack::sim
