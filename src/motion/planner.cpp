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
                     std::string& why, int iterations = 0, std::optional<double> time_cap = std::nullopt) {
  if (iterations <= 0) iterations = options.rrt_iterations;
  const double cap = time_cap.value_or(options.planning_time);  // 0: no wall-time cap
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
    if (cap > 0 && (checks & 63) == 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > cap) {
      capped = true;
      return true;
    }
    return false;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    why = capped ? "no path within the wall-time cap of " + std::to_string(cap) + " s"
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
  auto at_least_zero = [](double v, const char* field) {
    if (!(v >= 0)) throw Error(std::string("motion.") + field + ": must be >= 0 (0: no cap), got " + std::to_string(v));
  };
  if (!(release_gap >= 0)) throw Error("motion.release_gap: must be >= 0, got " + std::to_string(release_gap));
  if (!(clearance >= 0)) throw Error("motion.clearance: must be >= 0, got " + std::to_string(clearance));
  positive(lift_height, "lift_height");
  positive(side_standoff, "side_standoff");
  if (!(side_backoff > 0 && side_backoff <= side_standoff)) {
    throw Error("motion.side_backoff: must be in (0, side_standoff], got " + std::to_string(side_backoff));
  }
  // The wall-time caps are off (0) unless set: the budgets count work.
  at_least_zero(planning_time, "planning_time");
  at_least_zero(item_time_limit, "item_time_limit");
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
  at_least_zero(tilt_planning_time, "tilt_planning_time");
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

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Top grasps: the deepest reason of a cup rotation tried (ties: the latest), for the message
// when none works.
struct RotationReason {
  int degrees = 0;
  int rank = 0;
  std::string message;
};

// One item's attempt: the geometry the same for every face and rotation, and what the failed
// tries left (the deepest reason so far, each rotation's, each face's).
struct ItemAttempt {
  int i = -1;
  ItemMotion m;
  double cup = 0;                 // the cup's lip diameter [m] (Placement::cup, else the tool's)
  VecX q_start;                   // where the approach starts: q_current, or the rack after a cup change
  std::vector<VecX> to_rack;      // the way to the rack (empty: no cup change)
  std::chrono::steady_clock::time_point t_item;
  long checks_item = 0;          // collision checks before the item
  Vec3 size = Vec3::Zero();      // placed size
  double h = 0;
  bool from_top = true;
  bool pitched = false;          // side grasp with the cup pitched sideways
  const RobotCell* rc = nullptr;  // the tool for this item's grasp, and its world
  CollisionWorld* wd = nullptr;
  Vec3 p_target = Vec3::Zero();
  Pose X_world_item_place = Pose::Identity();
  Pose X_world_item_pick = Pose::Identity();
  double raise = 0;
  Vec3 p_place = Vec3::Zero();
  Vec3 p_preplace = Vec3::Zero();
  std::vector<double> thetas;     // cup rotations, in the order tried
  bool tool_turns = false;        // the tool's joints change at the start of the motion
  MotionStatus worst = MotionStatus::NoIk;
  std::vector<RotationReason> rotation_reasons;
  int rotation = -1;  // the rotation being tried [°]; -1: none
  std::string face_reasons;  // side grasps: why each face failed
  std::mt19937_64 gen;
  bool done = false, out_of_time = false;

  void fail(MotionStatus s, const std::string& msg) {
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
  }
};

// One cup rotation of an item on one face: its key poses, and the descent to the place, planned
// once and shared by the symmetry turns at the pick.
struct RotationAttempt {
  const GraspFace* face = nullptr;
  double theta = 0;
  bool upright_pass = false;  // the upright transfer only (the fallbacks in a second pass)
  int* upright_failures = nullptr;
  std::string tag;            // "θz 45°", "face +x, θz 90°"
  Vec3 n_place = Vec3::Zero();  // the face's outward normal at the place, world
  Pose X_item_tip = Pose::Identity();
  Pose X_place = Pose::Identity();
  Pose X_preplace = Pose::Identity();
  VecX q_preplace;
  std::vector<VecX> descent;
  int descent_state = 0;  // 0: not planned yet, 1: planned, -1: impossible
};

// Every rotation's reason, the rotations with the same reason (the text after their "θz N°: ")
// together, the deepest first: "θz 0°, 45°: ...; θz 90°: ...".
std::string rotations_message(std::vector<RotationReason> reasons, bool out_of_time, int theta_tried) {
  struct Group {
    int rank = 0;
    std::string degrees, reason;
  };
  std::vector<Group> groups;
  std::sort(reasons.begin(), reasons.end(),
            [](const RotationReason& a, const RotationReason& b) { return a.degrees < b.degrees; });
  for (const RotationReason& r : reasons) {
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
  std::string message = out_of_time ? "item budget spent after " + std::to_string(theta_tried) + " cup rotations: "
                        : groups.size() == 1 ? "every cup rotation tried, " : "";
  for (std::size_t k = 0; k < groups.size(); ++k) {
    message += (k == 0 ? "" : "; ") + ("θz " + groups[k].degrees) + ": " + groups[k].reason;
  }
  return message;
}

Segment make_segment(const char* name, bool with_item, bool planned, std::vector<VecX> path) {
  Segment sg;
  sg.name = name;
  sg.with_item = with_item;
  sg.planned = planned;
  sg.path = std::move(path);
  return sg;
}

// The work of one plan_motions() call: the collision worlds and limits set up once, and the
// state each item's motion leaves for the next (the placed items, the arm's and the tool's
// configuration). Items are planned one by one (plan_item), each over its grasp faces
// (try_face), cup rotations (try_rotation) and symmetry turns at the pick (try_turn).
class MotionPlanning {
 public:
  MotionPlanning(const RobotCell& cell, const Order& order, const Plan& plan, const MotionOptions& options,
                 const ReachabilityMap* reach);
  MotionPlanning(const MotionPlanning&) = delete;
  MotionPlanning& operator=(const MotionPlanning&) = delete;

  // Items in the plan's sequence, then any item the sequence misses (packed ones first).
  std::vector<int> sequence() const;
  // The motion of item i, after the items planned before it (a success is added to the placed).
  ItemMotion plan_item(int i);
  // Work done so far: every world's collision queries (the item budget's unit).
  long collision_checks() const;

 private:
  ItemAttempt start_item(int i);
  std::optional<std::uint32_t> place_bits(const ItemAttempt& a) const;
  std::vector<double> rotation_order(std::uint32_t place_bits) const;
  std::vector<GraspFace> grasp_faces(const ItemAttempt& a) const;
  std::string tool_turn_blocked(const ItemAttempt& a);
  bool face_usable(ItemAttempt& a, const GraspFace& face) const;
  void try_face(ItemAttempt& a, const GraspFace& face);
  void try_rotation(ItemAttempt& a, RotationAttempt& r);
  bool try_turn(ItemAttempt& a, RotationAttempt& r, double turn);
  bool plan_descent(const ItemAttempt& a, const RotationAttempt& r, const VecX& q_from, const HeldItem& held,
                    std::vector<VecX>& path, std::string& why) const;
  bool plan_retreat(const ItemAttempt& a, const RotationAttempt& r, const std::vector<VecX>& down,
                    std::vector<VecX>& back, std::string& why) const;
  std::optional<PlanOutcome> plan_transfer(ItemAttempt& a, RotationAttempt& r, const HeldItem& held,
                                           const std::vector<VecX>& lift, std::vector<VecX>& retreat,
                                           std::vector<VecX>& transfer, std::vector<std::size_t>& stops,
                                           std::string& why) const;
  bool finish_motion(ItemAttempt& a, const RotationAttempt& r, const Pose& X_tip_item) const;
  void add_placed(const BoxObstacle& b);
  void set_cup(double diameter);
  bool plan_cup_change(ItemAttempt& a);

  const RobotCell& cell_;
  const Order& order_;
  const Plan& plan_;
  const MotionOptions& options_;
  const ReachabilityMap* reach_;
  CollisionWorld world_;
  // The top grasps' descent inside the box with the smaller tool margin (only when the full
  // margin collides there; MotionOptions::descent_tool_margin).
  std::unique_ptr<CollisionWorld> fine_world_;
  VecX v_max_, a_max_;
  SuctionModel suction_;
  double tool_cup_ = 0;     // the tool's own cup [m]
  double cup_current_ = 0;  // the cup on the tool after the items planned so far [m]
  double yaw_container_ = 0, yaw_pick_ = 0, rim_z_ = 0;
  double placed_top_ = -1e9;
  VecX q_current_;
  // The side-grasp tool (the cup pitched sideways), its collision world, and the worlds at
  // intermediate pitches that check the cup's turn at the start of a motion: only when the
  // order has an item not graspable from above.
  std::optional<RobotCell> side_cell_;
  std::unique_ptr<CollisionWorld> side_world_;
  std::vector<std::unique_ptr<RobotCell>> turn_cells_;  // the worlds keep references to their cells
  std::vector<std::unique_ptr<CollisionWorld>> turn_worlds_;
  VecX q_tool_current_;
  std::vector<Aabb> placed_boxes_;  // container frame, for the side-grasp access
};

MotionPlanning::MotionPlanning(const RobotCell& cell, const Order& order, const Plan& plan,
                               const MotionOptions& options, const ReachabilityMap* reach)
    : cell_(cell), order_(order), plan_(plan), options_(options), reach_(reach), world_(cell, options.collision) {
  world_.add_container(order.container.size, order.container.wall_thickness);
  {
    std::string why;
    if (world_.in_collision(cell.cell.home, &why)) throw Error("cell: robot.home: in collision: " + why);
  }
  if (options.descent_tool_margin < options.collision.tool_margin) {
    CollisionOptions fine = options.collision;
    fine.tool_margin = options.descent_tool_margin;
    fine_world_ = std::make_unique<CollisionWorld>(cell, fine);
    fine_world_->add_container(order.container.size, order.container.wall_thickness);
  }
  v_max_ = cell.model.velocity_limits() * options.velocity_scale;
  a_max_ = cell.model.velocity_limits() * options.acceleration_ratio;
  tool_cup_ = tool_cup_diameter(cell.model);
  cup_current_ = tool_cup_;
  suction_ = options.suction;  // its cup_diameter is each item's (set_cup)
  if (!cell.cell.rack.cups.empty()) {
    std::string why;
    if (world_.in_collision(cell.cell.rack.q, &why)) throw Error("cell: tool_rack.q_deg: in collision: " + why);
  }
  yaw_container_ = yaw_of(cell.cell.X_world_container);
  yaw_pick_ = yaw_of(cell.cell.X_world_pick);
  rim_z_ = (cell.cell.X_world_container * Vec3(0, 0, order.container.size.z())).z();
  q_current_ = cell.cell.home;
  const VecX q_side = side_grasp_tool_joints(cell);
  if (q_side.size() > 0 && std::any_of(order.items.begin(), order.items.end(),
                                       [](const Item& it) { return !it.graspable_from_top; })) {
    side_cell_ = with_tool_joints(cell, q_side);
    side_world_ = std::make_unique<CollisionWorld>(*side_cell_, options.collision);
    side_world_->add_container(order.container.size, order.container.wall_thickness);
    for (const double f : {1.0 / 3.0, 2.0 / 3.0}) {
      turn_cells_.push_back(std::make_unique<RobotCell>(with_tool_joints(cell, cell.q_tool + f * (q_side - cell.q_tool))));
      turn_worlds_.push_back(std::make_unique<CollisionWorld>(*turn_cells_.back(), options.collision));
      turn_worlds_.back()->add_container(order.container.size, order.container.wall_thickness);
    }
  }
  q_tool_current_ = cell.q_tool;
}

void MotionPlanning::add_placed(const BoxObstacle& b) {
  world_.add_box(b);
  if (fine_world_) fine_world_->add_box(b);
  if (side_world_) side_world_->add_box(b);
  for (auto& w : turn_worlds_) w->add_box(b);
}

// The cup every world's tool carries and the suction model holds with.
void MotionPlanning::set_cup(double diameter) {
  suction_.cup_diameter = diameter;
  world_.set_cup_diameter(diameter);
  if (fine_world_) fine_world_->set_cup_diameter(diameter);
  if (side_world_) side_world_->set_cup_diameter(diameter);
  for (auto& w : turn_worlds_) w->set_cup_diameter(diameter);
}

// A cup other than the one on the tool: the way from q_current to the rack (RRT-Connect, no
// item held), where the arm rests while the cup is swapped; the approach starts there.
bool MotionPlanning::plan_cup_change(ItemAttempt& a) {
  a.q_start = q_current_;
  a.to_rack.clear();
  const ToolRack& rack = cell_.cell.rack;
  if (rack.cups.empty() || std::abs(a.cup - cup_current_) < 1e-9) return true;
  CollisionWorld& wd = *a.wd;
  MotionChecker free_checker{&wd, wd.travel_bound(0.1), options_.motion_resolution, 0.05};
  std::string why;
  const PlanOutcome o = plan_rrt(*a.rc, wd, free_checker, q_current_, rack.q, options_, a.gen(), a.to_rack, why);
  if (o != PlanOutcome::Found) {
    a.m.status = o == PlanOutcome::Timeout ? MotionStatus::PlanningTimeout : MotionStatus::CollisionInDescent;
    a.m.message = "the way to the tool rack (to change to the " + format_ratio(1000 * a.cup) + " mm cup): " + why;
    return false;
  }
  a.q_start = rack.q;
  return true;
}

long MotionPlanning::collision_checks() const {
  long n = world_.queries() + (side_world_ ? side_world_->queries() : 0) + (fine_world_ ? fine_world_->queries() : 0);
  for (const auto& w : turn_worlds_) n += w->queries();
  return n;
}

std::vector<int> MotionPlanning::sequence() const {
  std::vector<int> sequence = plan_.sequence;
  for (const bool packed : {true, false}) {
    for (int i = 0; i < static_cast<int>(order_.items.size()); ++i) {
      if (plan_.placements[i].packed == packed && std::find(sequence.begin(), sequence.end(), i) == sequence.end()) {
        sequence.push_back(i);
      }
    }
  }
  return sequence;
}

// The item's grasp geometry: the tool, the place and pick frames, the pre-place height.
ItemAttempt MotionPlanning::start_item(int i) {
  ItemAttempt a;
  a.i = i;
  a.size = plan_.placed_size(order_, i);
  a.h = a.size.z();
  a.from_top = order_.items[i].graspable_from_top;
  // Side grasps with the cup pitched sideways (tube vertical) when the tool can; else the
  // rigid tool turned horizontal.
  a.pitched = !a.from_top && side_cell_.has_value();
  a.rc = a.pitched ? &*side_cell_ : &cell_;
  a.wd = a.pitched ? side_world_.get() : &world_;
  a.p_target = cell_.cell.X_world_container * plan_.placements[i].position;
  // The item's frame at the place (container axes, centre on the target plus the release gap)
  // and at the pick (pick-station axes, bottom-face centre on the station).
  a.X_world_item_place = cell_.cell.X_world_container *
                         Eigen::Translation3d(plan_.placements[i].position + Vec3(0, 0, options_.release_gap));
  a.X_world_item_pick = cell_.cell.X_world_pick * Eigen::Translation3d(Vec3(0, 0, a.h / 2));
  // Pre-place: the item's bottom `clearance` above the rim and every placed item.
  a.raise = std::max(0.0, std::max(rim_z_, placed_top_) + options_.clearance -
                              (a.p_target.z() - a.h / 2 + options_.release_gap));
  a.p_place = a.p_target + Vec3(0, 0, a.h / 2 + options_.release_gap);  // the top grasp's tool point
  a.p_preplace = a.p_place + Vec3(0, 0, a.raise);
  return a;
}

// Reachability (top grasps; the map is of top-down poses): the map rejects quickly; an exact
// IK check over every rotation confirms (the map samples cell centres, so it may miss a
// reachable point near its border). The map's bits of the rotations it calls reachable (all
// set: no map, or no verdict); none: unreachable for every rotation.
std::optional<std::uint32_t> MotionPlanning::place_bits(const ItemAttempt& a) const {
  std::uint32_t bits = ~0U;
  if (a.from_top && reach_ && reach_->covers(a.p_place) && reach_->covers(a.p_preplace)) {
    bits = reach_->query(a.p_place) & reach_->query(a.p_preplace);
    if (bits == 0) {
      bool any = false;
      VecX q_probe(7);
      for (int k = 0; k < options_.theta_steps && !any; ++k) {
        const double yaw = yaw_container_ + 2 * kPi * k / options_.theta_steps;
        any = ik_world(cell_, top_down(a.p_place, yaw), cell_.cell.home, q_probe) &&
              ik_world(cell_, top_down(a.p_preplace, yaw), cell_.cell.home, q_probe);
      }
      if (!any) return std::nullopt;
    }
  }
  return bits;
}

// Candidate rotations, those the map calls reachable first.
std::vector<double> MotionPlanning::rotation_order(std::uint32_t place_bits) const {
  std::vector<double> thetas;
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < options_.theta_steps; ++k) {
      const double theta = 2 * kPi * k / options_.theta_steps;
      const bool ok =
          place_bits == ~0U || ((place_bits >> (reach_ ? reach_step(*reach_, yaw_container_ + theta) : 0)) & 1U);
      if (ok == (pass == 0)) thetas.push_back(theta);
    }
  }
  return thetas;
}

