#include "robopack/motion/planner.hpp"

#include "robopack/arrange/grasp_access.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/transfer.hpp"
#include "robopack/robot/kinematics.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

namespace robopack::motion {
namespace ob = ompl::base;
namespace og = ompl::geometric;

double side_grasp_static_load(const SuctionModel& suction, double mass, const Vec3& size, const Vec3& normal) {
  SuctionModel physical = suction;
  physical.safety_factor = 1.0;
  const double lever = 0.5 * std::abs(normal.dot(size));  // half the item's depth behind the face
  return suction_load_ratio(physical, mass, lever, -normal, Vec3::Zero());
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kIkLimitMargin = 0.01;  // [rad] keep key poses off the joint limits

Pose top_down(const Vec3& p, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(kPi, Vec3::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

double yaw_of(const Pose& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

std::string format_ratio(double r) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << r;
  return s.str();
}

std::string format_q(const VecX& q) {
  std::ostringstream s;
  s.precision(4);
  s << q.transpose();
  return s.str();
}

// Uniform sampling within the joint bounds from our own seeded generator (OMPL's RNG is
// seeded process-wide; this keeps planning repeatable per call).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::StateSampler(space), gen_(seed) {
    bounds_ = space->as<ob::RealVectorStateSpace>()->getBounds();
  }
  void sampleUniform(ob::State* state) override {
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t k = 0; k < bounds_.low.size(); ++k) {
      s->values[k] = std::uniform_real_distribution<double>(bounds_.low[k], bounds_.high[k])(gen_);
    }
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    const auto* n = near->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t k = 0; k < bounds_.low.size(); ++k) {
      const double lo = std::max(bounds_.low[k], n->values[k] - distance);
      const double hi = std::min(bounds_.high[k], n->values[k] + distance);
      s->values[k] = std::uniform_real_distribution<double>(lo, hi)(gen_);
    }
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    const auto* m = mean->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t k = 0; k < bounds_.low.size(); ++k) {
      s->values[k] = std::clamp(m->values[k] + std::normal_distribution<double>(0.0, stdDev)(gen_), bounds_.low[k],
                                bounds_.high[k]);
    }
  }

 private:
  ob::RealVectorBounds bounds_{0};
  std::mt19937_64 gen_;
};

// Checks a straight joint-space motion in steps small enough that no robot point moves more
// than `resolution` between checks (conservative travel bound).
struct MotionChecker {
  CollisionWorld* world = nullptr;
  VecX bound;            // [m/rad] per joint
  double resolution = 0.01;
  double max_joint_step = 1.0;  // [rad]
  const TiltLimit* tilt = nullptr;  // also reject configurations tilting the held item beyond its limit

  int steps(const VecX& a, const VecX& b) const {
    const VecX d = (b - a).cwiseAbs();
    const double travel = bound.dot(d);
    return std::max({1, static_cast<int>(std::ceil(travel / resolution)),
                      static_cast<int>(std::ceil(d.maxCoeff() / max_joint_step))});
  }
  // Whether every configuration on the segment (excluding a, including b) is free.
  bool free(const VecX& a, const VecX& b, std::string* what = nullptr, VecX* last_valid = nullptr,
            double* fraction = nullptr) const {
    const int n = steps(a, b);
    VecX q(a.size());
    for (int i = 1; i <= n; ++i) {
      q = a + (static_cast<double>(i) / n) * (b - a);
      if (world->in_collision(q, what) || (tilt && !tilt->ok(q))) {
        if (last_valid) *last_valid = a + (static_cast<double>(i - 1) / n) * (b - a);
        if (fraction) *fraction = static_cast<double>(i - 1) / n;
        return false;
      }
    }
    return true;
  }
};

