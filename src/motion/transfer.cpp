#include "robopack/motion/transfer.hpp"

#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/arm_ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>

namespace robopack::motion {

bool straight_tool_move(const RobotCell& cell, CollisionWorld& world, const Pose& X_from, const Vec3& p_to, double yaw,
                        const VecX& q_from, const StraightMoveOptions& options, std::vector<VecX>& path,
                        std::string& why) {
  path = {q_from};
  const Vec3 p0 = X_from.translation();
  const int n = std::max({1, static_cast<int>(std::ceil((p_to - p0).norm() / options.step)),
                          static_cast<int>(std::ceil(std::abs(yaw) / options.yaw_step))});
  const Pose X_base_world = cell.cell.X_world_base.inverse();
  Pose X = X_from;
  VecX q(q_from.size());
  robot::ArmIkOptions o;
  o.coarse_samples = 36;
  o.fine_samples = 360;
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    if (yaw != 0.0) X.linear() = Eigen::AngleAxisd(f * yaw, Vec3::UnitZ()).toRotationMatrix() * X_from.linear();
    X.translation() = p0 + f * (p_to - p0);
    if (!cell.ik.solve(X_base_world * X, path.back(), q, o)) {
      why = "no IK on the straight move at step " + std::to_string(i) + " of " + std::to_string(n);
      return false;
    }
    Eigen::Index worst_joint = 0;
    const double jump = (q - path.back()).cwiseAbs().maxCoeff(&worst_joint);
    if (jump > options.max_joint_jump) {
      std::ostringstream s;
      s.precision(3);
      s << "the straight move needs a joint jump (" << jump << " rad at joint " << worst_joint + 1 << ") at step " << i
        << " of " << n;
      why = s.str();
      return false;
    }
    if (world.in_collision(q, &why)) {
      why = "collision at step " + std::to_string(i) + " of " + std::to_string(n) + ": " + why;
      return false;
    }
    path.push_back(q);
  }
  return true;
}

namespace {

using Solutions = std::array<std::array<double, 7>, 8>;

// Largest joint difference between a and b (their first n joints), or +inf as soon as one
// exceeds `limit`.
double joint_gap(const std::array<double, 7>& a, const double* b, double limit, double& l2, int n) {
  double worst = 0, sum = 0;
  for (int k = 0; k < n; ++k) {
    const double d = std::abs(a[static_cast<std::size_t>(k)] - b[k]);
    if (d > limit) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, d);
    sum += d * d;
  }
  l2 = std::sqrt(sum);
  return worst;
}

