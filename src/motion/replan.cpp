#include "robopack/motion/replan.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

namespace robopack::motion {

void ReplanOptions::validate() const {
  if (max_rounds < 1) throw Error("replan.max_rounds: must be >= 1, got " + std::to_string(max_rounds));
  if (!(veto_margin >= 0)) throw Error("replan.veto_margin: must be >= 0, got " + std::to_string(veto_margin));
}

bool top_grasp_reachable(const RobotCell& cell, const Order& order, const ReachabilityMap& map, const Aabb& box,
                         const MotionOptions& options) {
  const Vec3 c = box.centre();
  const double h = box.size().z();
  const Vec3 p_place = cell.cell.X_world_container * Vec3(c.x(), c.y(), box.max.z() + options.release_gap);
  const double rim_z = (cell.cell.X_world_container * Vec3(0, 0, order.container.size.z())).z();
  const Vec3 p_preplace(p_place.x(), p_place.y(), std::max(p_place.z(), rim_z + options.clearance + h));
  // The place, the pre-place and the straight descent between them (a point every map cell):
  // one cup rotation must serve them all. Points the map does not cover do not restrict.
  std::uint32_t bits = ~0U;
  const double step = map.grid().resolution;
  const int n = std::max(1, static_cast<int>(std::ceil((p_preplace.z() - p_place.z()) / step)));
  for (int k = 0; k <= n && bits != 0U; ++k) {
    const Vec3 p = p_place + (static_cast<double>(k) / n) * (p_preplace - p_place);
    if (map.covers(p)) bits &= map.query(p);
  }
  return bits != 0U;
}

RobotPlan plan_with_robot(const Order& order, const arrange::PlannerOptions& planner_options, const RobotCell& cell,
                          const MotionOptions& motion_options, const ReachabilityMap* reach,
                          const ReplanOptions& options, const ReplanProgress& progress,
                          const MotionProgress& motion_progress) {
  options.validate();
  motion_options.validate();
  planner_options.validate();
  using clock = std::chrono::steady_clock;
  RobotPlan out;
  bool have_best = false;
  for (int round = 1; round <= options.max_rounds; ++round) {
    ReplanRound log;
    log.round = round;
    arrange::PlannerOptions po = planner_options;
    const arrange::PlacementFilter user = planner_options.accept;
    const std::vector<Veto>& vetoes = out.vetoes;
    int filtered = 0;
    const bool use_map = reach != nullptr && options.reachability_filter;
    po.accept = [&](int item, const Aabb& b) {
      if (user && !user(item, b)) return false;
      for (const Veto& v : vetoes)
        if (v.item == item && intersection_volume(v.box, b) > 0) return false;
      if (use_map && order.items[static_cast<std::size_t>(item)].graspable_from_top &&
          !top_grasp_reachable(cell, order, *reach, b, motion_options)) {
        ++filtered;
        return false;
      }
      return true;
    };
    const auto t0 = clock::now();
    Plan plan = arrange::plan_robopack(order, po);
    const auto t1 = clock::now();
    MotionResult motion = plan_motions(cell, order, plan, motion_options, reach, motion_progress);
    log.arrange_time_s = std::chrono::duration<double>(t1 - t0).count();
    log.motion_time_s = std::chrono::duration<double>(clock::now() - t1).count();
    log.packed = plan.packed_count();
    log.attempted = motion.attempted;
    log.succeeded = motion.succeeded;
    log.filtered = filtered;
    for (const ItemMotion& m : motion.items) {
      if (m.status == MotionStatus::Success || m.status == MotionStatus::NotPacked) continue;
      Veto v;
      v.item = m.item;
      v.box = plan.box(order, m.item).inflated(options.veto_margin);
      v.round = round;
      v.reason = std::string(to_string(m.status)) + ": " + m.message;
      log.new_vetoes.push_back(v);
    }
    out.vetoes.insert(out.vetoes.end(), log.new_vetoes.begin(), log.new_vetoes.end());
    const bool done = log.new_vetoes.empty();
    if (!have_best || motion.succeeded >= out.motion.succeeded) {
      out.plan = std::move(plan);
      out.motion = std::move(motion);
      out.chosen_round = round;
      have_best = true;
    }
    out.rounds.push_back(log);
    if (progress) progress(out.rounds.back());
    if (done) break;
  }
  return out;
}

}  // namespace robopack::motion
