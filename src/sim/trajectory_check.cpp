#include "robopack/sim/trajectory_check.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace robopack::sim {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// "trajectory of item 'ID' (item K)".
std::string who(const Order& order, const ItemTrajectory& tr) {
  const bool known = tr.item >= 0 && tr.item < static_cast<int>(order.items.size());
  return "trajectory of item '" + (known ? order.items[static_cast<std::size_t>(tr.item)].id : std::string("?")) +
         "' (item " + std::to_string(tr.item + 1) + ")";
}

/// The limits of one sample: finite, within the joint limits, |qd| within the velocity limit.
void check_sample(const std::string& w, const ItemTrajectory& tr, std::size_t k, const JointLimits& lim) {
  const auto n = lim.lower.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::string at = w + ": joint " + lim.names[static_cast<std::size_t>(j)] + " at t = " + num(tr.t[k]) + " s: ";
    const double q = tr.q[k](j), qd = tr.qd[k](j);
    if (!std::isfinite(q) || !std::isfinite(qd)) throw Error(at + "not a finite value");
    if (q < lim.lower(j) - 1e-5 || q > lim.upper(j) + 1e-5)
      throw Error(at + "position " + num(q) + " rad is outside its limits [" + num(lim.lower(j)) + ", " +
                  num(lim.upper(j)) + "] rad");
    if (std::abs(qd) > 1.05 * lim.velocity(j) + 1e-4)
      throw Error(at + "velocity " + num(qd) + " rad/s is over its limit of " + num(lim.velocity(j)) + " rad/s");
  }
}

/// Between samples k-1 and k: the motion |dq/dt| within the velocity limit (continuity: no jump).
void check_step(const std::string& w, const ItemTrajectory& tr, std::size_t k, const JointLimits& lim) {
  const double dt = tr.t[k] - tr.t[k - 1];
  for (Eigen::Index j = 0; j < lim.lower.size(); ++j) {
    const double dq = std::abs(tr.q[k](j) - tr.q[k - 1](j));
    // The file keeps 6 decimals of q and t: 2e-6 rad and 2e-6 s of rounding.
    if (dq > (1.05 * lim.velocity(j) + 1e-4) * (dt + 2e-6) + 2e-6)
      throw Error(w + ": joint " + lim.names[static_cast<std::size_t>(j)] + " at t = " + num(tr.t[k]) + " s: moves " +
                  num(dq) + " rad in " + num(dt) + " s, " + num(dq / dt) + " rad/s, over its velocity limit of " +
                  num(lim.velocity(j)) + " rad/s (the trajectory jumps or is timed too fast)");
  }
}

/// Accelerations: the change of qd over windows of at least 20 ms, within 3x the limit (the
/// motion planner's timing reaches 2.1x its nominal limit over such a window at the vertices of
/// its paths: the paper's order, 4 others).
void check_accelerations(const std::string& w, const ItemTrajectory& tr, const JointLimits& lim) {
  constexpr double kWindow = 0.02;
  std::size_t b = 0;
  for (std::size_t a = 0; a < tr.t.size(); ++a) {
    b = std::max(b, a + 1);
    while (b < tr.t.size() && tr.t[b] - tr.t[a] < kWindow) ++b;
    if (b >= tr.t.size()) break;
    const double dt = tr.t[b] - tr.t[a];
    for (Eigen::Index j = 0; j < lim.lower.size(); ++j) {
      const double acc = std::abs(tr.qd[b](j) - tr.qd[a](j)) / dt;
      if (acc > 3.0 * lim.acceleration(j) + 1e-3 / dt)
        throw Error(w + ": joint " + lim.names[static_cast<std::size_t>(j)] + " at t = " + num(tr.t[a]) +
                    " s: accelerates at " + num(acc) + " rad/s^2 over " + num(dt) + " s, over its limit of " +
                    num(lim.acceleration(j)) + " rad/s^2");
    }
  }
}

}  // namespace