// The configuration of global configuration `b` (0..7) at arm angle `psi` for the base-frame
// tool pose `X_base_tip`, in q; false if that solution is not valid there.
bool ik_config(const RobotCell& cell, const Pose& X_base_tip, double psi, int b, VecX& q) {
  Solutions one{};
  std::array<bool, 8> valid{};
  const VecX reference = q.size() == cell.ik.nq() ? q : VecX::Zero(cell.ik.nq());
  cell.ik.branches(X_base_tip, &psi, 1, reference, &one, &valid);
  q.resize(cell.ik.nq());
  for (int k = 0; k < q.size(); ++k) q(k) = one[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
  return valid[static_cast<std::size_t>(b)];
}

// The branches at the arm angles `psis` for one pose. Without redundancy the joints that may
// wrap (a UR's ±2π) are taken next to the same branch at the pose before when it was reached
// (`prev`, `prev_cost`), else next to q_from, so that a branch stays continuous along the way.
bool branches_at(const RobotCell& cell, const Pose& X_base_tip, const std::vector<double>& psis, const VecX& q_from,
                 const std::vector<Solutions>* prev, const std::vector<double>* prev_cost, std::vector<Solutions>& out,
                 std::vector<std::array<bool, 8>>& valid) {
  const int n = static_cast<int>(psis.size());
  if (cell.ik.redundant() || !prev) return cell.ik.branches(X_base_tip, psis.data(), n, q_from, out.data(), valid.data());
  bool any = false;
  VecX reference(cell.ik.nq());
  Solutions one{};
  std::array<bool, 8> ok{};
  for (int b = 0; b < 8; ++b) {
    const bool reached = (*prev_cost)[static_cast<std::size_t>(b)] < std::numeric_limits<double>::infinity();
    for (int k = 0; k < reference.size(); ++k) {
      reference(k) = reached ? (*prev)[0][static_cast<std::size_t>(b)][static_cast<std::size_t>(k)] : q_from(k);
    }
    cell.ik.branches(X_base_tip, psis.data(), 1, reference, &one, &ok);
    out[0][static_cast<std::size_t>(b)] = one[static_cast<std::size_t>(b)];
    valid[0][static_cast<std::size_t>(b)] = ok[static_cast<std::size_t>(b)];
    any = any || ok[static_cast<std::size_t>(b)];
    if (cell.ik.solver == robot::IkSolver::Numeric) {  // one branch: solved once, from the branch before
      for (int c = 1; c < 8; ++c) valid[0][static_cast<std::size_t>(c)] = false;
      break;
    }
  }
  return any;
}

// The grid path's arm angle is a staircase (one grid step at some poses, none at others): the
// joint velocity direction changes at each stair, and a segment timed along its joint-space
// arc length makes the tool's speed jump there. A moving average of the (unwrapped) arm angle
// over `smoothing_window` poses, solved again on the same global configurations, keeps the
// path within the jump limit and the joint limits, or the grid path is kept.
void smooth_arm_angle(const RobotCell& cell, const std::vector<Pose>& X_base, const std::vector<int>& nodes,
                      const std::vector<double>& psi_grid, int last, const VecX* q_to, const IkPathOptions& options,
                      std::vector<VecX>& path) {
  if (options.smoothing_window < 1 || last < 1 || !cell.ik.redundant()) return;
  const int M = static_cast<int>(psi_grid.size());
  const double step = 2 * std::numbers::pi / M;
  // Unwrapped arm angles of path[0 .. last + 1] (path[0] = q_from at grid index 0).
  std::vector<double> psi(static_cast<std::size_t>(last) + 2, psi_grid[0]);
  int j_prev = 0;
  for (int i = 0; i <= last; ++i) {
    const int j = nodes[static_cast<std::size_t>(i)] / 8;
    const int dj = (j - j_prev + M + 1) % M - 1;
    psi[static_cast<std::size_t>(i) + 1] = psi[static_cast<std::size_t>(i)] + dj * step;
    j_prev = j;
  }
  const std::size_t n = psi.size();
  if (q_to) {
    const double psi_goal = cell.ik.redundancy(*q_to);
    psi.push_back(psi[n - 1] + std::remainder(psi_goal - psi[n - 1], 2 * std::numbers::pi));
  }
  const int count = static_cast<int>(psi.size());
  std::vector<VecX> smooth(path.size(), path.front());
  for (int h = options.smoothing_window; h >= 1; h /= 2) {
    bool ok = true;
    for (int i = 1; i <= last + 1 && ok; ++i) {
      double sum = 0;
      for (int k = i - h; k <= i + h; ++k) sum += psi[static_cast<std::size_t>(std::clamp(k, 0, count - 1))];
      const double p = sum / (2 * h + 1);
      const int nd = nodes[static_cast<std::size_t>(i) - 1];
      VecX& q = smooth[static_cast<std::size_t>(i)];
      if (!ik_config(cell, X_base[static_cast<std::size_t>(i) - 1], p, nd % 8, q)) {
        ok = false;
        break;
      }
      ok = (q - smooth[static_cast<std::size_t>(i) - 1]).cwiseAbs().maxCoeff() <= options.max_joint_jump;
    }
    if (!ok) continue;
    if (q_to) {
      smooth.back() = *q_to;
      if ((smooth.back() - smooth[smooth.size() - 2]).cwiseAbs().maxCoeff() > options.max_joint_jump) continue;
    }
    path = std::move(smooth);
    return;
  }
}

/// The arm angles tried at pose i: at the first pose 0, 1 and M - 1 (M is 1 for a 6-joint arm:
/// its one "angle" only); after it, those next to the ones reached at the pose before.
void arm_angles_to_try(int i, int M, const std::vector<double>& cost_prev, std::vector<std::uint8_t>& want) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::fill(want.begin(), want.end(), std::uint8_t{0});
  if (i == 0) {
    want[0] = 1;
    if (M > 1) want[1] = want[static_cast<std::size_t>(M - 1)] = 1;
    return;
  }
  for (int j = 0; j < M; ++j) {
    bool any = false;
    for (int b = 0; b < 8 && !any; ++b) any = cost_prev[static_cast<std::size_t>(j * 8 + b)] < kInf;
    if (!any) continue;
    want[static_cast<std::size_t>((j + M - 1) % M)] = want[static_cast<std::size_t>(j)] =
        want[static_cast<std::size_t>((j + 1) % M)] = 1;
  }
}

