#include "robopack/io/trajectory_json.hpp"

#include <cmath>
#include <numbers>

namespace robopack::io {
namespace {

double round6(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::json vec(const motion::VecX& q) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < q.size(); ++k) a.push_back(round6(q(k)));
  return a;
}

nlohmann::json pose(const motion::Pose& X) {
  const Eigen::Quaterniond r(X.linear());
  return {{"xyz", {round6(X.translation().x()), round6(X.translation().y()), round6(X.translation().z())}},
          {"quat_wxyz", {round6(r.w()), round6(r.x()), round6(r.y()), round6(r.z())}}};
}

}  // namespace

nlohmann::json motion_to_json(const Order& order, const motion::RobotCell& cell, const motion::MotionResult& result) {
  nlohmann::json j;
  j["format"] = "robopack.trajectory/1";
  j["order"] = order.name;
  j["robot"] = cell.model.name;
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& jt : cell.model.joints) joints.push_back(jt.name);
  j["joints"] = joints;
  nlohmann::json tool_joints = nlohmann::json::array();
  for (const auto& jt : cell.tool.joints) tool_joints.push_back(jt.name);
  j["tool_joints"] = tool_joints;
  j["units"] = {{"time", "s"}, {"angle", "rad"}, {"length", "m"}};
  j["status"] = std::string(to_string(motion::status_of(result)));
  j["summary"] = {{"items_attempted", result.attempted},
                  {"items_succeeded", result.succeeded},
                  {"time_s", result.time_s},
                  {"collision_checks", result.collision_checks}};
  nlohmann::json items = nlohmann::json::array();
  for (const motion::ItemMotion& m : result.items) {
    nlohmann::json it;
    it["id"] = m.item_id;
    it["index"] = m.item;
    it["status"] = std::string(motion::to_string(m.status));
    it["success"] = m.status == motion::MotionStatus::Success;
    it["message"] = m.message;
    it["theta_tried"] = m.theta_tried;
    it["planning_time_s"] = m.planning_time_s;
    if (m.status == motion::MotionStatus::Success) {
      it["grasp_face"] = m.grasp_face;
      it["transfer_method"] = m.transfer_method;
      it["theta_z_deg"] = round6(m.theta_z * 180 / std::numbers::pi);
      it["theta_z_pick_deg"] = round6(m.theta_z_pick * 180 / std::numbers::pi);
      it["tool_q"] = vec(m.tool_q);
      it["tool_turn_s"] = round6(m.tool_turn_time);
      if (m.cup_diameter > 0) it["cup_m"] = round6(m.cup_diameter);
      it["tool_change_s"] = round6(m.tool_change_time);
      it["tool_poses"] = {{"pick", pose(m.X_world_tip_pick)},
                          {"pre_place", pose(m.X_world_tip_preplace)},
                          {"place", pose(m.X_world_tip_place)}};
      nlohmann::json wps = nlohmann::json::array();
      for (const auto& w : m.waypoints) wps.push_back({{"name", w.name}, {"q", vec(w.q)}});
      it["waypoints"] = wps;
      nlohmann::json segs = nlohmann::json::array();
      for (const auto& s : m.segments) {
        nlohmann::json path = nlohmann::json::array();
        for (const auto& q : s.path) path.push_back(vec(q));
        nlohmann::json seg = {{"name", s.name}, {"with_item", s.with_item}, {"planned", s.planned}, {"path", path}};
        if (s.with_item) {  // optional fields (readers ignore what they do not know)
          seg["max_tilt_rad"] = round6(s.max_tilt);
          seg["time_scale"] = round6(s.time_scale);
          seg["peak_item_acceleration_m_s2"] = round6(s.peak_item_acceleration);
          seg["peak_suction_load"] = round6(s.peak_suction_load);
          if (!s.stops.empty()) seg["stops"] = s.stops;
        }
        segs.push_back(seg);
      }
      it["segments"] = segs;
      nlohmann::json t = nlohmann::json::array(), q = nlohmann::json::array(), qd = nlohmann::json::array();
      for (const auto& p : m.trajectory) {
        t.push_back(round6(p.t));
        q.push_back(vec(p.q));
        qd.push_back(vec(p.qd));
      }
      it["trajectory"] = {{"t", t}, {"q", q}, {"qd", qd}};
      it["duration_s"] = m.trajectory.empty() ? 0.0 : m.trajectory.back().t;
    }
    items.push_back(it);
  }
  j["items"] = items;
  return j;
}

}  // namespace robopack::io