void check_trajectories(const Order& order, const Plan& plan, const std::vector<ItemTrajectory>& trajectories,
                        const JointLimits& limits) {
  const auto n = limits.lower.size();
  for (const ItemTrajectory& tr : trajectories) {
    const std::string w = who(order, tr);
    if (tr.item < 0 || tr.item >= static_cast<int>(order.items.size())) throw Error(w + ": no such item in the order");
    if (tr.item >= static_cast<int>(plan.placements.size()) || !plan.placements[static_cast<std::size_t>(tr.item)].packed)
      throw Error(w + ": the plan does not pack this item");
    if (tr.t.size() < 2 || tr.q.size() != tr.t.size() || tr.qd.size() != tr.t.size())
      throw Error(w + ": needs at least 2 samples with t, q and qd each");
    if (!(std::abs(tr.t.front()) <= 1e-6)) throw Error(w + ": starts at t = " + num(tr.t.front()) + " s, not 0");
    if (!(tr.duration() <= kMaxItemDuration))
      throw Error(w + ": lasts " + num(tr.duration()) + " s, more than the " + num(kMaxItemDuration) +
                  " s one item's motion may take");
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      if (tr.q[k].size() != n || tr.qd[k].size() != n)
        throw Error(w + ": sample " + std::to_string(k) + " has " + std::to_string(tr.q[k].size()) +
                    " joint values, the robot has " + std::to_string(n) + " joints");
      if (!std::isfinite(tr.t[k])) throw Error(w + ": sample " + std::to_string(k) + ": time is not finite");
      if (k > 0 && !(tr.t[k] > tr.t[k - 1]))
        throw Error(w + ": time does not increase at t = " + num(tr.t[k]) + " s (sample " + std::to_string(k) + ")");
      check_sample(w, tr, k, limits);
      if (k > 0) check_step(w, tr, k, limits);
    }
    check_accelerations(w, tr, limits);
  }
}

// The phases of a trajectory read from a file (its reader and the executor share it; here,
// free of MuJoCo, so that the trajectory reader builds on its own: the fuzz targets).
void mark_phases(ItemTrajectory& tr, const std::vector<Eigen::VectorXd>& keys, double tolerance) {
  if (keys.size() != 4 && keys.size() != 5)
    throw Error("mark_phases: needs the pre-pick, pick, (lifted,) pre-place and place configurations");
  // Passage order: pre-pick, pick, the lift's end (pre-pick again unless given: a side grasp
  // lifts straight up from the face), pre-place, place.
  const bool lifted = keys.size() == 5;
  const std::vector<std::pair<std::string, const Eigen::VectorXd*>> passes = {
      {"approach", &keys[0]}, {"pick-descent", &keys[1]}, {"lift", &keys[lifted ? 2 : 0]},
      {"transfer", &keys[lifted ? 3 : 2]}, {"descent", &keys[lifted ? 4 : 3]}};
  tr.phases.clear();
  std::size_t from = 0;
  for (const auto& [name, q] : passes) {
    std::size_t best = tr.t.size();
    double best_d = tolerance;
    for (std::size_t k = from; k < tr.q.size(); ++k) {
      if (tr.q[k].size() != q->size()) throw Error("mark_phases: joint count mismatch");
      const double dist = (tr.q[k] - *q).cwiseAbs().maxCoeff();
      if (dist <= best_d) {
        best_d = dist;
        best = k;
        if (dist < 1e-7) break;  // the exact vertex: the first passage
      } else if (best < tr.t.size() && dist > 10 * tolerance) {
        break;  // left the neighbourhood of the first passage
      }
    }
    if (best == tr.t.size())
      throw Error("trajectory of item " + std::to_string(tr.item) + ": the " + name + " does not reach its key configuration");
    tr.phases.emplace_back(name, tr.t[best]);
    from = best + 1;
  }
  tr.phases.emplace_back("retreat", tr.t.back());
  tr.t_grasp = tr.phases[1].second;
  tr.t_release = tr.phases[4].second;
}

double execution_steps(const std::vector<ItemTrajectory>& trajectories, const ExecuteOptions& o) {
  double motion = 0.0;
  for (const ItemTrajectory& tr : trajectories) motion += tr.duration();
  double transport = 0.0;
  for (const TransportPhase& p : o.physics.transport) transport += p.duration;
  // Per item: its motion slowed by the override and the settling after the release; then the
  // settling and the transport. (A guarded descent adds at most 60 s to an item, its own bound.)
  const double per_item = o.physics.settle_max_time;
  const double simulated = motion / o.speed_override + static_cast<double>(trajectories.size()) * per_item +
                           o.settle_time + transport + o.physics.final_settle_time + o.physics.settle_max_time;
  const double steps = simulated / o.physics.timestep;
  if (!(steps <= kMaxExecuteSteps))
    throw Error("execute: the run would simulate " + num(simulated) + " s in " + num(steps) + " steps of " +
                num(o.physics.timestep) + " s, more than the " + num(kMaxExecuteSteps) +
                " steps allowed (slow trajectories, a small --speed-override or --timestep)");
  return steps;
}

}  // namespace robopack::sim