/// The cheapest way to reach configuration q from a node of the pose before (arm angles j - 1,
/// j, j + 1, every branch) within the joint jump: its cost (infinite: none) and node `from`.
double cheapest_from_previous(const std::array<double, 7>& q, int j, int M, const std::vector<double>& cost_prev,
                              const std::vector<Solutions>& sol_prev, double jump, int nq, int& from) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double best = kInf, l2 = 0;
  from = -1;
  for (int dj = -1; dj <= 1; ++dj) {
    const int jp = (j + dj + M) % M;
    for (int bp = 0; bp < 8; ++bp) {
      const double c = cost_prev[static_cast<std::size_t>(jp * 8 + bp)];
      if (!(c < best)) continue;
      if (joint_gap(q, sol_prev[static_cast<std::size_t>(jp)][static_cast<std::size_t>(bp)].data(), jump, l2, nq) ==
              kInf ||
          !(c + l2 < best)) {
        continue;
      }
      best = c + l2;
      from = jp * 8 + bp;
    }
  }
  return best;
}

/// The goal configuration at the last pose, from q_from (one pose) or from any node of the pose
/// before: its cost (infinite: not reached) and that node (`parent`, -1 from q_from).
double goal_from_previous(const VecX& q_to, const VecX& q_from, int N, int K, const std::vector<double>& cost_prev,
                          const std::vector<Solutions>& sol_prev, double jump, int nq, int& parent) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 7> g{};
  for (int k = 0; k < nq; ++k) g[static_cast<std::size_t>(k)] = q_to(k);
  double l2 = 0, cost = kInf;
  parent = -1;
  if (N == 1) return joint_gap(g, q_from.data(), jump, l2, nq) < kInf ? l2 : kInf;
  for (int node = 0; node < K; ++node) {
    const double c = cost_prev[static_cast<std::size_t>(node)];
    if (!(c < cost)) continue;
    if (joint_gap(g, sol_prev[static_cast<std::size_t>(node / 8)][static_cast<std::size_t>(node % 8)].data(), jump, l2,
                  nq) == kInf ||
        !(c + l2 < cost)) {
      continue;
    }
    cost = c + l2;
    parent = node;
  }
  return cost;
}

}  // namespace