// Grasp faces: the top, or, for an item not graspable from above, its vertical faces, the
// one with the most room in front of it (to the container's wall) first.
std::vector<GraspFace> MotionPlanning::grasp_faces(const ItemAttempt& a) const {
  std::vector<GraspFace> faces;
  if (a.from_top) {
    faces.push_back(GraspFace{"top", Vec3::UnitZ(), 0.0});
    return faces;
  }
  const Aabb b = plan_.box(order_, a.i);
  const Vec3& s = order_.container.size;
  faces = {GraspFace{"+x", Vec3::UnitX(), s.x() - b.max.x()}, GraspFace{"-x", -Vec3::UnitX(), b.min.x()},
           GraspFace{"+y", Vec3::UnitY(), s.y() - b.max.y()}, GraspFace{"-y", -Vec3::UnitY(), b.min.y()}};
  if (a.pitched) {
    // The pitched cup lowers the item with the tube beside the face: faces whose column
    // is free of the walls and the placed items first (arrange/grasp_access.hpp).
    for (const int f : arrange::free_side_faces(b, s, placed_boxes_)) faces[static_cast<std::size_t>(f)].access = true;
  }
  // The cup holds the item on a face only if its weight alone, the cup axis horizontal
  // and the centre of mass half the item's depth behind the face, is within the share
  // suction.max_load of the cup's holding force (the capacity without the safety factor,
  // as the executor judges it, less the margin for the dynamics the model leaves out):
  // faces it holds first (docs/motion.md "Side grasps", "Suction load margin").
  for (GraspFace& f : faces) f.static_load = side_grasp_static_load(suction_, order_.items[a.i].mass, a.size, f.normal);
  std::stable_sort(faces.begin(), faces.end(), [&](const GraspFace& x, const GraspFace& c) {
    const bool hx = x.static_load <= suction_.max_load, hc = c.static_load <= suction_.max_load;
    if (hx != hc) return hx;
    return x.access != c.access ? x.access : x.room > c.room;
  });
  return faces;
}