class FineMotionValidator : public ob::MotionValidator {
 public:
  FineMotionValidator(const ob::SpaceInformationPtr& si, const MotionChecker& checker)
      : ob::MotionValidator(si), checker_(checker), n_(static_cast<int>(checker.bound.size())) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_.free(to_vec(s1), to_vec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    VecX lv;
    double f = 0;
    const VecX a = to_vec(s1);
    const bool ok = checker_.free(a, to_vec(s2), nullptr, &lv, &f);
    if (!ok) {
      if (last.first) {
        auto* st = last.first->as<ob::RealVectorStateSpace::StateType>();
        for (int k = 0; k < n_; ++k) st->values[k] = lv(k);
      }
      last.second = f;
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  VecX to_vec(const ob::State* s) const {
    const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
    return Eigen::Map<const VecX>(st->values, n_);
  }

 private:
  MotionChecker checker_;
  int n_;
};

// Random shortcuts: replace the stretch between two random points of the path by a straight
// segment when it is free.
void shortcut(std::vector<VecX>& path, const MotionChecker& checker, int attempts, std::mt19937_64& gen) {
  if (path.size() > 2 && checker.free(path.front(), path.back())) {
    path = {path.front(), path.back()};
    return;
  }
  for (int a = 0; a < attempts && path.size() > 2; ++a) {
    std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
    std::size_t i = pick(gen), j = pick(gen);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    if (checker.free(path[i], path[j])) path.erase(path.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                                                   path.begin() + static_cast<std::ptrdiff_t>(j));
  }
}

enum class PlanOutcome { Found, Timeout, StartInCollision, GoalInCollision };

PlanOutcome plan_rrt(const RobotCell& cell, CollisionWorld& world, const MotionChecker& checker, const VecX& from,
                     const VecX& to, const MotionOptions& options, std::uint64_t seed, std::vector<VecX>& path,
                     std::string& why, int iterations = 0, double time_cap = 0.0) {
  if (iterations <= 0) iterations = options.rrt_iterations;
  if (time_cap <= 0) time_cap = options.planning_time;
  if (world.in_collision(from, &why)) return PlanOutcome::StartInCollision;
  if (world.in_collision(to, &why)) return PlanOutcome::GoalInCollision;
  if (checker.free(from, to)) {
    path = {from, to};
    return PlanOutcome::Found;
  }
  const int n = cell.model.nq();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int k = 0; k < n; ++k) {
    bounds.setLow(static_cast<unsigned>(k), cell.model.joints[k].lower);
    bounds.setHigh(static_cast<unsigned>(k), cell.model.joints[k].upper);
  }
  space->setBounds(bounds);
  std::uint64_t sampler_seed = seed;
  space->setStateSamplerAllocator([&sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sampler_seed++);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&world, &checker, n](const ob::State* s) {
    const auto* st = s->as<ob::RealVectorStateSpace::StateType>();
    const Eigen::Map<const VecX> q(st->values, n);
    return !world.in_collision(q) && (!checker.tilt || checker.tilt->ok(q));
  });
  si->setMotionValidator(std::make_shared<FineMotionValidator>(si, checker));
  si->setup();
  ob::ScopedState<> start(space), goal(space);
  for (int k = 0; k < n; ++k) {
    start[static_cast<unsigned>(k)] = from(k);
    goal[static_cast<unsigned>(k)] = to(k);
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  planner->setProblemDefinition(pdef);
  planner->setup();
  // The budget is a count of the planner's termination checks (one or more per iteration, the
  // same for a seed on any machine); the wall-time cap is only a safety net.
  long checks = 0;
  const auto t0 = std::chrono::steady_clock::now();
  bool capped = false;
  const ob::PlannerTerminationCondition ptc([&] {
    if (++checks > iterations) return true;
    if ((checks & 63) == 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_cap) {
      capped = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    why = capped ? "no path within the wall-time cap of " + std::to_string(time_cap) + " s"
                 : "no path within " + std::to_string(iterations) + " planner iterations";
    return PlanOutcome::Timeout;
  }
  const auto* gp = pdef->getSolutionPath()->as<og::PathGeometric>();
  path.clear();
  for (unsigned i = 0; i < static_cast<unsigned>(gp->getStateCount()); ++i) {
    const auto* st = gp->getState(i)->as<ob::RealVectorStateSpace::StateType>();
    path.emplace_back(Eigen::Map<const VecX>(st->values, n));
  }
  path.front() = from;
  path.back() = to;
  std::mt19937_64 gen(seed ^ 0x9E3779B97F4A7C15ULL);
  shortcut(path, checker, options.shortcut_attempts, gen);
  return PlanOutcome::Found;
}

bool ik_world(const RobotCell& cell, const Pose& X_world_tip, const VecX& seed, VecX& q) {
  robot::ArmIkOptions o;
  o.limit_margin = kIkLimitMargin;
  return cell.ik.solve(cell.cell.X_world_base.inverse() * X_world_tip, seed, q, o);
}

// A straight tool move from X_from (at q_from) to the same orientation at p_to, IK every
// `cartesian_step`, each configuration collision-checked. path starts with q_from.
bool cartesian_line(const RobotCell& cell, CollisionWorld& world, const Pose& X_from, const Vec3& p_to,
                    const VecX& q_from, const MotionOptions& options, std::vector<VecX>& path, std::string& why) {
  return straight_tool_move(cell, world, X_from, p_to, 0.0, q_from,
                            StraightMoveOptions{options.cartesian_step, options.transfer_yaw_step, options.max_joint_jump},
                            path, why);
}

BoxObstacle placed_box(const RobotCell& cell, const Order& order, const Plan& plan, int i) {
  BoxObstacle b;
  b.name = "placed item '" + order.items[i].id + "'";
  b.X_world_box = cell.cell.X_world_container * Eigen::Translation3d(plan.placements[i].position);
  b.size = plan.placed_size(order, i);
  return b;
}

// The symmetry turns of an item's footprint: π always, π/2 too when it is square.
std::vector<double> symmetry_turns(const Vec3& size) {
  if (std::abs(size.x() - size.y()) < 1e-6) return {0.0, kPi / 2, kPi, -kPi / 2};
  return {0.0, kPi};
}

// The map's θ step nearest the tool yaw `yaw`.
int reach_step(const ReachabilityMap& map, double yaw) {
  const int n = map.grid().theta_steps;
  double t = std::fmod(yaw, 2 * kPi);
  if (t < 0) t += 2 * kPi;
  return static_cast<int>(std::lround(t / (2 * kPi / n))) % n;
}

// A grasp face of an item: its outward normal in the item's (placed, axis-aligned) frame.
struct GraspFace {
  std::string name;  // "top", "+x", "-x", "+y", "-y" (container axes at the place)
  Vec3 normal;
  double room = 0;   // free length in front of it, to the container's wall [m]
  bool access = false;  // side grasp with the pitched cup: the column beside it is free
  double static_load = 0;  // side grasp: the item's weight on the horizontal cup / the holding force
};

// The tool pose in the item's frame for a grasp on `face` with cup rotation θ about the cup
// axis: the cup on the face centre, cup axis (tool z) along the inward normal; at θ = 0 the
// tool's x axis is the item's x (top face) or points up (side faces).
Pose grasp_in_item(const GraspFace& face, const Vec3& size, double theta) {
  Pose X = Pose::Identity();
  const Vec3 z = -face.normal;
  const Vec3 x = face.normal.z() > 0.5 ? Vec3::UnitX() : Vec3::UnitZ();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  X.linear() = R * Eigen::AngleAxisd(theta, Vec3::UnitZ()).toRotationMatrix();
  X.translation() = 0.5 * face.normal.cwiseProduct(size);
  return X;
}

// A side grasp's retreat from X_place (at q_place): the released cup backs `backoff` off the
// face (outward normal n), then, with the pitched cup, straight up by `up` (the next item's
// cup turn happens up there). `back` starts with q_place.
bool side_retreat(const RobotCell& rc, CollisionWorld& wd, const Pose& X_place, const VecX& q_place, const Vec3& n,
                  double backoff, double up, bool pitched, const MotionOptions& options, std::vector<VecX>& back,
                  std::string& why) {
  const Vec3 p_off = X_place.translation() + backoff * n;
  if (!cartesian_line(rc, wd, X_place, p_off, q_place, options, back, why)) return false;
  if (!pitched) return true;
  Pose X_off = X_place;
  X_off.translation() = p_off;
  std::vector<VecX> upward;
  if (!cartesian_line(rc, wd, X_off, p_off + Vec3(0, 0, up), back.back(), options, upward, why)) {
    why = "up after backing off: " + why;
    return false;
  }
  back.insert(back.end(), upward.begin() + 1, upward.end());
  return true;
}

// The retreat backs the cup off by side_standoff; when that collides (a wall or a placed item
// just beyond the column the arrangement keeps free beside the face, arrange/grasp_access.hpp,
// 5.5 cm deep), by side_backoff only, enough for the lip to leave the face.
bool side_retreat_either(const RobotCell& rc, CollisionWorld& wd, const Pose& X_place, const VecX& q_place,
                         const Vec3& n, double up, bool pitched, const MotionOptions& options, std::vector<VecX>& back,
                         std::string& why) {
  if (side_retreat(rc, wd, X_place, q_place, n, options.side_standoff, up, pitched, options, back, why)) return true;
  if (!(options.side_backoff < options.side_standoff)) return false;
  std::string why_short;
  if (side_retreat(rc, wd, X_place, q_place, n, options.side_backoff, up, pitched, options, back, why_short)) return true;
  why += "; backing off " + format_ratio(1000 * options.side_backoff) + " mm only: " + why_short;
  return false;
}

int failure_rank(MotionStatus s) {
  switch (s) {
    case MotionStatus::NoIk: return 1;
    case MotionStatus::CollisionInDescent: return 2;
    case MotionStatus::PlanningTimeout: return 3;
    case MotionStatus::Overloaded: return 2;
    default: return 0;
  }
}

}  // namespace

std::string_view to_string(MotionStatus s) {
  switch (s) {
    case MotionStatus::Success: return "success";
    case MotionStatus::NotPacked: return "not-packed";
    case MotionStatus::Unreachable: return "unreachable";
    case MotionStatus::NoIk: return "no-ik";
    case MotionStatus::CollisionInDescent: return "collision-in-descent";
    case MotionStatus::PlanningTimeout: return "planning-timeout";
    case MotionStatus::Overloaded: return "overloaded";
  }
  return "?";
}

void MotionOptions::validate() const {
  collision.validate();
  auto positive = [](double v, const char* field) {
    if (!(v > 0)) throw Error(std::string("motion.") + field + ": must be > 0, got " + std::to_string(v));
  };
  if (!(release_gap >= 0)) throw Error("motion.release_gap: must be >= 0, got " + std::to_string(release_gap));
  if (!(clearance >= 0)) throw Error("motion.clearance: must be >= 0, got " + std::to_string(clearance));
  positive(lift_height, "lift_height");
  positive(side_standoff, "side_standoff");
  if (!(side_backoff > 0 && side_backoff <= side_standoff)) {
    throw Error("motion.side_backoff: must be in (0, side_standoff], got " + std::to_string(side_backoff));
  }
  positive(planning_time, "planning_time");
  positive(item_time_limit, "item_time_limit");
  positive(motion_resolution, "motion_resolution");
  positive(cartesian_step, "cartesian_step");
  positive(max_joint_jump, "max_joint_jump");
  if (!(descent_tool_margin >= 0 && descent_tool_margin <= collision.tool_margin)) {
    throw Error("motion.descent_tool_margin: must be in [0, collision.tool_margin = " +
                std::to_string(collision.tool_margin) + "], got " + std::to_string(descent_tool_margin));
  }
  positive(acceleration_ratio, "acceleration_ratio");
  positive(sample_dt, "sample_dt");
  if (theta_steps < 1 || theta_steps > 360) {
    throw Error("motion.theta_steps: must be in [1, 360], got " + std::to_string(theta_steps));
  }
  if (shortcut_attempts < 0) throw Error("motion.shortcut_attempts: must be >= 0");
  positive(max_tilt, "max_tilt");
  positive(tilt_planning_time, "tilt_planning_time");
  if (rrt_iterations < 1) throw Error("motion.rrt_iterations: must be >= 1, got " + std::to_string(rrt_iterations));
  if (tilt_rrt_iterations < 1) {
    throw Error("motion.tilt_rrt_iterations: must be >= 1, got " + std::to_string(tilt_rrt_iterations));
  }
  if (item_collision_checks < 1) {
    throw Error("motion.item_collision_checks: must be >= 1, got " + std::to_string(item_collision_checks));
  }
  if (upright_attempts < 1) throw Error("motion.upright_attempts: must be >= 1, got " + std::to_string(upright_attempts));
  positive(transfer_yaw_step, "transfer_yaw_step");
  if (!(max_time_scale >= 1)) throw Error("motion.max_time_scale: must be >= 1, got " + std::to_string(max_time_scale));
  if (!(suction.cup_diameter >= 0)) {
    throw Error("motion.suction.cup_diameter: must be >= 0 (0: the tool's cup), got " + std::to_string(suction.cup_diameter));
  }
  try {
    SuctionModel s = suction;
    if (!(s.cup_diameter > 0)) s.cup_diameter = 0.040;
    s.validate();
  } catch (const Error& e) {
    throw Error(std::string("motion.") + e.what());
  }
  if (!(velocity_scale > 0 && velocity_scale <= 1)) {
    throw Error("motion.velocity_scale: must be in (0, 1], got " + std::to_string(velocity_scale));
  }
}

MotionResult plan_motions(const RobotCell& cell, const Order& order, const Plan& plan, const MotionOptions& options,
                          const ReachabilityMap* reach, const MotionProgress& progress) {
  options.validate();
  if (plan.placements.size() != order.items.size()) {
    throw Error("plan: has " + std::to_string(plan.placements.size()) + " placements for " +
                std::to_string(order.items.size()) + " items");
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto t_start = std::chrono::steady_clock::now();
  MotionResult result;
  CollisionWorld world(cell, options.collision);
  world.add_container(order.container.size, order.container.wall_thickness);
  {
    std::string why;
    if (world.in_collision(cell.cell.home, &why)) throw Error("cell: robot.home: in collision: " + why);
  }
  // The top grasps' descent inside the box with the smaller tool margin (only when the full
  // margin collides there; MotionOptions::descent_tool_margin).
  std::unique_ptr<CollisionWorld> fine_world;
  if (options.descent_tool_margin < options.collision.tool_margin) {
    CollisionOptions fine = options.collision;
    fine.tool_margin = options.descent_tool_margin;
    fine_world = std::make_unique<CollisionWorld>(cell, fine);
    fine_world->add_container(order.container.size, order.container.wall_thickness);
  }
  const VecX v_max = cell.model.velocity_limits() * options.velocity_scale;
  const VecX a_max = cell.model.velocity_limits() * options.acceleration_ratio;
  SuctionModel suction = options.suction;
  if (!(suction.cup_diameter > 0)) suction.cup_diameter = tool_cup_diameter(cell.model);
  const double yaw_container = yaw_of(cell.cell.X_world_container);
  const double yaw_pick = yaw_of(cell.cell.X_world_pick);
  const double rim_z = (cell.cell.X_world_container * Vec3(0, 0, order.container.size.z())).z();
  double placed_top = -1e9;
  VecX q_current = cell.cell.home;
  // The side-grasp tool (the cup pitched sideways), its collision world, and the worlds at
  // intermediate pitches that check the cup's turn at the start of a motion: only when the
  // order has an item not graspable from above.
  std::optional<RobotCell> side_cell;
  std::unique_ptr<CollisionWorld> side_world;
  std::vector<std::unique_ptr<RobotCell>> turn_cells;  // the worlds keep references to their cells
  std::vector<std::unique_ptr<CollisionWorld>> turn_worlds;
  const VecX q_side = side_grasp_tool_joints(cell);
  if (q_side.size() > 0 && std::any_of(order.items.begin(), order.items.end(),
                                       [](const Item& it) { return !it.graspable_from_top; })) {
    side_cell = with_tool_joints(cell, q_side);
    side_world = std::make_unique<CollisionWorld>(*side_cell, options.collision);
    side_world->add_container(order.container.size, order.container.wall_thickness);
    for (const double f : {1.0 / 3.0, 2.0 / 3.0}) {
      turn_cells.push_back(std::make_unique<RobotCell>(with_tool_joints(cell, cell.q_tool + f * (q_side - cell.q_tool))));
      turn_worlds.push_back(std::make_unique<CollisionWorld>(*turn_cells.back(), options.collision));
      turn_worlds.back()->add_container(order.container.size, order.container.wall_thickness);
    }
  }
  VecX q_tool_current = cell.q_tool;
  std::vector<Aabb> placed_boxes;  // container frame, for the side-grasp access
  const auto add_placed = [&](const BoxObstacle& b) {
    world.add_box(b);
    if (fine_world) fine_world->add_box(b);
    if (side_world) side_world->add_box(b);
    for (auto& w : turn_worlds) w->add_box(b);
  };

  // Work done so far: every world's collision queries (the item budget's unit).
  const auto collision_checks = [&] {
    long n = world.queries() + (side_world ? side_world->queries() : 0) + (fine_world ? fine_world->queries() : 0);
    for (const auto& w : turn_worlds) n += w->queries();
    return n;
  };

  // Items in the plan's sequence, then any item the sequence misses (packed ones first).
  std::vector<int> sequence = plan.sequence;
  for (const bool packed : {true, false}) {
    for (int i = 0; i < static_cast<int>(order.items.size()); ++i) {
      if (plan.placements[i].packed == packed && std::find(sequence.begin(), sequence.end(), i) == sequence.end()) {
        sequence.push_back(i);
      }
    }
  }
  for (const int i : sequence) {
    if (i < 0 || i >= static_cast<int>(order.items.size())) {
      throw Error("plan: sequence: item index " + std::to_string(i) + " out of range");
    }
    const auto t_item = std::chrono::steady_clock::now();
    const long checks_item = collision_checks();
    ItemMotion m;
    m.item = i;
    m.item_id = order.items[i].id;
    if (!plan.placements[i].packed) {
      m.status = MotionStatus::NotPacked;
      m.message = "the plan leaves it out";
      result.items.push_back(m);
      if (progress) progress(m);
      continue;
    }
    ++result.attempted;
    const Vec3 size = plan.placed_size(order, i);
    const double h = size.z();
    const bool from_top = order.items[i].graspable_from_top;
    // Side grasps with the cup pitched sideways (tube vertical) when the tool can; else the
    // rigid tool turned horizontal.
    const bool pitched = !from_top && side_cell.has_value();
    const RobotCell& rc = pitched ? *side_cell : cell;
    CollisionWorld& wd = pitched ? *side_world : world;
    const Vec3 p_target = cell.cell.X_world_container * plan.placements[i].position;
    // The item's frame at the place (container axes, centre on the target plus the release gap)
    // and at the pick (pick-station axes, bottom-face centre on the station).
    const Pose X_world_item_place = cell.cell.X_world_container *
                                    Eigen::Translation3d(plan.placements[i].position + Vec3(0, 0, options.release_gap));
    const Pose X_world_item_pick = cell.cell.X_world_pick * Eigen::Translation3d(Vec3(0, 0, h / 2));
    // Pre-place: the item's bottom `clearance` above the rim and every placed item.
    const double raise = std::max(0.0, std::max(rim_z, placed_top) + options.clearance -
                                           (p_target.z() - h / 2 + options.release_gap));
    const Vec3 p_place = p_target + Vec3(0, 0, h / 2 + options.release_gap);  // the top grasp's tool point
    const Vec3 p_preplace = p_place + Vec3(0, 0, raise);

    // Reachability (top grasps; the map is of top-down poses): the map rejects quickly; an exact
    // IK check over every rotation confirms (the map samples cell centres, so it may miss a
    // reachable point near its border).
    std::uint32_t place_bits = ~0U;
    if (from_top && reach && reach->covers(p_place) && reach->covers(p_preplace)) {
      place_bits = reach->query(p_place) & reach->query(p_preplace);
      if (place_bits == 0) {
        bool any = false;
        VecX q_probe(7);
        for (int k = 0; k < options.theta_steps && !any; ++k) {
          const double yaw = yaw_container + 2 * kPi * k / options.theta_steps;
          any = ik_world(cell, top_down(p_place, yaw), cell.cell.home, q_probe) &&
                ik_world(cell, top_down(p_preplace, yaw), cell.cell.home, q_probe);
        }
        if (!any) {
          m.status = MotionStatus::Unreachable;
          m.message = "the reachability map and IK reject the place and pre-place poses for every cup rotation";
          m.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_item).count();
          result.items.push_back(m);
          if (progress) progress(m);
          continue;
        }
      }
    }

    // Candidate rotations, those the map calls reachable first.
    std::vector<double> thetas;
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = 0; k < options.theta_steps; ++k) {
        const double theta = 2 * kPi * k / options.theta_steps;
        const bool ok = place_bits == ~0U || ((place_bits >> (reach ? reach_step(*reach, yaw_container + theta) : 0)) & 1U);
        if (ok == (pass == 0)) thetas.push_back(theta);
      }
    }
    // Grasp faces: the top, or, for an item not graspable from above, its vertical faces, the
    // one with the most room in front of it (to the container's wall) first.
    std::vector<GraspFace> faces;
    if (from_top) {
      faces.push_back(GraspFace{"top", Vec3::UnitZ(), 0.0});
    } else {
      const Aabb b = plan.box(order, i);
      const Vec3& s = order.container.size;
      faces = {GraspFace{"+x", Vec3::UnitX(), s.x() - b.max.x()}, GraspFace{"-x", -Vec3::UnitX(), b.min.x()},
               GraspFace{"+y", Vec3::UnitY(), s.y() - b.max.y()}, GraspFace{"-y", -Vec3::UnitY(), b.min.y()}};
      if (pitched) {
        // The pitched cup lowers the item with the tube beside the face: faces whose column
        // is free of the walls and the placed items first (arrange/grasp_access.hpp).
        for (const int f : arrange::free_side_faces(b, s, placed_boxes)) faces[static_cast<std::size_t>(f)].access = true;
      }
      // The cup holds the item on a face only if its weight alone, the cup axis horizontal
      // and the centre of mass half the item's depth behind the face, is within the share
      // suction.max_load of the cup's holding force (the capacity without the safety factor,
      // as the executor judges it, less the margin for the dynamics the model leaves out):
      // faces it holds first (docs/motion.md "Side grasps", "Suction load margin").
      for (GraspFace& f : faces) f.static_load = side_grasp_static_load(suction, order.items[i].mass, size, f.normal);
      std::stable_sort(faces.begin(), faces.end(), [&](const GraspFace& a, const GraspFace& c) {
        const bool ha = a.static_load <= suction.max_load, hc = c.static_load <= suction.max_load;
        if (ha != hc) return ha;
        return a.access != c.access ? a.access : a.room > c.room;
      });
    }
    // The tool's joints for this item; the cup turns at the start of the motion, with the arm
    // at rest at q_current and no item held: checked there at intermediate pitches.
    const VecX& q_tool = rc.q_tool;
    const bool tool_turns = (q_tool - q_tool_current).cwiseAbs().maxCoeff() > 1e-12;
    if (tool_turns && side_world) {
      std::string why;
      bool blocked = world.in_collision(q_current, &why) || side_world->in_collision(q_current, &why);
      for (auto& w : turn_worlds) blocked = blocked || w->in_collision(q_current, &why);
      if (blocked) {
        m.status = MotionStatus::CollisionInDescent;
        m.message = std::string(pitched ? "not graspable from above: the cup cannot turn sideways"
                                        : "the cup cannot turn back along the tube") +
                    " at the start configuration: " + why;
        m.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_item).count();
        result.items.push_back(m);
        if (progress) progress(m);
        continue;
      }
    }
    MotionStatus worst = MotionStatus::NoIk;
    m.message = "no IK at the pre-place pose for any cup rotation";
    // Top grasps: the deepest reason of each cup rotation tried (ties: the latest), for the
    // message when none works.
    struct RotationReason {
      int degrees = 0;
      int rank = 0;
      std::string message;
    };
    std::vector<RotationReason> rotation_reasons;
    int rotation = -1;  // the rotation being tried [°]; -1: none
    auto fail = [&](MotionStatus s, const std::string& msg) {
      if (failure_rank(s) >= failure_rank(worst)) {
        worst = s;
        m.message = msg;
      }
      if (!from_top || rotation < 0) return;
      auto r = std::find_if(rotation_reasons.begin(), rotation_reasons.end(),
                            [&](const RotationReason& x) { return x.degrees == rotation; });
      if (r == rotation_reasons.end()) {
        rotation_reasons.push_back(RotationReason{rotation, failure_rank(s), msg});
      } else if (failure_rank(s) >= r->rank) {
        r->rank = failure_rank(s);
        r->message = msg;
      }
    };
    std::string face_reasons;  // side grasps: why each face failed
    std::mt19937_64 item_gen(options.seed * 1000003ULL + static_cast<std::uint64_t>(i));
    bool done = false, out_of_time = false;
    for (const GraspFace& face : faces) {
      if (done || out_of_time) break;
      if (!from_top) {
        worst = MotionStatus::NoIk;
        m.message = "no IK at the pre-place pose for any cup rotation";
      }
      const Vec3 n_place = rc.cell.X_world_container.linear() * face.normal;  // outward, world
      // A side face the cup cannot use gets no attempt (its reason is noted below, as a failed
      // face's).
      bool usable = true;
      if (!from_top) {
        // The cup seals only on a face at least as large as its lip (and clears the floor
        // below the face centre only then).
        const double width = std::abs(face.normal.x()) > 0.5 ? size.y() : size.x();
        if (std::min(width, size.z()) < suction.cup_diameter) {
          m.message = "the face is " + std::to_string(static_cast<int>(std::lround(1000 * width))) + " x " +
                      std::to_string(static_cast<int>(std::lround(1000 * size.z()))) + " mm, smaller than the " +
                      std::to_string(static_cast<int>(std::lround(1000 * suction.cup_diameter))) + " mm cup";
          usable = false;
        } else if (face.static_load > suction.max_load) {
          fail(MotionStatus::Overloaded, "face " + face.name + ": the cup cannot hold the item on it: its weight alone loads the cup " +
                                             format_ratio(face.static_load) + " × its holding force (the cup axis horizontal), over the " +
                                             format_ratio(suction.max_load) + " × a held motion may (suction.max_load)");
          usable = false;
        }
      }
      // With the upright transfer: first every rotation and turn with an upright transfer only,
      // then (none found) again with the fallback planners.
      std::vector<std::pair<int, double>> attempts;
      for (int pass = 0; usable && pass < (options.upright_transfer ? 2 : 1); ++pass) {
        // The pitched cup keeps the tube vertical only at θ = π/2 (the tip's y axis down).
        for (const double theta : pitched ? std::vector<double>{kPi / 2} : thetas) attempts.emplace_back(pass, theta);
      }
      int upright_failures = 0;
      for (const auto& [pass, theta] : attempts) {
        if (done) break;
        const bool upright_pass = options.upright_transfer && pass == 0;
        if (upright_pass && upright_failures >= options.upright_attempts) continue;
        const bool over_budget = collision_checks() - checks_item > options.item_collision_checks;
        if (over_budget ||
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t_item).count() > options.item_time_limit) {
          rotation = -1;
          fail(MotionStatus::PlanningTimeout,
               (over_budget ? "item budget (" + std::to_string(options.item_collision_checks) + " collision checks)"
                            : "item wall-time cap (" + std::to_string(options.item_time_limit) + " s)") +
                   " spent after " + std::to_string(m.theta_tried) + " cup rotations; last: " + m.message);
          out_of_time = true;
          break;
        }
        if (pass == 0) ++m.theta_tried;
        rotation = static_cast<int>(std::lround(theta * 180 / kPi));
        const std::string tag = (from_top ? "" : "face " + face.name + ", ") + "θz " +
                                std::to_string(static_cast<int>(std::lround(theta * 180 / kPi))) + "°";
        const Pose X_item_tip = grasp_in_item(face, size, theta);
        const Pose X_place = X_world_item_place * X_item_tip;
        Pose X_preplace = X_place;
        X_preplace.translation() += Vec3(0, 0, raise);
        VecX q_preplace(7);
        if (!ik_world(rc, X_preplace, rc.cell.home, q_preplace)) {
          fail(MotionStatus::NoIk, tag + ": no IK at the pre-place pose " + format_q(X_preplace.translation()));
          continue;
        }
        // The straight descent from pre-place (at q_from) to the place holding `held` (left held
        // in wd): with the full tool margin; when that collides, a top grasp again with the
        // smaller descent margin for the part with the cup lip less than `clearance` above the
        // rim (inside the box, where the walls and the placed items are known; the cup grown by
        // the full margin is wider than a 42-50 mm top face next to a wall or a taller neighbour).
        const auto plan_descent = [&](const VecX& q_from, const HeldItem& held, std::vector<VecX>& path,
                                      std::string& why) {
          wd.set_held_item(held);
          if (cartesian_line(rc, wd, X_preplace, X_place.translation(), q_from, options, path, why)) return true;
          const double z_fine = rim_z + options.clearance;
          if (!from_top || !fine_world || why.find("collision") == std::string::npos ||
              X_place.translation().z() >= z_fine || X_preplace.translation().z() <= z_fine) {
            return false;
          }
          Pose X_fine = X_preplace;
          X_fine.translation().z() = z_fine;
          std::vector<VecX> upper, lower;
          std::string why_fine;
          bool ok = cartesian_line(rc, wd, X_preplace, X_fine.translation(), q_from, options, upper, why_fine);
          if (ok) {
            fine_world->set_held_item(held);
            ok = cartesian_line(rc, *fine_world, X_fine, X_place.translation(), upper.back(), options, lower, why_fine);
            fine_world->set_held_item(std::nullopt);
          }
          if (!ok) {
            why += "; with the " + format_ratio(1000 * options.descent_tool_margin) +
                   " mm tool margin in the box: " + why_fine;
            return false;
          }
          path = std::move(upper);
          path.insert(path.end(), lower.begin() + 1, lower.end());
          return true;
        };
        std::vector<VecX> descent;
        int descent_state = 0;  // 0: not planned yet, 1: planned, -1: impossible
        for (const double turn : symmetry_turns(size)) {
          // At the pick the item may stand turned by a symmetry turn: the same grasp on the
          // turned item.
          const Pose X_world_item_pick_turned = X_world_item_pick * Eigen::AngleAxisd(turn, Vec3::UnitZ());
          const Pose X_pick = X_world_item_pick_turned * X_item_tip;
          const Vec3 n_pick = X_world_item_pick_turned.linear() * face.normal;
          // Top grasp: pre-pick above the pick, the straight move down; side grasp: pre-pick
          // in front of the face, the straight move to it, then a straight lift.
          Pose X_prepick = X_pick;
          X_prepick.translation() += (from_top ? options.lift_height : options.side_standoff) * n_pick;
          HeldItem held;
          held.X_tip_item = X_pick.inverse() * X_world_item_pick;
          held.size = size;
          held.name = order.items[i].id;
          std::string why;
          // Pick IK first (cheap): IK at the pre-pick.
          VecX q_prepick(7);
          if (!ik_world(rc, X_prepick, q_preplace, q_prepick)) {
            fail(MotionStatus::NoIk, tag + ": no IK at the pre-pick pose");
            continue;
          }
          // Descent to the place with the item, once per rotation (independent of the turn; a
          // top grasp's retreat, without the item, is that path reversed).
          wd.set_held_item(held);
          if (descent_state == 0) {
            descent_state = -1;
            if (wd.in_collision(q_preplace, &why)) {
              fail(MotionStatus::CollisionInDescent, tag + ": pre-place pose in collision: " + why);
            } else if (!plan_descent(q_preplace, held, descent, why)) {
              fail(MotionStatus::CollisionInDescent, tag + ": descent to the place: " + why);
            } else {
              descent_state = 1;
            }
          }
          if (descent_state < 0) {
            wd.set_held_item(std::nullopt);
            break;
          }
          // Pick: the straight move to the pick (checked with the item: it covers the way
          // without it too), the lift back (top) or up (side).
          std::vector<VecX> pick_down, lift;
          if (wd.in_collision(q_prepick, &why) ||
              !cartesian_line(rc, wd, X_prepick, X_pick.translation(), q_prepick, options, pick_down, why)) {
            wd.set_held_item(std::nullopt);
            fail(MotionStatus::CollisionInDescent, tag + ": straight move at the pick: " + why);
            continue;
          }
          if (from_top) {
            lift.assign(pick_down.rbegin(), pick_down.rend());
          } else if (!cartesian_line(rc, wd, X_pick, X_pick.translation() + Vec3(0, 0, options.lift_height),
                                     pick_down.back(), options, lift, why)) {
            wd.set_held_item(std::nullopt);
            fail(MotionStatus::CollisionInDescent, tag + ": lift at the pick: " + why);
            continue;
          }
          // The retreat after the release, without the item: a top grasp's is its descent
          // reversed; a side grasp's backs the cup off the face.
          const auto plan_retreat = [&](const std::vector<VecX>& down, std::vector<VecX>& back) {
            wd.set_held_item(std::nullopt);
            if (from_top) {
              back.assign(down.rbegin(), down.rend());
              return true;
            }
            // The pitched cup then goes straight up beside the item, clear of the rim and the
            // placed items (the next item's cup turn happens up there).
            return side_retreat_either(rc, wd, X_place, down.back(), n_place, std::max(raise, options.lift_height), pitched,
                                       options, back, why);
          };
          std::vector<VecX> retreat;
          if (!plan_retreat(descent, retreat)) {
            fail(MotionStatus::CollisionInDescent, tag + ": retreat from the face: " + why);
            continue;
          }
          // Transfer with the item (grown by its margin: it moves through free space).
          wd.set_held_item(held, true);
          MotionChecker checker{&wd, wd.travel_bound(size.norm() + 0.1), options.motion_resolution, 0.05};
          std::vector<VecX> transfer;
          const std::uint64_t s1 = item_gen();
          // Upright first, then tilt-constrained, then unconstrained (transfer.hpp).
          const HeldPayload payload{held.X_tip_item, order.items[i].mass};
          std::vector<std::size_t> transfer_stops;
          PlanOutcome o1 = PlanOutcome::Timeout;
          if (upright_pass) {
            TransferOptions to;
            to.move = {options.cartesian_step, options.transfer_yaw_step, options.max_joint_jump};
            to.clearance = options.clearance;
            to.allow_other_end = true;
            bool upright = upright_transfer(rc, wd, lift.back(), q_preplace, held, to, transfer, transfer_stops, why);
            if (upright && (transfer.back() - q_preplace).cwiseAbs().maxCoeff() > 0) {
              // The way ends in another configuration at the pre-place pose: the descent (and
              // the retreat) from there instead.
              std::vector<VecX> other_descent, other_retreat;
              upright = plan_descent(transfer.back(), held, other_descent, why);
              if (!upright) why = "the way ends in another pre-place configuration, whose descent fails: " + why;
              wd.set_held_item(std::nullopt);
              if (upright) upright = plan_retreat(other_descent, other_retreat);
              wd.set_held_item(held, true);
              if (upright) {
                q_preplace = transfer.back();
                descent = std::move(other_descent);
                retreat = std::move(other_retreat);
              }
            }
            if (!upright) {
              m.upright_failure = why;
              ++upright_failures;
              wd.set_held_item(std::nullopt);
              continue;
            }
            o1 = PlanOutcome::Found;
            m.transfer_method = "upright";
            m.upright_failure.clear();
          } else if (options.upright_transfer) {
            const TiltLimit tilt(rc, payload, options.max_tilt);
            MotionChecker tilted = checker;
            tilted.tilt = &tilt;
            o1 = plan_rrt(rc, wd, tilted, lift.back(), q_preplace, options, s1, transfer, why,
                          options.tilt_rrt_iterations, options.tilt_planning_time);
            m.transfer_method = "tilt-constrained";
          }
          if (o1 != PlanOutcome::Found) {
            transfer_stops.clear();
            o1 = plan_rrt(rc, wd, checker, lift.back(), q_preplace, options, s1, transfer, why);
            m.transfer_method = "unconstrained";
          }
          wd.set_held_item(std::nullopt);
          if (o1 != PlanOutcome::Found) {
            // A key pose in collision with the item grown by its free-space margin is a collision,
            // not a planner timeout.
            if (o1 == PlanOutcome::Timeout) {
              fail(MotionStatus::PlanningTimeout, tag + ": transfer: " + why);
            } else {
              fail(MotionStatus::CollisionInDescent,
                   tag + ": transfer: " + (o1 == PlanOutcome::StartInCollision ? "lifted" : "pre-place") +
                       " pose in collision with the held item's free-space margin: " + why);
            }
            continue;
          }
          // Approach without the item, around the item waiting at the pick station (an obstacle
          // here: a way to a side face that crossed it knocked it off the station before the
          // grasp, docs/execute.md "Not picked").
          MotionChecker free_checker{&wd, wd.travel_bound(0.1), options.motion_resolution, 0.05};
          std::vector<VecX> approach;
          const std::uint64_t s2 = item_gen();
          const int boxes_before = wd.box_count();
          wd.add_box(BoxObstacle{"the item at the pick station", X_world_item_pick_turned, size});
          const PlanOutcome o2 = plan_rrt(rc, wd, free_checker, q_current, q_prepick, options, s2, approach, why);
          wd.truncate_boxes(boxes_before);
          if (o2 != PlanOutcome::Found) {
            fail(o2 == PlanOutcome::Timeout ? MotionStatus::PlanningTimeout : MotionStatus::CollisionInDescent,
                 tag + ": approach: " + why);
            continue;
          }
          // Assemble; a success once the cup holds the item on every held segment (below).
          m.grasp_face = face.name;
          m.theta_z = theta;
          m.theta_z_pick = std::remainder(theta + turn + yaw_pick - yaw_container, 2 * kPi);
          m.X_world_tip_pick = X_pick;
          m.X_world_tip_preplace = X_preplace;
          m.X_world_tip_place = X_place;
          m.tool_q = q_tool;
          m.tool_turn_time = 0.0;
          if (tool_turns) {
            for (int k = 0; k < q_tool.size(); ++k) {
              const double v = cell.tool.joints[k].velocity > 0 ? cell.tool.joints[k].velocity : 1.0;
              m.tool_turn_time = std::max(m.tool_turn_time, 1.875 * std::abs(q_tool(k) - q_tool_current(k)) / v);
            }
          }
          auto segment = [](const char* name, bool with_item, bool planned, std::vector<VecX> path) {
            Segment sg;
            sg.name = name;
            sg.with_item = with_item;
            sg.planned = planned;
            sg.path = std::move(path);
            return sg;
          };
          m.segments = {segment("approach", false, true, approach),   segment("pick-descent", false, false, pick_down),
                        segment("lift", true, false, lift),            segment("transfer", true, m.transfer_method != "upright", transfer),
                        segment("descent", true, false, descent),      segment("retreat", false, false, retreat)};
          m.waypoints = {{"start", q_current},       {"pre-pick", q_prepick},   {"pick", pick_down.back()},
                         {"pre-place", q_preplace},  {"place", descent.back()}, {"retreat", retreat.back()}};
          m.segments[3].stops = transfer_stops;
          m.trajectory.clear();
          double t = 0;
          if (m.tool_turn_time > 0) {  // the arm rests while the cup turns
            m.trajectory.push_back(TrajectoryPoint{0.0, q_current, VecX::Zero(q_current.size())});
            t = m.tool_turn_time;
          }
          for (Segment& seg : m.segments) {
            if (!seg.with_item) {
              t += time_parameterize(seg.path, v_max, a_max, seg.planned, t, options.sample_dt, m.trajectory);
              continue;
            }
            const HeldTiming ht = time_parameterize_held(rc.model, rc.cell.X_world_base, seg.path, seg.stops, v_max,
                                                         a_max, seg.planned, t, options.sample_dt, suction, payload,
                                                         options.payload_timing ? options.max_time_scale : 1.0, m.trajectory);
            t += ht.duration;
            seg.time_scale = ht.time_scale;
            seg.peak_item_acceleration = ht.peak_acceleration;
            seg.peak_suction_load = ht.peak_load_ratio;
            seg.max_tilt = max_item_tilt(rc.model, rc.cell.X_world_base, seg.path, payload);
          }
          // A motion the cup cannot hold even at the slowest time scale with the margin for
          // the dynamics the model leaves out (its load over suction.max_load × the holding
          // force itself, not only over the capacity with the safety factor) could drop the
          // item: not emitted; the next rotation or face is tried.
          std::string overloaded;
          for (const Segment& seg : m.segments)
            if (seg.with_item && seg.peak_suction_load > suction.load_limit()) {
              overloaded = seg.name + " loads the cup " + format_ratio(seg.peak_suction_load / suction.safety_factor) +
                           " × its holding force at " + format_ratio(seg.time_scale) + " × the time, over the " +
                           format_ratio(suction.max_load) + " × it may (suction.max_load)";
              break;
            }
          if (!overloaded.empty()) {
            m.segments.clear();
            m.waypoints.clear();
            m.trajectory.clear();
            fail(MotionStatus::Overloaded, tag + ": the cup would not hold the item: the " + overloaded);
            continue;
          }
          m.status = MotionStatus::Success;
          m.message.clear();
          done = true;
          break;
        }
      }
      if (!from_top && !done) {
        face_reasons += (face_reasons.empty() ? "" : "; ") + face.name + ": " + m.message;
      }
    }
    if (!from_top && !done) {
      m.message = "not graspable from above and no free side face (" + face_reasons + ")";
    }
    if (from_top && !done && rotation_reasons.size() > 1) {
      // Every rotation's reason, the rotations with the same reason (the text after their
      // "θz N°: ") together, the deepest first: "θz 0°, 45°: ...; θz 90°: ...".
      struct Group {
        int rank = 0;
        std::string degrees, reason;
      };
      std::vector<Group> groups;
      std::sort(rotation_reasons.begin(), rotation_reasons.end(),
                [](const RotationReason& a, const RotationReason& b) { return a.degrees < b.degrees; });
      for (const RotationReason& r : rotation_reasons) {
        const std::size_t tag_end = r.message.find("°: ");
        const std::string reason = tag_end == std::string::npos ? r.message : r.message.substr(tag_end + 4);
        auto g = std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return x.reason == reason; });
        if (g == groups.end()) {
          groups.push_back(Group{r.rank, std::to_string(r.degrees) + "°", reason});
        } else {
          g->rank = std::max(g->rank, r.rank);
          g->degrees += ", " + std::to_string(r.degrees) + "°";
        }
      }
      std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.rank > b.rank; });
      m.message = out_of_time ? "item budget spent after " + std::to_string(m.theta_tried) + " cup rotations: "
                  : groups.size() == 1 ? "every cup rotation tried, " : "";
      for (std::size_t k = 0; k < groups.size(); ++k) {
        m.message += (k == 0 ? "" : "; ") + ("θz " + groups[k].degrees) + ": " + groups[k].reason;
      }
    }
    if (done) {
      add_placed(placed_box(cell, order, plan, i));
      placed_boxes.push_back(plan.box(order, i));
      q_tool_current = m.tool_q;
      placed_top = std::max(placed_top, p_target.z() + h / 2);
      q_current = m.waypoints.back().q;
      ++result.succeeded;
    } else {
      m.status = worst;
    }
    m.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_item).count();
    result.items.push_back(std::move(m));
    if (progress) progress(result.items.back());
  }
  result.collision_checks = collision_checks();
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