IkPathResult ik_path(const RobotCell& cell, CollisionWorld& world, const std::vector<Pose>& X_world_tips,
                     const VecX& q_from, const VecX* q_to, const IkPathOptions& options, std::vector<VecX>& path,
                     std::string& why) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  path = {q_from};
  const int N = static_cast<int>(X_world_tips.size());
  if (N == 0) return q_to && (*q_to - q_from).cwiseAbs().maxCoeff() == 0 ? IkPathResult::AtGoal : IkPathResult::Elsewhere;
  // Without redundancy (6 joints) one "arm angle": the branches at the pose.
  const int M = cell.ik.redundant() ? std::max(3, options.arm_angle_samples) : 1;
  const int nq = cell.ik.nq();
  const int K = M * 8;  // nodes per pose: arm angle j, global configuration b -> j * 8 + b
  const double jump = options.max_joint_jump;
  const Pose X_base_world = cell.cell.X_world_base.inverse();
  const double psi0 = cell.ik.redundancy(q_from);
  std::vector<double> psi_grid(static_cast<std::size_t>(M));
  for (int j = 0; j < M; ++j) psi_grid[static_cast<std::size_t>(j)] = psi0 + 2 * std::numbers::pi * j / M;
  std::vector<Pose> X_base(X_world_tips.size());
  for (std::size_t i = 0; i < X_base.size(); ++i) X_base[i] = X_base_world * X_world_tips[i];
  // parent[i * K + node]: the node at pose i - 1 (-1: q_from, before pose 0).
  std::vector<std::int16_t> parent(static_cast<std::size_t>(N) * static_cast<std::size_t>(K), -1);
  std::vector<std::uint8_t> blocked(parent.size(), 0);
  std::vector<Solutions> sol_prev(static_cast<std::size_t>(M)), sol_cur(static_cast<std::size_t>(M)), sol_tmp;
  std::vector<std::array<bool, 8>> val_tmp;
  std::vector<double> cost_prev(static_cast<std::size_t>(K), kInf), cost_cur(static_cast<std::size_t>(K), kInf);
  std::vector<std::uint8_t> want(static_cast<std::size_t>(M));
  std::vector<int> js;
  std::vector<double> psis;
  for (int attempt = 0; attempt <= options.collision_retries; ++attempt) {
    double goal_cost = kInf;
    int goal_parent = -1;
    bool dead = false;
    for (int i = 0; i < N && !dead; ++i) {
      arm_angles_to_try(i, M, cost_prev, want);
      js.clear();
      psis.clear();
      for (int j = 0; j < M; ++j) {
        if (!want[static_cast<std::size_t>(j)]) continue;
        js.push_back(j);
        psis.push_back(psi_grid[static_cast<std::size_t>(j)]);
      }
      sol_tmp.resize(js.size());
      val_tmp.resize(js.size());
      std::fill(cost_cur.begin(), cost_cur.end(), kInf);
      bool reached = false;
      if (branches_at(cell, X_base[static_cast<std::size_t>(i)], psis, q_from, i == 0 ? nullptr : &sol_prev,
                      i == 0 ? nullptr : &cost_prev, sol_tmp, val_tmp)) {
        for (std::size_t t = 0; t < js.size(); ++t) {
          const int j = js[t];
          sol_cur[static_cast<std::size_t>(j)] = sol_tmp[t];
          for (int b = 0; b < 8; ++b) {
            const std::size_t node = static_cast<std::size_t>(j * 8 + b);
            if (!val_tmp[t][static_cast<std::size_t>(b)] ||
                blocked[static_cast<std::size_t>(i) * static_cast<std::size_t>(K) + node]) {
              continue;
            }
            const std::array<double, 7>& q = sol_tmp[t][static_cast<std::size_t>(b)];
            int from = -1;
            double best = kInf, l2 = 0;
            if (i == 0) {
              if (joint_gap(q, q_from.data(), jump, l2, nq) < kInf) best = l2;
            } else {
              best = cheapest_from_previous(q, j, M, cost_prev, sol_prev, jump, nq, from);
            }
            if (best < kInf) {
              cost_cur[node] = best;
              parent[static_cast<std::size_t>(i) * static_cast<std::size_t>(K) + node] = static_cast<std::int16_t>(from);
              reached = true;
            }
          }
        }
      }
      // The goal configuration at the last pose, from any node of the pose before.
      if (i == N - 1 && q_to)
        goal_cost = goal_from_previous(*q_to, q_from, N, K, cost_prev, sol_prev, jump, nq, goal_parent);
      if (!reached && !(goal_cost < kInf)) {
        std::ostringstream s;
        s << "no IK solution within " << jump << " rad of the step before at step " << i + 1 << " of " << N;
        why = s.str();
        dead = true;
        break;
      }
      std::swap(cost_prev, cost_cur);
      std::swap(sol_prev, sol_cur);
    }
    if (dead) return IkPathResult::None;
    // The end: q_to when it was reached, else the cheapest node at the last pose.
    const bool at_goal = goal_cost < kInf;
    int node = goal_parent;
    if (!at_goal) {
      double best = kInf;
      for (int k = 0; k < K; ++k) {
        if (cost_prev[static_cast<std::size_t>(k)] < best) {
          best = cost_prev[static_cast<std::size_t>(k)];
          node = k;
        }
      }
    }
    // Back along the parents; the configurations solved again.
    std::vector<int> nodes(static_cast<std::size_t>(N), -1);
    int last = at_goal ? N - 2 : N - 1;
    for (int i = last; i >= 0; --i) {
      nodes[static_cast<std::size_t>(i)] = node;
      node = parent[static_cast<std::size_t>(i) * static_cast<std::size_t>(K) + static_cast<std::size_t>(node)];
    }
    path.assign(1, q_from);
    VecX q = q_from;
    for (int i = 0; i <= last; ++i) {
      const int nd = nodes[static_cast<std::size_t>(i)];
      // Solved again (the S-R-S at the node's arm angle; the UR's joints wrapped next to the previous configuration).
      ik_config(cell, X_base[static_cast<std::size_t>(i)], psi_grid[static_cast<std::size_t>(nd / 8)], nd % 8, q);
      path.push_back(q);
    }
    if (at_goal) path.push_back(*q_to);
    smooth_arm_angle(cell, X_base, nodes, psi_grid, last, at_goal ? q_to : nullptr, options, path);
    // Collision checks; a colliding configuration is excluded and the search repeated.
    bool clear = true;
    for (int i = 1; i <= N; ++i) {
      std::string what;
      if (!world.in_collision(path[static_cast<std::size_t>(i)], &what)) continue;
      why = "collision at step " + std::to_string(i) + " of " + std::to_string(N) + ": " + what;
      clear = false;
      if (at_goal && i == N) return IkPathResult::None;
      blocked[static_cast<std::size_t>(i - 1) * static_cast<std::size_t>(K) +
              static_cast<std::size_t>(nodes[static_cast<std::size_t>(i - 1)])] = 1;
      break;
    }
    if (clear) return at_goal ? IkPathResult::AtGoal : IkPathResult::Elsewhere;
  }
  return IkPathResult::Collision;
}

