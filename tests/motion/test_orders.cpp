// The independent check over the paper order and generated orders: every trajectory the
// planner outputs is re-validated densely (5 mm / 0.005 rad steps, no safety margins) for
// collisions and limits.

#include "fixtures.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/grasp_access.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/replan.hpp"

#include <cctype>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;
using testing::quick_arrangement;

TEST(Orders, PaperOrderAllElevenItemsHaveValidMotions) {
  const Order order = testing::cup_order(arrange::paper_order());
  MotionOptions o;
  o.seed = 3;
  // As `robopack pack` plans it: the arrangement learns of failed motions (a cup against a
  // wall: snack A may stand on its 42 mm edge).
  const RobotPlan rp = plan_with_robot(order, quick_arrangement(8), default_cell(), o);
  const Plan& plan = rp.plan;
  ASSERT_EQ(plan.packed_count(), 11);
  const MotionResult& r = rp.motion;
  for (const ItemMotion& m : r.items) EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
  EXPECT_EQ(r.succeeded, 11);
  EXPECT_EQ(validate_motions(default_cell(), order, plan, r, o), "");
}

// Real generated orders: 5–25 items (as `robopack generate` makes them), the generator's box
// choice, the robopack arrangement with the robot in the loop (plan_with_robot: reachability
// filter, up to 3 rounds), every output trajectory re-validated densely. The cell keeps the
// centre of the box's floor where the default cell has the paper box's (a bigger box on the
// same table), so every box size sits in front of the robot. 100 orders in 4 shards of 25 (so
// that ctest can run them side by side); under AddressSanitizer fewer orders per shard (the
// sanitised build is many times slower): 2 per shard, 8 orders.
#if defined(__SANITIZE_ADDRESS__)
// 5 per shard took 30–140 s per shard under ASan on the shared 2-core CI machine (IK and
// the reachability maps of each new box size are slow there): 2 per shard, 8 orders.
constexpr std::uint64_t kOrdersPerShard = 2;
#else
constexpr std::uint64_t kOrdersPerShard = 25;
#endif

RobotCell cell_for_box(const Vec3& size) {
  RobotCell cell = default_cell();
  const Vec3 paper(0.32, 0.27, 0.36);
  cell.cell.X_world_container.translation() -= cell.cell.X_world_container.linear() *
                                               Vec3(0.5 * (size.x() - paper.x()), 0.5 * (size.y() - paper.y()), 0);
  return cell;
}

class GeneratedOrders : public ::testing::TestWithParam<int> {};

TEST_P(GeneratedOrders, HaveValidMotions) {
  int attempted = 0, succeeded = 0, items = 0, packed = 0, rounds = 0, side_attempted = 0, side_succeeded = 0;
  std::map<std::string, int> reasons, methods;
  std::map<std::tuple<double, double, double>, ReachabilityMap> maps;
  const std::uint64_t first = 1 + static_cast<std::uint64_t>(GetParam()) * 25;
  for (std::uint64_t seed = first; seed < first + kOrdersPerShard; ++seed) {
    arrange::GeneratorOptions g;
    g.items = 5 + static_cast<int>((seed * 7) % 21);
    g.seed = seed;
    const Order order = testing::cup_order(arrange::generate_order(g));
    const Vec3 size = order.container.size;
    const RobotCell cell = cell_for_box(size);
    const auto key = std::make_tuple(size.x(), size.y(), size.z());
    if (!maps.contains(key)) {
      ReachabilityGrid grid = default_reachability_grid(cell.cell, size);
      grid.resolution = 0.04;
      maps.emplace(key, ReachabilityMap::compute(cell, grid));
    }
    arrange::PlannerOptions po = quick_arrangement(8);
    po.max_generations = 2;
    po.max_local_moves = 50;
    po.side_grasp_access = true;  // as the CLI does
    MotionOptions o;
    o.seed = seed;
    o.rrt_iterations = 5000;
    const RobotPlan r = plan_with_robot(order, po, cell, o, &maps.at(key));
    items += static_cast<int>(order.items.size());
    packed += r.plan.packed_count();
    rounds += static_cast<int>(r.rounds.size());
    for (const ItemMotion& m : r.motion.items) {
      if (m.status == MotionStatus::NotPacked) continue;
      const bool side = !order.items[static_cast<std::size_t>(m.item)].graspable_from_top;
      (side ? side_attempted : attempted) += 1;
      (side ? side_succeeded : succeeded) += m.status == MotionStatus::Success ? 1 : 0;
      if (m.status == MotionStatus::Success) ++methods[m.transfer_method];
      if (m.status == MotionStatus::Success && m.transfer_method != "upright") {
        std::string w = m.upright_failure;
        for (char& c : w) c = std::isdigit(static_cast<unsigned char>(c)) ? '#' : c;
        ++reasons["(upright transfer not taken) " + w.substr(0, 110)];
      }
      if (m.status == MotionStatus::Success) continue;
      // Failures must say why; an item not graspable from above says so.
      EXPECT_FALSE(m.message.empty());
      if (side) {
        EXPECT_NE(m.message.find("not graspable from above"), std::string::npos) << m.message;
      }
      ++reasons[std::string(side ? "(side grasp) " : "") + std::string(to_string(m.status)) + ": " +
                m.message.substr(0, m.message.find(side ? '(' : ':', m.message.find(':') + 1))];
    }
    EXPECT_EQ(validate_motions(cell, order, r.plan, r.motion, o), "") << "order seed " << seed;
  }
  std::printf("orders %d..%d: %d items, %d packed; grasped from the top: %d of %d motions valid (%.1f %%); "
              "side grasps: %d of %d valid; %.2f rounds per order\n",
              static_cast<int>(first), static_cast<int>(first + kOrdersPerShard - 1), items, packed, succeeded, attempted,
              100.0 * succeeded / std::max(1, attempted), side_succeeded, side_attempted,
              static_cast<double>(rounds) / static_cast<double>(kOrdersPerShard));
  std::printf("  transfers:");
  for (const auto& [name, count] : methods) std::printf(" %s %d", name.c_str(), count);
  std::printf("\n");
  for (const auto& [why, count] : reasons) std::printf("  %4d  %s\n", count, why.c_str());
  EXPECT_GT(attempted, static_cast<int>(5 * kOrdersPerShard));
  // Top grasps: at least 90 % valid (measured 97.8–98.4 % per shard). Side grasps (the cup
  // pitched sideways, the arrangement keeping a column free beside a face): at least 90 %
  // (measured 111 of 112 over the 100 orders, 30 of 31 in the worst shard).
  EXPECT_GE(succeeded, attempted * 90 / 100) << succeeded << " of " << attempted;
  EXPECT_GE(side_succeeded, side_attempted * 90 / 100) << side_succeeded << " of " << side_attempted;
}

INSTANTIATE_TEST_SUITE_P(Shards, GeneratedOrders, ::testing::Range(0, 4));

}  // namespace
}  // namespace robopack::motion