// The tool's joints for this item; the cup turns at the start of the motion, with the arm
// at rest at q_current and no item held: checked there at intermediate pitches. Why it cannot
// (empty: it can, or it does not turn).
std::string MotionPlanning::tool_turn_blocked(const ItemAttempt& a) {
  if (!a.tool_turns || !side_world_) return "";
  std::string why;
  bool blocked = world_.in_collision(q_current_, &why) || side_world_->in_collision(q_current_, &why);
  for (auto& w : turn_worlds_) blocked = blocked || w->in_collision(q_current_, &why);
  if (!blocked) return "";
  return std::string(a.pitched ? "not graspable from above: the cup cannot turn sideways"
                               : "the cup cannot turn back along the tube") +
         " at the start configuration: " + why;
}

ItemMotion MotionPlanning::plan_item(int i) {
  const auto t_item = std::chrono::steady_clock::now();
  const long checks_item = collision_checks();
  if (!plan_.placements[i].packed) {
    ItemMotion m;
    m.item = i;
    m.item_id = order_.items[i].id;
    m.status = MotionStatus::NotPacked;
    m.message = "the plan leaves it out";
    return m;
  }
  ItemAttempt a = start_item(i);
  a.t_item = t_item;
  a.checks_item = checks_item;
  ItemMotion& m = a.m;
  m.item = i;
  m.item_id = order_.items[i].id;
  // The item's cup: the plan's (Placement::cup), else the one the options name, else the tool's.
  a.cup = plan_.placements[i].cup > 0 ? plan_.placements[i].cup
          : options_.suction.cup_diameter > 0 ? options_.suction.cup_diameter : tool_cup_;
  set_cup(a.cup);
  m.cup_diameter = a.cup;
  const std::optional<std::uint32_t> bits = place_bits(a);
  if (!bits) {
    m.status = MotionStatus::Unreachable;
    m.message = "the reachability map and IK reject the place and pre-place poses for every cup rotation";
    m.planning_time_s = seconds_since(a.t_item);
    return m;
  }
  a.thetas = rotation_order(*bits);
  const std::vector<GraspFace> faces = grasp_faces(a);
  a.tool_turns = (a.rc->q_tool - q_tool_current_).cwiseAbs().maxCoeff() > 1e-12;
  if (const std::string blocked = tool_turn_blocked(a); !blocked.empty()) {
    m.status = MotionStatus::CollisionInDescent;
    m.message = blocked;
    m.planning_time_s = seconds_since(a.t_item);
    return m;
  }
  a.worst = MotionStatus::NoIk;
  m.message = "no IK at the pre-place pose for any cup rotation";
  a.gen.seed(options_.seed * 1000003ULL + static_cast<std::uint64_t>(i));
  if (!plan_cup_change(a)) {
    m.planning_time_s = seconds_since(a.t_item);
    return m;
  }
  for (const GraspFace& face : faces) {
    if (a.done || a.out_of_time) break;
    try_face(a, face);
    if (!a.from_top && !a.done) {
      a.face_reasons += (a.face_reasons.empty() ? "" : "; ") + face.name + ": " + m.message;
    }
  }
  if (!a.from_top && !a.done) {
    m.message = "not graspable from above and no free side face (" + a.face_reasons + ")";
  }
  if (a.from_top && !a.done && a.rotation_reasons.size() > 1) {
    m.message = rotations_message(a.rotation_reasons, a.out_of_time, m.theta_tried);
  }
  if (a.done) {
    add_placed(placed_box(cell_, order_, plan_, i));
    placed_boxes_.push_back(plan_.box(order_, i));
    q_tool_current_ = m.tool_q;
    placed_top_ = std::max(placed_top_, a.p_target.z() + a.h / 2);
    q_current_ = m.waypoints.back().q;
    cup_current_ = a.cup;
  } else {
    m.status = a.worst;
  }
  m.planning_time_s = seconds_since(a.t_item);
  return std::move(a.m);
}

