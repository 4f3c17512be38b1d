#include "robopack/sim/result_json.hpp"

#include <cmath>

namespace robopack::sim {

namespace {

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json noise_to_json(const ExecuteOptions& o) {
  return {{"enabled", o.noise.enabled},
          {"seed", o.noise.seed},
          {"pick_position_m", o.noise.pick_position},
          {"pick_yaw_rad", o.noise.pick_yaw},
          {"size_m", o.noise.size},
          {"joint_offset_rad", o.noise.joint_offset},
          {"gain_scale", o.noise.gain_scale},
          {"perception", o.perception.enabled},
          {"perception_position_m", o.perception.position},
          {"perception_yaw_rad", o.perception.yaw},
          {"perception_size_m", o.perception.size},
          {"place_correction", o.perception.place_correction},
          {"place_margin_m", o.perception.place_margin},
          {"max_place_shift_m", o.perception.max_place_shift},
          {"box_camera", o.box_camera.enabled},
          {"box_camera_position_m", o.box_camera.position},
          {"box_camera_yaw_rad", o.box_camera.yaw},
          {"box_camera_margin_m", o.box_camera.margin},
          {"box_camera_max_shift_m", o.box_camera.max_shift},
          {"retime_held", o.perception.retime_held},
          {"retime_max_load", o.perception.retime_max_load}};
}

nlohmann::json held_timing_to_json(const std::vector<HeldSegmentTiming>& hs) {
  nlohmann::json out = nlohmann::json::array();
  for (const HeldSegmentTiming& h : hs)
    out.push_back({{"phase", h.phase}, {"model_load", h.load}, {"time_scale", h.time_scale},
                   {"retimed_model_load", h.retimed_load}, {"simulated_load", h.simulated_load}});
  return out;
}

nlohmann::json corrections_to_json(const std::vector<DescentCorrection>& cs) {
  nlohmann::json out = nlohmann::json::array();
  for (const DescentCorrection& c : cs)
    out.push_back({{"kind", c.kind == DescentCorrection::Kind::Touch     ? "touch"
                            : c.kind == DescentCorrection::Kind::Support ? "support"
                                                                               : "abort"},
                   {"time_s", c.time},
                   {"force_n", c.force},
                   {"height_above_release_m", c.height},
                   {"move_m", {c.move.x(), c.move.y()}},
                   {"other", c.other},
                   {"reason", c.reason}});
  return out;
}

}  // namespace

Status status_of(const VerifyResult& r) {
  if (!r.simulation_ok || r.items_checked <= 0) return Status::failed;
  return r.items_within_tolerance >= r.items_checked && r.stable ? Status::ok : Status::partial;
}

Status status_of(const ExecutionResult& r) {
  if (!r.simulation_ok) return Status::failed;
  return status_of_count(r.items_placed_ok, r.items_total);
}

Status status_of(const MonteCarloResult& r) {
  if (r.runs <= 0 || !(r.placed_ok_share > 0.0)) return Status::failed;
  return r.placed_ok_share >= 1.0 ? Status::ok : Status::partial;
}

nlohmann::json verify_to_json(const VerifyResult& r, const VerifyOptions& o, const std::vector<std::string>& pictures) {
  nlohmann::json items = nlohmann::json::array();
  for (const ItemCheck& c : r.items) {
    items.push_back({{"id", c.id},
                     {"index", c.order_index},
                     {"planned_position_m", vec(c.planned_position)},
                     {"final_position_m", vec(c.final_position)},
                     {"position_error_m", c.position_error},
                     {"orientation_error_rad", c.orientation_error},
                     {"tilt_rad", c.tilt},
                     {"settled_position_error_m", c.settled_position_error},
                     {"settled_orientation_error_rad", c.settled_orientation_error},
                     {"final_speed_m_s", c.final_speed},
                     {"final_angular_speed_rad_s", c.final_angular_speed},
                     {"at_rest", c.at_rest},
                     {"toppled", c.toppled},
                     {"settled_within_tolerance", c.settled_within_tolerance},
                     {"within_tolerance", c.within_tolerance}});
  }
  nlohmann::json transport = nlohmann::json::array();
  for (const TransportPhase& p : o.transport)
    transport.push_back({{"acceleration_m_s2", {p.acceleration.x(), p.acceleration.y()}}, {"duration_s", p.duration}});
  return {{"status", std::string(to_string(status_of(r)))},
          {"items_checked", r.items_checked},
          {"items_within_tolerance", r.items_within_tolerance},
          {"items_settled_within_tolerance", r.items_settled_within_tolerance},
          {"share_within_tolerance",
           r.items_checked > 0 ? static_cast<double>(r.items_within_tolerance) / r.items_checked : 1.0},
          {"max_displacement_m", r.max_displacement},
          {"max_tilt_rad", r.max_tilt},
          {"toppled_items", r.toppled_items},
          {"items_not_at_rest", r.items_not_at_rest},
          {"stable", r.stable},
          {"simulation_ok", r.simulation_ok},
          {"message", r.message},
          {"simulated_time_s", r.simulated_time},
          {"steps", r.steps},
          {"phantom_contacts", r.phantom_contacts},
          {"wall_time_s", r.wall_time},
          {"options",
           {{"timestep_s", o.timestep},
            {"friction", o.friction},
            {"impratio", o.impratio},
            {"release_gap_m", o.release_gap},
            {"transport", transport},
            {"position_tolerance_m", o.position_tolerance},
            {"orientation_tolerance_rad", o.orientation_tolerance},
            {"topple_tilt_rad", o.topple_tilt},
            {"stable_displacement_m", o.stable_displacement}}},
          {"pictures", pictures},
          {"items", items}};
}

nlohmann::json execution_to_json(const ExecutionResult& r, const ExecuteOptions& o,
                                 const std::vector<std::string>& pictures) {
  nlohmann::json items = nlohmann::json::array();
  for (const ItemExecution& e : r.items) {
    items.push_back({{"id", e.id},
                     {"index", e.order_index},
                     {"name", e.name},
                     {"has_trajectory", e.has_trajectory},
                     {"cup_m", e.cup_diameter > 0 ? nlohmann::json(e.cup_diameter) : nlohmann::json(nullptr)},
                     {"picked", e.picked},
                     {"dropped", e.dropped},
                     {"released_at_height", e.released_at_height},
                     {"release_height_error_m", e.release_height_error},
                     {"peak_suction_load", e.peak_suction_load},
                     {"max_cup_tilt_rad", e.max_cup_tilt},
                     {"peak_acceleration_m_s2", e.peak_acceleration},
                     {"unintended_contacts", e.unintended_contacts},
                     {"peak_contact_force_n", e.peak_contact_force},
                     {"pick_offset_m", e.pick_offset},
                     {"pick_yaw_offset_rad", e.pick_yaw_offset},
                     {"pick_corrected", e.pick_corrected},
                     {"pick_retries", e.pick_retries},
                     {"measurement_error_m", e.measurement_error},
                     {"correction_residual_m", e.correction_residual},
                     {"size_measurement_error_m", e.size_measurement_error},
                     {"place_shift_m", {e.place_shift.x(), e.place_shift.y()}},
                     {"box_seen_error_m", e.box_seen_error},
                     {"box_replan_time_s", e.box_replan_time},
                     {"held_timing", held_timing_to_json(e.held_timing)},
                     {"grasp_offset_m", e.grasp_offset},
                     {"grasp_yaw_offset_rad", e.grasp_yaw_offset},
                     {"placed_position_m", {e.placed_position.x(), e.placed_position.y(), e.placed_position.z()}},
                     {"placed_position_error_m", e.placed_position_error},
                     {"placed_orientation_error_rad", e.placed_orientation_error},
                     {"settled_position_error_m", e.settled_position_error},
                     {"settled_orientation_error_rad", e.settled_orientation_error},
                     {"final_position_m", {e.final_position.x(), e.final_position.y(), e.final_position.z()}},
                     {"position_error_m", finite_or_null(e.position_error)},
                     {"orientation_error_rad", e.orientation_error},
                     {"tilt_rad", e.tilt},
                     {"tipped", e.tipped},
                     {"placed_ok", e.placed_ok},
                     {"descent_corrections", corrections_to_json(e.descent_corrections)},
                     {"descent_aborted", e.descent_aborted},
                     {"descent_report", e.descent_report},
                     {"explanation", e.explanation}});
  }
  nlohmann::json contacts = nlohmann::json::array();
  for (const ContactEvent& c : r.contacts)
    contacts.push_back({{"item", c.item}, {"subject", c.subject}, {"other", c.other}, {"phase", c.phase},
                        {"time_s", c.time}, {"peak_force_n", c.peak_force},
                        {"planned_gap_m", finite_or_null(c.planned_gap)}});
  return {{"status", std::string(to_string(status_of(r)))},
          {"items_total", r.items_total},
          {"items_placed_ok", r.items_placed_ok},
          {"collisions", r.collisions},
          {"dropped", r.dropped},
          {"not_picked", r.not_picked},
          {"pick_retries", r.pick_retries},
          {"max_pose_error_m", finite_or_null(r.max_pose_error)},
          {"max_orientation_error_rad", r.max_orientation_error},
          {"max_tracking_error_rad", r.max_tracking_error},
          {"corrected_picks", r.corrected_picks},
          {"max_correction_residual_m", r.max_correction_residual},
          {"place_corrections", r.place_corrections},
          {"max_place_shift_m", r.max_place_shift},
          {"max_grasp_offset_m", r.max_grasp_offset},
          {"guarded_descent", o.guard.enabled},
          {"descent_touches", r.descent_touches},
          {"early_releases", r.early_releases},
          {"phantom_contacts", r.phantom_contacts},
          {"descent_aborts", r.descent_aborts},
          {"descent_reports", r.descent_reports},
          {"success", r.success},
          {"simulation_ok", r.simulation_ok},
          {"message", r.message},
          {"failures", r.failures},
          {"simulated_time_s", r.simulated_time},
          {"robot_time_s", r.robot_time},
          {"wall_time_s", r.wall_time},
          {"real_time_factor", r.real_time_factor},
          {"cup_diameter_m", r.cup_diameter},
          {"holding_force_n", r.holding_force},
          {"noise", noise_to_json(o)},
          {"steps", r.steps},
          {"pictures", pictures},
          {"contacts", contacts},
          {"items", items}};
}

nlohmann::json monte_carlo_to_json(const Order& order, const MonteCarloResult& mc, const ExecuteOptions& options) {
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t k = 0; k < mc.order_index.size(); ++k)
    items.push_back({{"index", mc.order_index[k]}, {"id", order.items[static_cast<std::size_t>(mc.order_index[k])].id},
                     {"success_rate", mc.item_success_rate[k]}});
  return {{"status", std::string(to_string(status_of(mc)))},
          {"runs", mc.runs},
          {"placed_ok_share", mc.placed_ok_share},
          {"noise", noise_to_json(options)},
          {"successful_runs", mc.successful_runs},
          {"failures", mc.failures},
          {"wall_time_s", mc.wall_time},
          {"items", items}};
}

std::vector<std::string> write_pictures(const std::filesystem::path& dir, const std::vector<Image>& images) {
  std::vector<std::string> paths;
  std::filesystem::create_directories(dir);
  for (const Image& im : images) {
    const std::string path = (dir / (im.name + ".png")).string();
    write_png(path, im);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace robopack::sim