bool upright_transfer(const RobotCell& cell, CollisionWorld& world, const VecX& q_from, const VecX& q_to,
                      const HeldItem& held, const TransferOptions& options, std::vector<VecX>& path,
                      std::vector<std::size_t>& corners, std::string& why) {
  robot::Data data = robot::make_data(cell.model);
  const Pose X_from = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q_from);
  const Pose X_to = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, q_to);
  const Eigen::Matrix3d R = X_to.linear() * X_from.linear().transpose();
  if (R(2, 2) < 1.0 - 1e-6) {
    why = "the end orientations differ by more than a turn about the vertical";
    return false;
  }
  const double yaw_short = std::atan2(R(1, 0), R(0, 0));
  // The held item's lowest point below the tool.
  double below = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner(((c & 1) ? 0.5 : -0.5) * held.size.x(), ((c & 2) ? 0.5 : -0.5) * held.size.y(),
                      ((c & 4) ? 0.5 : -0.5) * held.size.z());
    below = std::max(below, -(X_from.linear() * (held.X_tip_item * corner)).z());
  }
  // Height: at least the ends' heights, and clear of the obstacles under the way.
  const Vec3 p0 = X_from.translation(), p1 = X_to.translation();
  double z = std::max(p0.z(), p1.z());
  const double grow = 0.5 * held.size.norm() + 0.05;
  const Eigen::Vector2d lo = (p0.head<2>().cwiseMin(p1.head<2>()).array() - grow).matrix();
  const Eigen::Vector2d hi = (p0.head<2>().cwiseMax(p1.head<2>()).array() + grow).matrix();
  for (const BoxObstacle& b : cell.cell.obstacles) {
    Eigen::Vector3d bmin = Vec3::Constant(1e300), bmax = Vec3::Constant(-1e300);
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner(((c & 1) ? 0.5 : -0.5) * b.size.x(), ((c & 2) ? 0.5 : -0.5) * b.size.y(),
                        ((c & 4) ? 0.5 : -0.5) * b.size.z());
      const Vec3 w = b.X_world_box * corner;
      bmin = bmin.cwiseMin(w);
      bmax = bmax.cwiseMax(w);
    }
    if (bmax.x() < lo.x() || bmin.x() > hi.x() || bmax.y() < lo.y() || bmin.y() > hi.y()) continue;
    z = std::max(z, bmax.z() + options.clearance + below);
  }
  std::vector<double> yaws = {yaw_short};
  if (std::abs(yaw_short) > 1e-9) yaws.push_back(yaw_short - std::copysign(2 * std::numbers::pi, yaw_short));
  const StraightMoveOptions& mv = options.move;
  IkPathOptions po;
  po.arm_angle_samples = options.arm_angle_samples;
  po.max_joint_jump = mv.max_joint_jump;
  po.collision_retries = options.collision_retries;
  std::string first_why;
  std::vector<VecX> elsewhere;  // the first path found that ends in another configuration
  std::vector<std::size_t> elsewhere_corners;
  std::vector<Pose> poses;
  for (int t = 0; t <= options.raise_tries; ++t) {
    const double zt = z + t * options.raise_step;
    bool collided = false;
    // Where no way within the jump limit exists at all (the arm passes near a singularity,
    // where the joints turn fast per millimetre), the poses are taken again twice as dense.
    for (int refine = 0; refine <= options.refine_tries; ++refine) {
      const double step = mv.step / (1 << refine), yaw_step = mv.yaw_step / (1 << refine);
      bool only_none = true;
      for (const double yaw : yaws) {
        // The way as tool poses: up, across (turning by yaw), down; the last is X_to itself.
        poses.clear();
        const Vec3 p_top(p0.x(), p0.y(), zt), p_over(p1.x(), p1.y(), zt);
        const int n_up = std::max(1, static_cast<int>(std::ceil((p_top - p0).norm() / step)));
        const int n_across = std::max({1, static_cast<int>(std::ceil((p_over - p_top).norm() / step)),
                                       static_cast<int>(std::ceil(std::abs(yaw) / yaw_step))});
        const int n_down = std::max(1, static_cast<int>(std::ceil((p1 - p_over).norm() / step)));
        Pose X = X_from;
        for (int i = 1; i <= n_up; ++i) {
          X.translation() = p0 + (static_cast<double>(i) / n_up) * (p_top - p0);
          poses.push_back(X);
        }
        for (int i = 1; i <= n_across; ++i) {
          const double f = static_cast<double>(i) / n_across;
          X.linear() = Eigen::AngleAxisd(f * yaw, Vec3::UnitZ()).toRotationMatrix() * X_from.linear();
          X.translation() = p_top + f * (p_over - p_top);
          poses.push_back(X);
        }
        for (int i = 1; i < n_down; ++i) {
          X.translation() = p_over + (static_cast<double>(i) / n_down) * (p1 - p_over);
          poses.push_back(X);
        }
        poses.push_back(X_to);
        std::vector<VecX> p;
        const IkPathResult r = ik_path(cell, world, poses, q_from, &q_to, po, p, why);
        if (r == IkPathResult::AtGoal) {
          path = std::move(p);
          corners = {static_cast<std::size_t>(n_up), static_cast<std::size_t>(n_up + n_across)};
          return true;
        }
        if (r == IkPathResult::Elsewhere) {
          if (elsewhere.empty() && options.allow_other_end) {
            elsewhere = std::move(p);
            elsewhere_corners = {static_cast<std::size_t>(n_up), static_cast<std::size_t>(n_up + n_across)};
          }
          why = "the continuous IK path does not end in the pre-place configuration";
        }
        collided = collided || r == IkPathResult::Collision;
        only_none = only_none && r == IkPathResult::None;
        if (first_why.empty()) first_why = why;
      }
      if (!only_none || collided) break;
    }
    if (!elsewhere.empty()) {
      path = std::move(elsewhere);
      corners = elsewhere_corners;
      return true;
    }
    if (!collided) break;  // higher does not help a way that has no IK
  }
  why = first_why;
  return false;
}

TiltLimit::TiltLimit(const RobotCell& cell, const HeldPayload& payload, double max_tilt)
    : cell_(&cell), payload_(payload), max_tilt_(max_tilt), data_(robot::make_data(cell.model)) {}

double TiltLimit::tilt(const VecX& q) const {
  return item_tilt(cell_->cell.X_world_base * robot::forward_kinematics(cell_->model, data_, q), payload_);
}

}  // namespace robopack::motion