// A side face the cup cannot use gets no attempt (its reason is noted, as a failed face's).
bool MotionPlanning::face_usable(ItemAttempt& a, const GraspFace& face) const {
  if (a.from_top) return true;
  // The cup seals only on a face at least as large as its lip (and clears the floor
  // below the face centre only then).
  const double width = std::abs(face.normal.x()) > 0.5 ? a.size.y() : a.size.x();
  if (std::min(width, a.size.z()) < suction_.cup_diameter) {
    a.m.message = "the face is " + std::to_string(static_cast<int>(std::lround(1000 * width))) + " x " +
                  std::to_string(static_cast<int>(std::lround(1000 * a.size.z()))) + " mm, smaller than the " +
                  std::to_string(static_cast<int>(std::lround(1000 * suction_.cup_diameter))) + " mm cup";
    return false;
  }
  if (face.static_load > suction_.max_load) {
    a.fail(MotionStatus::Overloaded, "face " + face.name + ": the cup cannot hold the item on it: its weight alone loads the cup " +
                                         format_ratio(face.static_load) + " × its holding force (the cup axis horizontal), over the " +
                                         format_ratio(suction_.max_load) + " × a held motion may (suction.max_load)");
    return false;
  }
  return true;
}

void MotionPlanning::try_face(ItemAttempt& a, const GraspFace& face) {
  ItemMotion& m = a.m;
  if (!a.from_top) {
    a.worst = MotionStatus::NoIk;
    m.message = "no IK at the pre-place pose for any cup rotation";
  }
  const Vec3 n_place = a.rc->cell.X_world_container.linear() * face.normal;  // outward, world
  const bool usable = face_usable(a, face);
  // With the upright transfer: first every rotation and turn with an upright transfer only,
  // then (none found) again with the fallback planners.
  std::vector<std::pair<int, double>> attempts;
  for (int pass = 0; usable && pass < (options_.upright_transfer ? 2 : 1); ++pass) {
    // The pitched cup keeps the tube vertical only at θ = π/2 (the tip's y axis down).
    for (const double theta : a.pitched ? std::vector<double>{kPi / 2} : a.thetas) attempts.emplace_back(pass, theta);
  }
  int upright_failures = 0;
  for (const auto& [pass, theta] : attempts) {
    if (a.done) break;
    const bool upright_pass = options_.upright_transfer && pass == 0;
    if (upright_pass && upright_failures >= options_.upright_attempts) continue;
    const bool over_budget = collision_checks() - a.checks_item > options_.item_collision_checks;
    if (over_budget || (options_.item_time_limit > 0 && seconds_since(a.t_item) > options_.item_time_limit)) {
      a.rotation = -1;
      a.fail(MotionStatus::PlanningTimeout,
             (over_budget ? "item budget (" + std::to_string(options_.item_collision_checks) + " collision checks)"
                          : "item wall-time cap (" + std::to_string(options_.item_time_limit) + " s)") +
                 " spent after " + std::to_string(m.theta_tried) + " cup rotations; last: " + m.message);
      a.out_of_time = true;
      break;
    }
    if (pass == 0) ++m.theta_tried;
    a.rotation = static_cast<int>(std::lround(theta * 180 / kPi));
    RotationAttempt r;
    r.face = &face;
    r.theta = theta;
    r.upright_pass = upright_pass;
    r.upright_failures = &upright_failures;
    r.n_place = n_place;
    try_rotation(a, r);
  }
}

