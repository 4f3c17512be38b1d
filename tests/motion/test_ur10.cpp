// The UR10 cell (issue 27): the vendor URDF with meshes through the whole motion stack, the
// paper order's motions re-validated densely, the cell format's new fields, and the refusal
// of cells that cannot work.
#include "fixtures.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/motion/cell_check.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/motion/replan.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/robot/kinematics.hpp"

#include <gtest/gtest.h>

namespace robopack::motion {
namespace {

const RobotCell& ur10_cell() {
  static const RobotCell cell = load_robot_cell(io::read_cell_file(ROBOPACK_SOURCE_DIR "/data/cells/ur10.json"));
  return cell;
}

const Vec3 kPaperBox(0.32, 0.27, 0.36);

TEST(Ur10Cell, LoadsTheVendorUrdfWithItsMeshesAndTheUrSolver) {
  const RobotCell& c = ur10_cell();
  EXPECT_EQ(c.arm.nq(), 6);
  EXPECT_EQ(c.ik.solver, robot::IkSolver::Ur);
  EXPECT_EQ(c.model.tip_name, "tcp");
  EXPECT_EQ(c.warnings.size(), 7U);  // the visual meshes are not shipped
  // Home is free of collision with the mesh hulls grown by the margins.
  CollisionWorld world(c);
  std::string what;
  EXPECT_FALSE(world.in_collision(c.cell.home, &what)) << what;
  const CellReport r = check_cell(c, kPaperBox);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_EQ(r.box_share, 1.0);
  EXPECT_NEAR(r.reach, 1.3, 0.06);  // the UR10's published reach
}

TEST(Ur10Cell, MeshLinksCollide) {
  // The arm folded down into its pedestal: a mesh link against a box.
  const RobotCell& c = ur10_cell();
  CollisionWorld world(c);
  VecX q = c.cell.home;
  q(1) = 0.9;  // shoulder lift: the upper arm pointing down through the pedestal
  std::string what;
  EXPECT_TRUE(world.in_collision(q, &what));
  EXPECT_NE(what.find("link "), std::string::npos) << what;
}

TEST(Ur10Cell, PaperOrderAllElevenItemsHaveValidMotions) {
  const Order order = testing::cup_order(arrange::paper_order());
  MotionOptions o;
  o.seed = 3;
  const RobotPlan rp = plan_with_robot(order, testing::quick_arrangement(8), ur10_cell(), o);
  ASSERT_EQ(rp.plan.packed_count(), 11);
  for (const ItemMotion& m : rp.motion.items) EXPECT_EQ(m.status, MotionStatus::Success) << m.item_id << ": " << m.message;
  EXPECT_EQ(rp.motion.succeeded, 11);
  EXPECT_EQ(validate_motions(ur10_cell(), order, rp.plan, rp.motion, o), "");
}

TEST(ThirdArm, TheNumericalSolverPlansThePaperOrderOnTheSphericalWristArm) {
  // data/cells/kr16.json: a 6-axis arm neither analytical solver covers.
  const RobotCell cell = load_robot_cell(io::read_cell_file(ROBOPACK_SOURCE_DIR "/data/cells/kr16.json"));
  ASSERT_EQ(cell.ik.solver, robot::IkSolver::Numeric);
  const Order order = testing::cup_order(arrange::paper_order());
  MotionOptions o;
  o.seed = 3;
  const RobotPlan rp = plan_with_robot(order, testing::quick_arrangement(8), cell, o);
  ASSERT_EQ(rp.plan.packed_count(), 11);
  EXPECT_EQ(rp.motion.succeeded, 11);
  EXPECT_EQ(validate_motions(cell, order, rp.plan, rp.motion, o), "");
}

std::string problems_of(const RobotCell& c) {
  std::string all;
  for (const std::string& p : check_cell(c, kPaperBox).problems) all += p + "\n";
  return all;
}

TEST(CellCheck, ABoxOutOfReachNamesTheCornerAndByHowMuch) {
  RobotCell c = ur10_cell();
  c.cell.X_world_container.translation().x() += 1.0;  // near corners 1.5 m out
  const std::string p = problems_of(c);
  EXPECT_NE(p.find("container corner x+ y- at the floor"), std::string::npos) << p;
  EXPECT_NE(p.find("out of reach by"), std::string::npos) << p;
  EXPECT_THROW(refuse_unworkable_cell(c, kPaperBox, "moved"), Error);
  // Partly out of reach: its far corners are warnings, the cell still works.
  c = ur10_cell();
  c.cell.X_world_container.translation().x() += 0.45;
  const CellReport r = check_cell(c, kPaperBox);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("container corner x+") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_GT(r.box_share, 0.0);
  EXPECT_LT(r.box_share, 1.0);
  EXPECT_NO_THROW(refuse_unworkable_cell(c, kPaperBox, "partly"));
}

TEST(CellCheck, APickStationOutOfReach) {
  RobotCell c = ur10_cell();
  c.cell.X_world_pick.translation().y() = 1.8;
  const std::string p = problems_of(c);
  EXPECT_NE(p.find("pick station"), std::string::npos) << p;
  EXPECT_NE(p.find("out of reach by"), std::string::npos) << p;
}

TEST(CellCheck, AToolCollidingAtHome) {
  RobotCell c = ur10_cell();
  robot::Data d = robot::make_data(c.model);
  BoxObstacle b;
  b.name = "a shelf";
  b.X_world_box = c.cell.X_world_base * robot::forward_kinematics(c.model, d, c.cell.home);
  b.size = Vec3(0.1, 0.1, 0.1);
  c.cell.obstacles.push_back(b);
  const std::string p = problems_of(c);
  EXPECT_NE(p.find("the robot at home collides: tool"), std::string::npos) << p;
  EXPECT_NE(p.find("a shelf"), std::string::npos) << p;
}

TEST(CellCheck, JointLimitsThatLeaveNoTopDownPose) {
  RobotCell c = ur10_cell();
  // Wrist 2 held near 0: the tool can never point down.
  for (robot::Model* m : {&c.model, &c.arm}) m->joints[4].lower = -0.2, m->joints[4].upper = 0.2;
  c.cell.home(4) = 0;
  c.ik = robot::make_arm_ik(c.model, robot::IkSolver::Ur);
  const std::string p = problems_of(c);
  EXPECT_NE(p.find("the joint limits leave no top-down tool pose"), std::string::npos) << p;
}

TEST(CellCheck, TheBundledCellsCanWork) {
  EXPECT_NO_THROW(refuse_unworkable_cell(testing::default_cell(), kPaperBox, "default"));
  EXPECT_NO_THROW(refuse_unworkable_cell(ur10_cell(), kPaperBox, "ur10"));
}

TEST(CellFormat, NewRobotFieldsAreValidatedNamingTheirPath) {
  const nlohmann::json good = nlohmann::json::parse(io::read_text_file(ROBOPACK_SOURCE_DIR "/data/cells/ur10.json"));
  const std::filesystem::path dir = ROBOPACK_SOURCE_DIR "/data/cells";
  const Cell cell = io::parse_cell(good, dir);
  EXPECT_EQ(cell.base_link, "base_link");
  EXPECT_EQ(cell.tip_link, "tool0");
  ASSERT_EQ(cell.packages.size(), 1U);
  EXPECT_EQ(cell.ik, robot::IkSolver::Auto);
  auto bad = [&](const char* key, const nlohmann::json& value, const std::string& path) {
    nlohmann::json j = good;
    j["robot"][key] = value;
    testing::expect_error_naming([&] { io::parse_cell(j, dir); }, path);
  };
  bad("packages", "../robots", "robot.packages");
  bad("packages", {{"p", "no/such/folder"}}, "robot.packages.p");
  bad("ik", "kdl", "robot.ik");
  bad("tip_link", 3, "robot.tip_link");
  bad("base_link", nullptr, "robot.base_link");
  // A tip link the URDF does not have, an IK solver that does not fit.
  Cell c = cell;
  c.tip_link = "flange";
  testing::expect_error_naming([&] { load_robot_cell(c); }, "tip_link");
  c = cell;
  c.ik = robot::IkSolver::Srs;
  testing::expect_error_naming([&] { load_robot_cell(c); }, "robot.ik");
  c = cell;
  c.home = VecX::Zero(7);
  testing::expect_error_naming([&] { load_robot_cell(c); }, "robot.home");
}

}  // namespace
}  // namespace robopack::motion