std::string validate_item_motion(const RobotCell& cell, const Order& order, const Plan& plan, const ItemMotion& m,
                                 const std::vector<int>& placed_before, const MotionOptions& options) {
  if (m.status != MotionStatus::Success) return "";
  // The robot with the tool's joints where this motion holds them.
  const bool own_tool = m.tool_q.size() > 0 && (m.tool_q.size() != cell.q_tool.size() ||
                                                (m.tool_q - cell.q_tool).cwiseAbs().maxCoeff() > 0);
  std::optional<RobotCell> turned;
  if (own_tool) {
    try {
      turned = with_tool_joints(cell, m.tool_q);
    } catch (const Error& e) {
      return "item '" + m.item_id + "': " + e.what();
    }
  }
  const RobotCell& rc = own_tool ? *turned : cell;
  std::ostringstream err;
  const std::string who = "item '" + m.item_id + "': ";
  CollisionOptions exact = options.collision;
  exact.link_margin = 0;
  exact.tool_margin = 0;
  CollisionWorld world(rc, exact);
  world.add_container(order.container.size, order.container.wall_thickness);
  for (int j : placed_before) world.add_box(placed_box(rc, order, plan, j));
  const Vec3 size = plan.placed_size(order, m.item);
  robot::Data data = robot::make_data(rc.model);
  // The held item, from the pick configuration (not from the planner's bookkeeping): the cup
  // must sit on the centre of one of the item's faces at the pick, its axis along the inward
  // normal; the top face only if the item may be grasped from above.
  const VecX& q_pick = m.waypoints.at(2).q;
  const Pose X_world_tip_pick = rc.cell.X_world_base * robot::forward_kinematics(rc.model, data, q_pick);
  const Pose X_world_item_pick = rc.cell.X_world_pick * Eigen::Translation3d(Vec3(0, 0, size.z() / 2));
  {
    const Pose X_item_tip = X_world_item_pick.inverse() * X_world_tip_pick;
    bool on_face = false, on_top = false;
    for (const Vec3& n : {Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX()), Vec3(-Vec3::UnitX()), Vec3(Vec3::UnitY()),
                          Vec3(-Vec3::UnitY())}) {
      if ((X_item_tip.translation() - 0.5 * n.cwiseProduct(size)).norm() <= 1e-3 &&
          X_item_tip.linear().col(2).isApprox(-n, 1e-6)) {
        on_face = true;
        on_top = n.z() > 0.5;
      }
    }
    if (!on_face) return who + "the pick configuration does not put the cup on the centre of a face of the item";
    if (on_top && !order.items[m.item].graspable_from_top) {
      return who + "the pick configuration grasps from above an item not graspable from above";
    }
  }
  HeldItem held{X_world_tip_pick.inverse() * X_world_item_pick, size, m.item_id};
  // Where the place configuration puts the item.
  {
    const VecX& q_place = m.waypoints.at(4).q;
    const Pose X_item = rc.cell.X_world_base * robot::forward_kinematics(rc.model, data, q_place) * held.X_tip_item;
    const Vec3 want = rc.cell.X_world_container * plan.placements[m.item].position + Vec3(0, 0, options.release_gap);
    if ((X_item.translation() - want).norm() > 1e-3) return who + "the place configuration misses the target";
    const double dyaw = std::remainder(yaw_of(X_item) - yaw_of(rc.cell.X_world_container), kPi / 2);
    if (std::abs(dyaw) > 1e-3 || !X_item.linear().col(2).isApprox(Vec3::UnitZ(), 1e-6)) {
      return who + "the place configuration turns the item off the container's axes";
    }
    if (std::abs(std::remainder(yaw_of(X_item) - yaw_of(rc.cell.X_world_container), kPi)) > 1e-3) {
      // A quarter turn is fine only when the footprint is square.
      if (std::abs(size.x() - size.y()) > 1e-6) return who + "the place configuration turns the item by 90°";
    }
  }
  MotionChecker checker{&world, world.travel_bound(size.norm() + 0.1), 0.005, 0.005};
  const VecX* prev = nullptr;
  for (const Segment& seg : m.segments) {
    if (seg.path.empty()) return who + "segment '" + seg.name + "' is empty";
    if (prev && (seg.path.front() - *prev).norm() > 1e-9) return who + "segment '" + seg.name + "' does not start where the last ended";
    world.set_held_item(seg.with_item ? std::optional<HeldItem>(held) : std::nullopt);
    for (std::size_t k = 0; k < seg.path.size(); ++k) {
      if (!rc.model.within_limits(seg.path[k], 1e-9)) {
        return who + "segment '" + seg.name + "' leaves the joint limits at " + format_q(seg.path[k]);
      }
      std::string what;
      if (k + 1 < seg.path.size() && !checker.free(seg.path[k], seg.path[k + 1], &what)) {
        // The item rests on the pick table at the pick and on its support at the place: the
        // shrink of the held item covers those contacts; anything else is a collision.
        return who + "segment '" + seg.name + "' collides: " + what;
      }
    }
    prev = &seg.path.back();
  }
  const VecX v = rc.model.velocity_limits();
  for (const TrajectoryPoint& p : m.trajectory) {
    if (!rc.model.within_limits(p.q, 1e-9)) return who + "trajectory leaves the joint limits at t = " + std::to_string(p.t);
    if (((p.qd.cwiseAbs() - v).array() > 1e-9).any()) return who + "trajectory exceeds a velocity limit at t = " + std::to_string(p.t);
  }
  for (std::size_t k = 1; k < m.trajectory.size(); ++k) {
    if (!(m.trajectory[k].t > m.trajectory[k - 1].t)) return who + "trajectory time does not increase";
  }
  return err.str();
}