void MotionPlanning::try_rotation(ItemAttempt& a, RotationAttempt& r) {
  const GraspFace& face = *r.face;
  r.tag = (a.from_top ? "" : "face " + face.name + ", ") + "θz " +
          std::to_string(static_cast<int>(std::lround(r.theta * 180 / kPi))) + "°";
  r.X_item_tip = grasp_in_item(face, a.size, r.theta);
  r.X_place = a.X_world_item_place * r.X_item_tip;
  r.X_preplace = r.X_place;
  r.X_preplace.translation() += Vec3(0, 0, a.raise);
  r.q_preplace = VecX(7);
  if (!ik_world(*a.rc, r.X_preplace, a.rc->cell.home, r.q_preplace)) {
    a.fail(MotionStatus::NoIk, r.tag + ": no IK at the pre-place pose " + format_q(r.X_preplace.translation()));
    return;
  }
  for (const double turn : symmetry_turns(a.size)) {
    if (try_turn(a, r, turn)) break;
  }
}

// The straight descent from pre-place (at q_from) to the place holding `held` (left held
// in wd): with the full tool margin; when that collides, a top grasp again with the
// smaller descent margin for the part with the cup lip less than `clearance` above the
// rim (inside the box, where the walls and the placed items are known; the cup grown by
// the full margin is wider than a 42-50 mm top face next to a wall or a taller neighbour).
bool MotionPlanning::plan_descent(const ItemAttempt& a, const RotationAttempt& r, const VecX& q_from,
                                  const HeldItem& held, std::vector<VecX>& path, std::string& why) const {
  CollisionWorld& wd = *a.wd;
  wd.set_held_item(held);
  if (cartesian_line(*a.rc, wd, r.X_preplace, r.X_place.translation(), q_from, options_, path, why)) return true;
  const double z_fine = rim_z_ + options_.clearance;
  if (!a.from_top || !fine_world_ || why.find("collision") == std::string::npos ||
      r.X_place.translation().z() >= z_fine || r.X_preplace.translation().z() <= z_fine) {
    return false;
  }
  Pose X_fine = r.X_preplace;
  X_fine.translation().z() = z_fine;
  std::vector<VecX> upper, lower;
  std::string why_fine;
  bool ok = cartesian_line(*a.rc, wd, r.X_preplace, X_fine.translation(), q_from, options_, upper, why_fine);
  if (ok) {
    fine_world_->set_held_item(held);
    ok = cartesian_line(*a.rc, *fine_world_, X_fine, r.X_place.translation(), upper.back(), options_, lower, why_fine);
    fine_world_->set_held_item(std::nullopt);
  }
  if (!ok) {
    why += "; with the " + format_ratio(1000 * options_.descent_tool_margin) + " mm tool margin in the box: " + why_fine;
    return false;
  }
  path = std::move(upper);
  path.insert(path.end(), lower.begin() + 1, lower.end());
  return true;
}

