#include "robopack/motion/cell_check.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace robopack::motion {
namespace {

constexpr double kPi = std::numbers::pi;

Pose top_down(const Vec3& p, double yaw) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(kPi, Vec3::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

std::string mm(double metres) {
  std::ostringstream s;
  s << std::lround(metres * 1000) << " mm";
  return s.str();
}

std::string point(const Vec3& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// Whether `ik` solves a top-down tool pose at world point p for some yaw.
bool top_down_ik(const RobotCell& cell, const robot::ArmIk& ik, const Vec3& p, int yaw_steps) {
  const Pose X_base_world = cell.cell.X_world_base.inverse();
  VecX q;
  for (int k = 0; k < yaw_steps; ++k) {
    if (ik.solve(X_base_world * top_down(p, 2 * kPi * k / yaw_steps), cell.cell.home, q)) return true;
  }
  return false;
}

// How far p must move horizontally toward the base axis to be reachable top-down (-1: nowhere
// on that line within 1.5 m).
double shortfall(const RobotCell& cell, const Vec3& p, int yaw_steps) {
  const Vec3 base = cell.cell.X_world_base.translation();
  Vec3 towards(base.x() - p.x(), base.y() - p.y(), 0);
  if (towards.norm() < 1e-9) return -1;
  towards.normalize();
  for (double d = 0.01; d <= 1.5; d += 0.01) {
    if (top_down_ik(cell, cell.ik, p + d * towards, yaw_steps)) return d;
  }
  return -1;
}

// The arm's IK with its joint limits opened (to tell "out of reach" from "the limits forbid it").
robot::ArmIk unlimited(const RobotCell& cell) {
  robot::Model m = cell.model;
  for (robot::Joint& j : m.joints) j.lower = -100.0, j.upper = 100.0;
  return robot::make_arm_ik(m, cell.ik.solver);
}

}  // namespace

CellReport check_cell(const RobotCell& cell, const Vec3& s, const CollisionOptions& collision,
                      const CellCheckOptions& o) {
  CellReport r;
  r.robot = cell.arm.name;
  r.joints = cell.arm.nq();
  r.ik_solver = std::string(robot::to_string(cell.ik.solver));
  r.ik_why = cell.ik.why_numeric;
  r.warnings = cell.warnings;
  // Reach: sampled configurations, distances from the first joint's axis point.
  {
    robot::Data d = robot::make_data(cell.model);
    std::mt19937_64 rng(o.seed);
    const Vec3 shoulder = (cell.model.joints.front().X_parent_joint).translation();
    const int last = static_cast<int>(cell.arm.links.size()) - 1;
    for (int i = 0; i < o.reach_samples; ++i) {
      VecX q(cell.model.nq());
      for (int k = 0; k < q.size(); ++k) {
        q(k) = std::uniform_real_distribution<double>(cell.model.joints[k].lower, cell.model.joints[k].upper)(rng);
      }
      const Pose& X = robot::forward_kinematics(cell.model, d, q);
      r.reach_tool = std::max(r.reach_tool, (X.translation() - shoulder).norm());
      const Pose flange = d.X_base_link[static_cast<std::size_t>(last)] * cell.arm.X_last_tip;
      r.reach = std::max(r.reach, (flange.translation() - shoulder).norm());
    }
  }
  const Pose& Xc = cell.cell.X_world_container;
  // The box's corners, on the floor (lowest item) and above the rim (tallest item).
  const double in = o.corner_inset;
  const char* names[4] = {"x- y-", "x+ y-", "x- y+", "x+ y+"};
  std::vector<std::string> corners;  // the corners out of reach
  for (int c = 0; c < 4; ++c) {
    for (const double h : {o.low_item, s.z() + o.high_item}) {
      const Vec3 p = Xc * Vec3((c & 1) ? s.x() - in : in, (c & 2) ? s.y() - in : in, h);
      if (top_down_ik(cell, cell.ik, p, o.yaw_steps)) continue;
      const double d = shortfall(cell, p, o.yaw_steps);
      corners.push_back(std::string("container corner ") + names[c] + (h < s.z() ? " at the floor" : " above the rim") +
                           " " + point(p) + ": no top-down tool pose reaches it" +
                           (d > 0 ? " (out of reach by " + mm(d) + ": reachable that much nearer the base)"
                                  : " (nor anywhere on the way to the base)"));
    }
  }
  // A box partly out of reach still takes items where the arm reaches (the arrangement's
  // reachability filter keeps them there): a warning; entirely out of reach, a refusal.
  auto& sink = corners.size() == 8 ? r.problems : r.warnings;
  sink.insert(sink.end(), corners.begin(), corners.end());
  // The pick station: the lowest and the tallest item's top.
  for (const double h : {o.low_item, o.high_item}) {
    const Vec3 p = cell.cell.X_world_pick * Vec3(0, 0, h);
    if (top_down_ik(cell, cell.ik, p, o.yaw_steps)) continue;
    const double d = shortfall(cell, p, o.yaw_steps);
    r.problems.push_back("pick station " + point(p) + " (an item " + mm(h) + " tall): no top-down tool pose reaches it" +
                         (d > 0 ? " (out of reach by " + mm(d) + ")" : ""));
  }
  // Joint limits: over the box centre a top-down pose the limits forbid.
  {
    const Vec3 p = Xc * Vec3(s.x() / 2, s.y() / 2, s.z() + o.high_item);
    if (!top_down_ik(cell, cell.ik, p, o.yaw_steps) && top_down_ik(cell, unlimited(cell), p, o.yaw_steps)) {
      r.problems.push_back("over the container's centre " + point(p) +
                           " the joint limits leave no top-down tool pose (one exists without them)");
    }
  }
  // Home: free of collision with the tool, itself and the cell's obstacles.
  {
    CollisionWorld world(cell, collision);
    std::string what;
    if (world.in_collision(cell.cell.home, &what)) r.problems.push_back("the robot at home collides: " + what);
    // The tool rack: the arm there free of collision too, and where the cup then is.
    if (!cell.cell.rack.cups.empty()) {
      if (world.in_collision(cell.cell.rack.q, &what)) r.problems.push_back("the robot at the tool rack collides: " + what);
      robot::Data data = robot::make_data(cell.model);
      r.rack_tip = (cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, cell.cell.rack.q)).translation();
    }
  }
  // Reachable share of the box.
  int total = 0, ok = 0;
  for (double z = o.low_item; z <= s.z() + o.high_item + 1e-9; z += o.share_step) {
    for (double y = in; y <= s.y() - in + 1e-9; y += o.share_step) {
      for (double x = in; x <= s.x() - in + 1e-9; x += o.share_step) {
        ++total;
        ok += top_down_ik(cell, cell.ik, Xc * Vec3(x, y, z), o.yaw_steps) ? 1 : 0;
      }
    }
  }
  r.box_share = total > 0 ? static_cast<double>(ok) / total : 0.0;
  return r;
}

void refuse_unworkable_cell(const RobotCell& cell, const Vec3& container_size, const std::string& source,
                            const CollisionOptions& collision) {
  CellCheckOptions o;
  o.reach_samples = 0;
  o.share_step = 1e9;  // the share is not needed to refuse
  const CellReport r = check_cell(cell, container_size, collision, o);
  if (r.problems.empty()) return;
  std::string what = "cell '" + source + "' cannot work (checked before planning):";
  for (const std::string& p : r.problems) what += "\n  - " + p;
  throw Error(what);
}

}  // namespace robopack::motion