std::string side_grasp_descent_check(const RobotCell& side_cell, CollisionWorld& world, const Order& order, const Aabb& box,
                                     int face, const MotionOptions& options, double step) {
  if (face < 0 || face > 3) throw Error("side_grasp_descent_check: face must be 0..3, got " + std::to_string(face));
  const Vec3 size = box.size();
  const Pose X_world_item_place =
      side_cell.cell.X_world_container * Eigen::Translation3d(box.centre() + Vec3(0, 0, options.release_gap));
  // The pitched cup keeps the tube vertical only at θ = π/2 (as plan_motions() tries it).
  const Pose X_place = X_world_item_place * grasp_in_item(GraspFace{"", arrange::side_face_normal(face)}, size, kPi / 2);
  const double rim_z = (side_cell.cell.X_world_container * Vec3(0, 0, order.container.size.z())).z();
  const double bottom = X_place.translation().z() - (X_world_item_place.translation().z() - size.z() / 2);
  Pose X_preplace = X_place;
  X_preplace.translation().z() = std::max(X_place.translation().z(), rim_z + options.clearance + bottom);
  VecX q_preplace(7);
  if (!ik_world(side_cell, X_preplace, side_cell.cell.home, q_preplace)) return "no IK at the pre-place pose";
  std::string why;
  if (world.in_collision(q_preplace, &why)) return "pre-place pose in collision: " + why;
  std::vector<VecX> path;
  const StraightMoveOptions so{step, options.transfer_yaw_step, options.max_joint_jump * step / options.cartesian_step};
  if (!straight_tool_move(side_cell, world, X_preplace, X_place.translation(), 0.0, q_preplace, so, path, why)) {
    return "descent to the place: " + why;
  }
  const Vec3 n = side_cell.cell.X_world_container.linear() * arrange::side_face_normal(face);
  std::vector<VecX> back;
  if (!side_retreat_either(side_cell, world, X_place, path.back(), n,
                           std::max(X_preplace.translation().z() - X_place.translation().z(), options.lift_height), true,
                           options, back, why)) {
    return "retreat from the face: " + why;
  }
  return "";
}

std::string validate_motions(const RobotCell& cell, const Order& order, const Plan& plan, const MotionResult& result,
                             const MotionOptions& options) {
  std::vector<int> placed;
  std::string all;
  for (const ItemMotion& m : result.items) {
    const std::string e = validate_item_motion(cell, order, plan, m, placed, options);
    if (!e.empty()) all += (all.empty() ? "" : "; ") + e;
    if (m.status == MotionStatus::Success) placed.push_back(m.item);
  }
  return all;
}

}  // namespace robopack::motion
