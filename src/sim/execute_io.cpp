#include "robopack/sim/execute_io.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/limits.hpp"
#include "robopack/io/order_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace robopack::sim {

namespace {

using nlohmann::json;
namespace lim = io::limits;

/// The largest lip diameter an item's "cup_m" may give [m]: --cup-diameter's bound (pack::PlanOptions).
constexpr double kMaxCupDiameter = 1.0;

std::string read_text(const std::filesystem::path& path) { return io::read_text_file(path); }

/// The JSON reader of orders and plans (duplicate keys refused, input size capped).
json parse_text(const std::string& text, const std::string& source) { return io::parse_json_text(text, source); }

[[noreturn]] void fail(const std::string& source, const std::string& where, const std::string& what) {
  throw Error(source + ": " + where + ": " + what);
}

const json& at(const json& j, const std::string& key, const std::string& where, const std::string& source) {
  if (!j.is_object()) fail(source, where, "must be an object");
  if (!j.contains(key)) fail(source, where, "missing '" + key + "'");
  return j.at(key);
}

/// A finite number within +-bound (1e6: joint values, velocities; times get 1e9 s, so that a
/// trajectory 10^6 times too slow is refused for its duration, by the trajectory checks).
double number(const json& j, const std::string& where, const std::string& source, double bound = 1e6) {
  if (!j.is_number()) fail(source, where, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::abs(v) > bound)
    fail(source, where, bound == 1e6 ? "must be a finite number within +-1e6" : "must be a finite number within +-1e9");
  return v;
}

bool boolean(const json& j, const std::string& key, bool absent, const std::string& where, const std::string& source) {
  if (!j.is_object()) fail(source, where, "must be an object");
  const auto it = j.find(key);
  if (it == j.end()) return absent;
  if (!it->is_boolean()) fail(source, where + "." + key, "must be true or false");
  return it->get<bool>();
}

std::string text(const json& j, const std::string& key, const std::string& where, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) return {};
  if (!it->is_string()) fail(source, where.empty() ? key : where + "." + key, "must be a string");
  return it->get<std::string>();
}

int item_index(const json& it, const Order& order, const std::string& where, const std::string& source) {
  const json& index = at(it, "index", where, source);
  if (!index.is_number_integer() || index.get<long long>() < 0 ||
      index.get<long long>() >= static_cast<long long>(order.items.size()))
    fail(source, where + ".index", index.dump() + " is not an item of the order");
  return static_cast<int>(index.get<long long>());
}

Eigen::VectorXd vec(const json& j, const std::string& where, const std::string& source) {
  if (!j.is_array()) fail(source, where, "must be an array of numbers");
  if (j.size() > lim::kMaxJoints) fail(source, where, "more than 64 values");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t k = 0; k < j.size(); ++k)
    v(static_cast<Eigen::Index>(k)) = number(j[k], where + "[" + std::to_string(k) + "]", source);
  return v;
}

/// The checked "items" array of a robopack.trajectory/1 document `j` (read from `source`).
const json& trajectory_items(const json& j, const std::string& source) {
  if (!j.is_object() || !j.contains("format") || j.at("format") != "robopack.trajectory/1")
    throw Error(source + ": format: expected \"robopack.trajectory/1\"");
  const json& items = at(j, "items", "(top level)", source);
  if (!items.is_array()) throw Error(source + ": items: must be an array");
  if (items.size() > lim::kMaxItems) throw Error(source + ": items: more entries than an order may hold");
  return items;
}

/// The samples of one item's "trajectory" {t, q, qd}, repeated samples kept once.
void read_samples(const json& it, ItemTrajectory& tr, const std::string& where, const std::string& source) {
  const json& traj = at(it, "trajectory", where, source);
  const std::string w = where + ".trajectory";
  const json& t = at(traj, "t", w, source);
  const json& q = at(traj, "q", w, source);
  const json& qd = at(traj, "qd", w, source);
  if (!t.is_array() || !q.is_array() || !qd.is_array() || q.size() != t.size() || qd.size() != t.size())
    fail(source, w, "t, q and qd must be arrays of the same length");
  if (t.size() > lim::kMaxSamples) fail(source, w, "more than " + std::to_string(lim::kMaxSamples) + " samples");
  for (std::size_t s = 0; s < t.size(); ++s) {
    const double ts = number(t[s], w + ".t[" + std::to_string(s) + "]", source, 1e9);
    Eigen::VectorXd qs = vec(q[s], w + ".q[" + std::to_string(s) + "]", source);
    Eigen::VectorXd qds = vec(qd[s], w + ".qd[" + std::to_string(s) + "]", source);
    if (!tr.q.empty() && (qs.size() != tr.q.front().size() || qds.size() != qs.size()))
      fail(source, w + ".q[" + std::to_string(s) + "]", "has " + std::to_string(qs.size()) + " joints, sample 0 has " +
                                                            std::to_string(tr.q.front().size()));
    // A repeated sample (the same time and configuration, as the file's 6 decimals can make
    // of a zero-length piece at a rest vertex) is the same point: kept once.
    if (!tr.t.empty() && std::abs(ts - tr.t.back()) <= 1e-9 && qs.size() == tr.q.back().size() &&
        (qs.size() == 0 || ((qs - tr.q.back()).cwiseAbs().maxCoeff() <= 1e-6 &&
                            (qds - tr.qd.back()).cwiseAbs().maxCoeff() <= 1e-5)))
      continue;
    if (!tr.t.empty() && !(ts > tr.t.back()))
      fail(source, w + ".t[" + std::to_string(s) + "]", "time does not increase (" + std::to_string(ts) + " s after " +
                                                            std::to_string(tr.t.back()) + " s)");
    tr.t.push_back(ts);
    tr.q.push_back(std::move(qs));
    tr.qd.push_back(std::move(qds));
  }
  if (tr.t.size() < 2) fail(source, w, "needs at least 2 distinct samples");
  if (tr.q.front().size() == 0) fail(source, w + ".q[0]", "has no joint values");
}