// The retreat after the release, without the item: a top grasp's is its descent
// reversed; a side grasp's backs the cup off the face.
bool MotionPlanning::plan_retreat(const ItemAttempt& a, const RotationAttempt& r, const std::vector<VecX>& down,
                                  std::vector<VecX>& back, std::string& why) const {
  a.wd->set_held_item(std::nullopt);
  if (a.from_top) {
    back.assign(down.rbegin(), down.rend());
    return true;
  }
  // The pitched cup then goes straight up beside the item, clear of the rim and the
  // placed items (the next item's cup turn happens up there).
  return side_retreat_either(*a.rc, *a.wd, r.X_place, down.back(), r.n_place, std::max(a.raise, options_.lift_height),
                             a.pitched, options_, back, why);
}

// Transfer with the item (grown by its margin: it moves through free space) from the lift's
// end to pre-place: upright first, then tilt-constrained, then unconstrained (transfer.hpp).
// None: the upright pass found no upright transfer (this turn is given up, not failed).
std::optional<PlanOutcome> MotionPlanning::plan_transfer(ItemAttempt& a, RotationAttempt& r, const HeldItem& held,
                                                         const std::vector<VecX>& lift, std::vector<VecX>& retreat,
                                                         std::vector<VecX>& transfer, std::vector<std::size_t>& stops,
                                                         std::string& why) const {
  CollisionWorld& wd = *a.wd;
  ItemMotion& m = a.m;
  wd.set_held_item(held, true);
  MotionChecker checker{&wd, wd.travel_bound(a.size.norm() + 0.1), options_.motion_resolution, 0.05};
  const std::uint64_t s1 = a.gen();
  const HeldPayload payload{held.X_tip_item, order_.items[a.i].mass};
  PlanOutcome o1 = PlanOutcome::Timeout;
  if (r.upright_pass) {
    TransferOptions to;
    to.move = {options_.cartesian_step, options_.transfer_yaw_step, options_.max_joint_jump};
    to.clearance = options_.clearance;
    to.allow_other_end = true;
    bool upright = upright_transfer(*a.rc, wd, lift.back(), r.q_preplace, held, to, transfer, stops, why);
    if (upright && (transfer.back() - r.q_preplace).cwiseAbs().maxCoeff() > 0) {
      // The way ends in another configuration at the pre-place pose: the descent (and
      // the retreat) from there instead.
      std::vector<VecX> other_descent, other_retreat;
      upright = plan_descent(a, r, transfer.back(), held, other_descent, why);
      if (!upright) why = "the way ends in another pre-place configuration, whose descent fails: " + why;
      wd.set_held_item(std::nullopt);
      if (upright) upright = plan_retreat(a, r, other_descent, other_retreat, why);
      wd.set_held_item(held, true);
      if (upright) {
        r.q_preplace = transfer.back();
        r.descent = std::move(other_descent);
        retreat = std::move(other_retreat);
      }
    }
    if (!upright) {
      m.upright_failure = why;
      ++*r.upright_failures;
      wd.set_held_item(std::nullopt);
      return std::nullopt;
    }
    o1 = PlanOutcome::Found;
    m.transfer_method = "upright";
    m.upright_failure.clear();
  } else if (options_.upright_transfer) {
    const TiltLimit tilt(*a.rc, payload, options_.max_tilt);
    MotionChecker tilted = checker;
    tilted.tilt = &tilt;
    o1 = plan_rrt(*a.rc, wd, tilted, lift.back(), r.q_preplace, options_, s1, transfer, why,
                  options_.tilt_rrt_iterations, options_.tilt_planning_time);
    m.transfer_method = "tilt-constrained";
  }
  if (o1 != PlanOutcome::Found) {
    stops.clear();
    o1 = plan_rrt(*a.rc, wd, checker, lift.back(), r.q_preplace, options_, s1, transfer, why);
    m.transfer_method = "unconstrained";
  }
  wd.set_held_item(std::nullopt);
  return o1;
}

