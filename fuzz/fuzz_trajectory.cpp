// Fuzz target: the trajectory reader (sim::parse_trajectories, parse_motion_failures,
// parse_trajectory_plan_digest) against a small order, then the checks against the robot's
// limits (the iiwa 14's, written out here: no URDF is loaded) and the execution's work budget.
#include "fuzz_common.hpp"

#include "robopack/sim/execute_io.hpp"
#include "robopack/sim/trajectory_check.hpp"

namespace {

robopack::sim::JointLimits iiwa_limits() {
  robopack::sim::JointLimits l;
  const double lim[7] = {2.967, 2.094, 2.967, 2.094, 2.967, 2.094, 3.054};
  const double vel[7] = {1.483, 1.483, 1.745, 1.309, 2.269, 2.356, 2.356};
  l.lower.resize(7), l.upper.resize(7), l.velocity.resize(7), l.acceleration.resize(7);
  for (int j = 0; j < 7; ++j) {
    l.names.push_back("iiwa_joint_" + std::to_string(j + 1));
    l.lower(j) = -lim[j], l.upper(j) = lim[j], l.velocity(j) = vel[j], l.acceleration(j) = 2 * vel[j];
  }
  return l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  const Order& order = fuzz::order("tests/data/bad-trajectories/order.json");
  static const sim::JointLimits limits = iiwa_limits();
  const std::string text = fuzz::text(data, size);
  try {
    (void)sim::parse_trajectory_plan_digest(text, "fuzz");
    (void)sim::parse_motion_failures(text, order, "fuzz");
    const std::vector<sim::ItemTrajectory> trs = sim::parse_trajectories(text, order, "fuzz");
    Plan plan;
    plan.placements.resize(order.items.size());
    for (Placement& p : plan.placements) p.packed = true;
    sim::check_trajectories(order, plan, trs, limits);
    (void)sim::execution_steps(trs, sim::ExecuteOptions{});
  } catch (const Error&) {
  }
  return 0;
}