/// The key configurations of one item's waypoints, in passage order (see mark_phases()).
std::vector<Eigen::VectorXd> key_configurations(const json& it, const std::string& where, const std::string& source) {
  std::map<std::string, Eigen::VectorXd> wp;
  const json& wps = at(it, "waypoints", where, source);
  if (!wps.is_array()) fail(source, where + ".waypoints", "must be an array");
  for (std::size_t k = 0; k < wps.size(); ++k) {
    const std::string w = where + ".waypoints[" + std::to_string(k) + "]";
    wp[text(wps[k].is_object() ? wps[k] : json::object(), "name", w, source)] = vec(at(wps[k], "q", w, source), w + ".q", source);
  }
  for (const char* name : {"pre-pick", "pick", "pre-place", "place"})
    if (!wp.count(name)) fail(source, where + ".waypoints", std::string("missing '") + name + "'");
  // The lift's end: the last vertex of the "lift" segment when it is not pre-pick (a side grasp).
  std::optional<Eigen::VectorXd> lifted;
  const auto segs = it.find("segments");
  if (segs != it.end() && segs->is_array())
    for (const json& sg : *segs) {
      if (!sg.is_object()) continue;
      const auto nm = sg.find("name");
      const auto path = sg.find("path");
      if (nm == sg.end() || !nm->is_string() || *nm != "lift" || path == sg.end() || !path->is_array() || path->empty())
        continue;
      Eigen::VectorXd e = vec(path->back(), where + ".segments.lift.path", source);
      if (e.size() == wp["pre-pick"].size() && e.size() > 0 && (e - wp["pre-pick"]).cwiseAbs().maxCoeff() > 1e-4)
        lifted = std::move(e);
    }
  if (lifted) return {wp["pre-pick"], wp["pick"], *lifted, wp["pre-place"], wp["place"]};
  return {wp["pre-pick"], wp["pick"], wp["pre-place"], wp["place"]};
}

}  // namespace

std::vector<ItemTrajectory> parse_trajectories(const std::string& json_text, const Order& order,
                                               const std::string& source) {
  return trajectories_from_json(parse_text(json_text, source), order, source);
}

std::vector<ItemTrajectory> trajectories_from_json(const json& j, const Order& order, const std::string& source) {
  const json& items = trajectory_items(j, source);
  std::vector<ItemTrajectory> out;
  std::vector<char> seen(order.items.size(), 0);
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string where = "items[" + std::to_string(k) + "]";
    const json& it = items[k];
    if (!boolean(it, "success", false, where, source)) continue;
    ItemTrajectory tr;
    tr.item = item_index(it, order, where, source);
    const std::string id = text(it, "id", where, source);
    if (id != order.items[tr.item].id)
      fail(source, where + ".id", "'" + id + "', the order's item " + std::to_string(tr.item) + " is '" +
                                      order.items[tr.item].id + "'");
    if (seen[tr.item]) fail(source, where, "a second trajectory for item '" + id + "'");
    seen[tr.item] = 1;
    read_samples(it, tr, where, source);
    if (it.contains("tool_q")) tr.tool_q = vec(it["tool_q"], where + ".tool_q", source);
    if (it.contains("tool_turn_s")) {
      tr.tool_turn = number(it["tool_turn_s"], where + ".tool_turn_s", source);
      if (!(tr.tool_turn >= 0)) fail(source, where + ".tool_turn_s", "must be >= 0");
    }
    // The cup the motion was planned with (absent in older files: the executor's cup).
    if (it.contains("cup_m")) {
      tr.cup_diameter = number(it["cup_m"], where + ".cup_m", source);
      if (!(tr.cup_diameter > 0 && tr.cup_diameter <= kMaxCupDiameter))
        fail(source, where + ".cup_m", "must be in (0, 1] m, got " + it["cup_m"].dump());
    }
    const std::vector<Eigen::VectorXd> keys = key_configurations(it, where, source);
    for (const Eigen::VectorXd& key : keys)
      if (key.size() != tr.q.front().size())
        fail(source, where + ".waypoints", "a waypoint has " + std::to_string(key.size()) + " joints, the samples " +
                                               std::to_string(tr.q.front().size()));
    // The file keeps 6 decimals: match within 1e-4 rad.
    try {
      mark_phases(tr, keys, 1e-4);
    } catch (const Error& e) {
      fail(source, where, e.what());
    }
    out.push_back(std::move(tr));
  }
  return out;
}

std::vector<ItemTrajectory> read_trajectory_file(const std::filesystem::path& path, const Order& order) {
  return parse_trajectories(read_text(path), order, path.string());
}

std::string parse_trajectory_plan_digest(const std::string& json_text, const std::string& source) {
  const json j = parse_text(json_text, source);
  trajectory_items(j, source);
  return text(j, "plan_digest", "", source);
}

std::string read_trajectory_plan_digest(const std::filesystem::path& path) {
  return parse_trajectory_plan_digest(read_text(path), path.string());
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
    if (!it.is_object() || boolean(it, "success", false, where, source)) continue;
    std::string status = text(it, "status", where, source);
    if (status.empty()) status = "failed";
    if (status == "not-packed") continue;
    const int index = item_index(it, order, where, source);
    const std::string message = text(it, "message", where, source);
    out[index] = message.empty() ? status : status + ": " + message;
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