// One symmetry turn of the item at the pick: the pick, lift, retreat, transfer and approach
// for the rotation's grasp, assembled and timed into a.m. Whether to stop trying turns (the
// motion is done, or the rotation's descent is impossible).
bool MotionPlanning::try_turn(ItemAttempt& a, RotationAttempt& r, double turn) {
  const RobotCell& rc = *a.rc;
  CollisionWorld& wd = *a.wd;
  const GraspFace& face = *r.face;
  const std::string& tag = r.tag;
  // At the pick the item may stand turned by a symmetry turn: the same grasp on the
  // turned item.
  const Pose X_world_item_pick_turned = a.X_world_item_pick * Eigen::AngleAxisd(turn, Vec3::UnitZ());
  const Pose X_pick = X_world_item_pick_turned * r.X_item_tip;
  const Vec3 n_pick = X_world_item_pick_turned.linear() * face.normal;
  // Top grasp: pre-pick above the pick, the straight move down; side grasp: pre-pick
  // in front of the face, the straight move to it, then a straight lift.
  Pose X_prepick = X_pick;
  X_prepick.translation() += (a.from_top ? options_.lift_height : options_.side_standoff) * n_pick;
  HeldItem held;
  held.X_tip_item = X_pick.inverse() * a.X_world_item_pick;
  held.size = a.size;
  held.name = order_.items[a.i].id;
  std::string why;
  // Pick IK first (cheap): IK at the pre-pick.
  VecX q_prepick(7);
  if (!ik_world(rc, X_prepick, r.q_preplace, q_prepick)) {
    a.fail(MotionStatus::NoIk, tag + ": no IK at the pre-pick pose");
    return false;
  }
  // Descent to the place with the item, once per rotation (independent of the turn; a
  // top grasp's retreat, without the item, is that path reversed).
  wd.set_held_item(held);
  if (r.descent_state == 0) {
    r.descent_state = -1;
    if (wd.in_collision(r.q_preplace, &why)) {
      a.fail(MotionStatus::CollisionInDescent, tag + ": pre-place pose in collision: " + why);
    } else if (!plan_descent(a, r, r.q_preplace, held, r.descent, why)) {
      a.fail(MotionStatus::CollisionInDescent, tag + ": descent to the place: " + why);
    } else {
      r.descent_state = 1;
    }
  }
  if (r.descent_state < 0) {
    wd.set_held_item(std::nullopt);
    return true;
  }
  // Pick: the straight move to the pick (checked with the item: it covers the way
  // without it too), the lift back (top) or up (side).
  std::vector<VecX> pick_down, lift;
  if (wd.in_collision(q_prepick, &why) ||
      !cartesian_line(rc, wd, X_prepick, X_pick.translation(), q_prepick, options_, pick_down, why)) {
    wd.set_held_item(std::nullopt);
    a.fail(MotionStatus::CollisionInDescent, tag + ": straight move at the pick: " + why);
    return false;
  }
  if (a.from_top) {
    lift.assign(pick_down.rbegin(), pick_down.rend());
  } else if (!cartesian_line(rc, wd, X_pick, X_pick.translation() + Vec3(0, 0, options_.lift_height),
                             pick_down.back(), options_, lift, why)) {
    wd.set_held_item(std::nullopt);
    a.fail(MotionStatus::CollisionInDescent, tag + ": lift at the pick: " + why);
    return false;
  }
  std::vector<VecX> retreat;
  if (!plan_retreat(a, r, r.descent, retreat, why)) {
    a.fail(MotionStatus::CollisionInDescent, tag + ": retreat from the face: " + why);
    return false;
  }
  std::vector<VecX> transfer;
  std::vector<std::size_t> transfer_stops;
  const std::optional<PlanOutcome> o1 = plan_transfer(a, r, held, lift, retreat, transfer, transfer_stops, why);
  if (!o1) return false;
  if (*o1 != PlanOutcome::Found) {
    // A key pose in collision with the item grown by its free-space margin is a collision,
    // not a planner timeout.
    if (*o1 == PlanOutcome::Timeout) {
      a.fail(MotionStatus::PlanningTimeout, tag + ": transfer: " + why);
    } else {
      a.fail(MotionStatus::CollisionInDescent,
             tag + ": transfer: " + (*o1 == PlanOutcome::StartInCollision ? "lifted" : "pre-place") +
                 " pose in collision with the held item's free-space margin: " + why);
    }
    return false;
  }
  // Approach without the item, around the item waiting at the pick station (an obstacle
  // here: a way to a side face that crossed it knocked it off the station before the
  // grasp, docs/execute.md "Not picked").
  MotionChecker free_checker{&wd, wd.travel_bound(0.1), options_.motion_resolution, 0.05};
  std::vector<VecX> approach;
  const std::uint64_t s2 = a.gen();
  const int boxes_before = wd.box_count();
  wd.add_box(BoxObstacle{"the item at the pick station", X_world_item_pick_turned, a.size});
  const PlanOutcome o2 = plan_rrt(rc, wd, free_checker, a.q_start, q_prepick, options_, s2, approach, why);
  wd.truncate_boxes(boxes_before);
  if (o2 != PlanOutcome::Found) {
    a.fail(o2 == PlanOutcome::Timeout ? MotionStatus::PlanningTimeout : MotionStatus::CollisionInDescent,
           tag + ": approach: " + why);
    return false;
  }
  // Assemble; a success once the cup holds the item on every held segment (finish_motion).
  ItemMotion& m = a.m;
  m.grasp_face = face.name;
  m.theta_z = r.theta;
  m.theta_z_pick = std::remainder(r.theta + turn + yaw_pick_ - yaw_container_, 2 * kPi);
  m.X_world_tip_pick = X_pick;
  m.X_world_tip_preplace = r.X_preplace;
  m.X_world_tip_place = r.X_place;
  m.segments = {make_segment("approach", false, true, approach),
                make_segment("pick-descent", false, false, pick_down),
                make_segment("lift", true, false, lift),
                make_segment("transfer", true, m.transfer_method != "upright", transfer),
                make_segment("descent", true, false, r.descent),
                make_segment("retreat", false, false, retreat)};
  m.waypoints = {{"start", q_current_},       {"pre-pick", q_prepick},     {"pick", pick_down.back()},
                 {"pre-place", r.q_preplace}, {"place", r.descent.back()}, {"retreat", retreat.back()}};
  m.segments[3].stops = transfer_stops;
  if (!a.to_rack.empty()) m.segments.insert(m.segments.begin(), make_segment("tool-change", false, true, a.to_rack));
  a.done = finish_motion(a, r, held.X_tip_item);
  return a.done;
}

