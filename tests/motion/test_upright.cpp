// The upright transfer and the payload timing on the paper order: every held segment keeps the
// item within the tilt limit (checked densely), and the cup holds every item at the timed
// accelerations (measured again from the sampled trajectory).

#include "fixtures.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/replan.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/robot/kinematics.hpp"

#include <numbers>

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

using testing::default_cell;

TEST(Upright, PaperOrderHeldSegmentsStayUprightAndWithinTheCupsCapacity) {
  const RobotCell& cell = default_cell();
  const Order order = testing::cup_order(arrange::paper_order());
  arrange::PlannerOptions ao;
  ao.time_limit_s = 0;
  ao.max_generations = 8;
  MotionOptions o;
  o.seed = 3;
  // As `robopack pack` plans it: the arrangement learns of failed motions (a cup against a
  // wall: snack A may stand on its 42 mm edge).
  const RobotPlan rp = plan_with_robot(order, ao, cell, o);
  const Plan& plan = rp.plan;
  const MotionResult& r = rp.motion;
  EXPECT_EQ(r.succeeded, 11);
  EXPECT_EQ(validate_motions(cell, order, plan, r, o), "");
  SuctionModel suction;
  suction.cup_diameter = tool_cup_diameter(cell.model);
  robot::Data data = robot::make_data(cell.model);
  int upright = 0;
  for (const ItemMotion& m : r.items) {
    if (m.status != MotionStatus::Success) continue;
    upright += m.transfer_method == "upright";
    suction.cup_diameter = m.cup_diameter;  // the item's cup (the rack's, Placement::cup)
    const Vec3 size = plan.placed_size(order, m.item);
    const Pose X_pick = cell.cell.X_world_base * robot::forward_kinematics(cell.model, data, m.waypoints.at(2).q);
    const Pose X_item = cell.cell.X_world_pick * Eigen::Translation3d(Vec3(0, 0, size.z() / 2));
    const HeldPayload payload{X_pick.inverse() * X_item, order.items[m.item].mass};
    double t = 0;
    std::size_t k0 = 0;
    for (const Segment& seg : m.segments) {
      // The segment's samples: from where the last one ended to its last vertex.
      std::size_t k1 = k0;
      while (k1 + 1 < m.trajectory.size() && (m.trajectory[k1].q - seg.path.back()).norm() > 1e-9) ++k1;
      if (seg.with_item) {
        const double tilt = max_item_tilt(cell.model, cell.cell.X_world_base, seg.path, payload, 0.002);
        if (m.transfer_method != "unconstrained") {
          EXPECT_LE(tilt, o.max_tilt) << m.item_id << " " << seg.name;
        }
        EXPECT_NEAR(seg.max_tilt, tilt, 0.01) << m.item_id << " " << seg.name;
        const std::vector<TrajectoryPoint> samples(m.trajectory.begin() + static_cast<std::ptrdiff_t>(k0),
                                                   m.trajectory.begin() + static_cast<std::ptrdiff_t>(k1) + 1);
        double peak = 0, load = 0;
        measure_held_load(cell.model, cell.cell.X_world_base, samples, suction, payload, peak, load);
        // An unconstrained transfer may tilt the item beyond what the cup holds at rest; the
        // slow-down cannot help there (its load is reported).
        if (seg.name != "transfer" || m.transfer_method != "unconstrained") {
          EXPECT_LE(load, 1.02) << m.item_id << " " << seg.name << ": peak " << peak << " m/s²";
        }
        EXPECT_NEAR(load, seg.peak_suction_load, 0.05 * load) << m.item_id << " " << seg.name;
        EXPECT_GE(seg.time_scale, 1.0);
      }
      t = m.trajectory[k1].t;
      k0 = k1;
    }
    EXPECT_GT(t, 0.0);
  }
  // Measured: all 11 transfers upright (before the arm-angle search of ik_path(): 6 of 11, the
  // other five hit a joint jump on the Cartesian way; docs/motion.md). One item's way may lack a
  // continuous IK where a change of the arrangement puts it elsewhere, hence 10.
  EXPECT_GE(upright, 10) << "paper-order transfers that are upright";
}

TEST(Upright, OptionsAreValidated) {
  MotionOptions o;
  o.max_tilt = 0;
  EXPECT_THROW(o.validate(), Error);
  o = MotionOptions{};
  o.max_time_scale = 0.5;
  EXPECT_THROW(o.validate(), Error);
  o = MotionOptions{};
  o.suction.safety_factor = 0.5;
  testing::expect_error_naming([&] { o.validate(); }, "motion.suction.safety_factor");
}

}  // namespace
}  // namespace robopack::motion
