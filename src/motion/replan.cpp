#include "robopack/motion/replan.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/collision.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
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

struct SideGraspReach::Impl {
  const Order* order = nullptr;
  MotionOptions options;
  SuctionModel suction;
  RobotCell side_cell;
  std::unique_ptr<CollisionWorld> world;  // the pitched tool, the cell's obstacles and the container
  std::map<std::array<long long, 8>, std::string> cache;  // (item, face, box in 0.1 mm): "" or why not
};

SideGraspReach::SideGraspReach(const RobotCell& cell, const Order& order, const MotionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (cell.cup_pitch < 0) throw Error("side-grasp filter: the cell's tool has no cup-direction joint");
  options.validate();
  impl_->order = &order;
  impl_->options = options;
  impl_->suction = options.suction;
  if (!(impl_->suction.cup_diameter > 0)) impl_->suction.cup_diameter = tool_cup_diameter(cell.model);
  impl_->side_cell = with_tool_joints(cell, side_grasp_tool_joints(cell));
  impl_->world = std::make_unique<CollisionWorld>(impl_->side_cell, options.collision);
  impl_->world->add_container(order.container.size, order.container.wall_thickness);
}

SideGraspReach::~SideGraspReach() = default;

std::vector<int> SideGraspReach::faces(int item, const Aabb& box, const std::vector<Aabb>& placed, std::string* why) {
  const Item& it = impl_->order->items.at(static_cast<std::size_t>(item));
  const Vec3 size = box.size();
  std::vector<int> out;
  std::string reasons;
  const auto note = [&](int f, const std::string& r) {
    if (why) reasons += (reasons.empty() ? "" : "; ") + std::string(arrange::kSideFaces[static_cast<std::size_t>(f)]) + ": " + r;
  };
  for (int f = 0; f < 4; ++f) {
    if (side_grasp_static_load(impl_->suction, it.mass, size, arrange::side_face_normal(f)) >
        impl_->suction.max_load) {
      note(f, "the cup cannot hold the item on it (its weight alone over suction.max_load × the holding force)");
      continue;
    }
    if (!arrange::side_access_free(box, f, impl_->order->container.size, placed)) {
      note(f, "no free column beside it");
      continue;
    }
    std::array<long long, 8> key{item, f};
    for (int k = 0; k < 3; ++k) {
      key[static_cast<std::size_t>(2 + k)] = std::llround(box.min(k) * 1e4);
      key[static_cast<std::size_t>(5 + k)] = std::llround(box.max(k) * 1e4);
    }
    auto hit = impl_->cache.find(key);
    if (hit == impl_->cache.end()) {
      ++checks_;
      hit = impl_->cache
                .emplace(key, side_grasp_descent_check(impl_->side_cell, *impl_->world, *impl_->order, box, f, impl_->options))
                .first;
    }
    if (hit->second.empty()) {
      out.push_back(f);
    } else {
      note(f, hit->second);
    }
  }
  if (why && out.empty()) *why = reasons;
  return out;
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
  std::unique_ptr<SideGraspReach> side;
  if (options.side_grasp_filter && cell.cup_pitch >= 0 &&
      std::any_of(order.items.begin(), order.items.end(), [](const Item& it) { return !it.graspable_from_top; })) {
    side = std::make_unique<SideGraspReach>(cell, order, motion_options);
  }
  const auto failed = [](const ItemMotion& m) {
    return m.status != MotionStatus::Success && m.status != MotionStatus::NotPacked;
  };
  // Each packed item's cup, as the arrangement's cup filter gives it (pack::plan): the planner
  // options' cups (the filter's), else the one the motion options name, else the cell's.
  const std::vector<arrange::CupOptions> cups =
      !planner_options.cups.empty()
          ? planner_options.cups
          : cup_options(motion_options.suction.cup_diameter > 0 ? std::vector<double>{motion_options.suction.cup_diameter}
                                                                : cell_cups(cell),
                        motion_options.suction);
  std::vector<int> left_out;        // the last round's: items whose motion failed in the best round
  std::vector<std::string> left_why;
  for (int round = 1; round <= options.max_rounds + (options.leave_out_failed ? 1 : 0); ++round) {
    ReplanRound log;
    log.round = round;
    const bool leave_out = round > options.max_rounds;
    if (leave_out) {
      for (const ItemMotion& m : out.motion.items) {
        if (!failed(m)) continue;
        left_out.push_back(m.item);
        left_why.push_back(std::string(to_string(m.status)) + ": " + m.message);
      }
      if (left_out.empty()) break;
      log.left_out = left_out;
    }
    arrange::PlannerOptions po = planner_options;
    const arrange::PlacementFilter user = planner_options.accept;
    const std::vector<Veto>& vetoes = out.vetoes;
    int filtered = 0, side_filtered = 0;
    const bool use_map = reach != nullptr && options.reachability_filter;
    po.accept = [&](int item, const Aabb& b) {
      if (user && !user(item, b)) return false;
      if (std::find(left_out.begin(), left_out.end(), item) != left_out.end()) return false;
      for (const Veto& v : vetoes)
        if (v.item == item && intersection_volume(v.box, b) > 0) return false;
      if (use_map && order.items[static_cast<std::size_t>(item)].graspable_from_top &&
          !top_grasp_reachable(cell, order, *reach, b, motion_options)) {
        ++filtered;
        return false;
      }
      // Side grasps: a reachable face against the walls alone (the final centring shift).
      if (side && !order.items[static_cast<std::size_t>(item)].graspable_from_top && side->faces(item, b, {}).empty()) {
        ++side_filtered;
        return false;
      }
      return true;
    };
    if (side) {
      // ... and among the items placed before it.
      const arrange::PlacedFilter user_placed = planner_options.accept_placed;
      po.accept_placed = [&, user_placed](int item, const Aabb& b, const std::vector<int>& placed,
                                         const std::vector<Aabb>& boxes) {
        if (user_placed && !user_placed(item, b, placed, boxes)) return false;
        if (order.items[static_cast<std::size_t>(item)].graspable_from_top) return true;
        std::vector<Aabb> others;
        others.reserve(placed.size());
        for (const int j : placed) others.push_back(boxes[static_cast<std::size_t>(j)]);
        if (!side->faces(item, b, others).empty()) return true;
        ++side_filtered;
        return false;
      };
    }
    const auto t0 = clock::now();
    Plan plan = arrange::plan_robopack(order, po);
    arrange::assign_cups(order, cups, plan);
    const auto t1 = clock::now();
    MotionResult motion = plan_motions(cell, order, plan, motion_options, reach, motion_progress);
    log.arrange_time_s = std::chrono::duration<double>(t1 - t0).count();
    log.motion_time_s = std::chrono::duration<double>(clock::now() - t1).count();
    log.packed = plan.packed_count();
    log.attempted = motion.attempted;
    log.succeeded = motion.succeeded;
    log.filtered = filtered;
    log.side_filtered = side_filtered;
    for (std::size_t k = 0; k < left_out.size(); ++k) {
      Placement& pl = plan.placements[static_cast<std::size_t>(left_out[k])];
      if (!pl.packed) {
        pl.reason = "left out: the robot's motion failed wherever the arrangement put it in " +
                    std::to_string(options.max_rounds) + " round" + (options.max_rounds == 1 ? "" : "s") + " (" +
                    left_why[k] + ")";
      }
    }
    for (const ItemMotion& m : motion.items) {
      if (!failed(m) || leave_out) continue;
      Veto v;
      v.item = m.item;
      v.box = plan.box(order, m.item).inflated(options.veto_margin);
      v.round = round;
      v.reason = std::string(to_string(m.status)) + ": " + m.message;
      log.new_vetoes.push_back(v);
    }
    out.vetoes.insert(out.vetoes.end(), log.new_vetoes.begin(), log.new_vetoes.end());
    const bool done = log.new_vetoes.empty();
    // The most valid motions, then the fewest failed ones, then the latest.
    const auto failures = [](const MotionResult& r) { return r.attempted - r.succeeded; };
    if (!have_best || motion.succeeded > out.motion.succeeded ||
        (motion.succeeded == out.motion.succeeded && failures(motion) <= failures(out.motion))) {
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