// The assembled motion timed (the cup's turn first, each held segment slowed until the cup
// holds the item) and checked for the cup's load: whether it is a success.
bool MotionPlanning::finish_motion(ItemAttempt& a, const RotationAttempt& r, const Pose& X_tip_item) const {
  ItemMotion& m = a.m;
  const RobotCell& rc = *a.rc;
  const VecX& q_tool = rc.q_tool;
  m.tool_q = q_tool;
  m.tool_turn_time = 0.0;
  if (a.tool_turns) {
    for (int k = 0; k < q_tool.size(); ++k) {
      const double v = cell_.tool.joints[k].velocity > 0 ? cell_.tool.joints[k].velocity : 1.0;
      m.tool_turn_time = std::max(m.tool_turn_time, 1.875 * std::abs(q_tool(k) - q_tool_current_(k)) / v);
    }
  }
  const HeldPayload payload{X_tip_item, order_.items[a.i].mass};
  m.trajectory.clear();
  double t = 0;
  if (m.tool_turn_time > 0) {  // the arm rests while the cup turns
    m.trajectory.push_back(TrajectoryPoint{0.0, q_current_, VecX::Zero(q_current_.size())});
    t = m.tool_turn_time;
  }
  m.tool_change_time = 0.0;
  for (Segment& seg : m.segments) {
    if (!seg.with_item) {
      t += time_parameterize(seg.path, v_max_, a_max_, seg.planned, t, options_.sample_dt, m.trajectory);
      if (seg.name == "tool-change") {  // the arm rests at the rack while the cup is swapped
        m.tool_change_time = cell_.cell.rack.change_time;
        t += m.tool_change_time;
      }
      continue;
    }
    const HeldTiming ht = time_parameterize_held(rc.model, rc.cell.X_world_base, seg.path, seg.stops, v_max_, a_max_,
                                                 seg.planned, t, options_.sample_dt, suction_, payload,
                                                 options_.payload_timing ? options_.max_time_scale : 1.0, m.trajectory);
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
    if (seg.with_item && seg.peak_suction_load > suction_.load_limit()) {
      overloaded = seg.name + " loads the cup " + format_ratio(seg.peak_suction_load / suction_.safety_factor) +
                   " × its holding force at " + format_ratio(seg.time_scale) + " × the time, over the " +
                   format_ratio(suction_.max_load) + " × it may (suction.max_load)";
      break;
    }
  if (!overloaded.empty()) {
    m.segments.clear();
    m.waypoints.clear();
    m.trajectory.clear();
    a.fail(MotionStatus::Overloaded, r.tag + ": the cup would not hold the item: the " + overloaded);
    return false;
  }
  m.status = MotionStatus::Success;
  m.message.clear();
  return true;
}

}  // namespace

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
  MotionPlanning planning(cell, order, plan, options, reach);
  for (const int i : planning.sequence()) {
    if (i < 0 || i >= static_cast<int>(order.items.size())) {
      throw Error("plan: sequence: item index " + std::to_string(i) + " out of range");
    }
    result.items.push_back(planning.plan_item(i));
    const ItemMotion& m = result.items.back();
    if (m.status != MotionStatus::NotPacked) ++result.attempted;
    if (m.status == MotionStatus::Success) ++result.succeeded;
    if (progress) progress(m);
  }
  result.collision_checks = planning.collision_checks();
  result.time_s = seconds_since(t_start);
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
  if (m.cup_diameter > 0) world.set_cup_diameter(m.cup_diameter);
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
