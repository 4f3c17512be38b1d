// The executor's MJCF of a vendor URDF with meshes (issue 27): the UR10 chain base_link ..
// tool0 with the suction tool, its collision meshes as MuJoCo mesh assets (their convex hulls),
// MuJoCo's forward kinematics equal to robopack::robot's.
#include "robopack/sim/execute_robot.hpp"

#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/model.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fstream>
#include <random>
#include <sstream>

namespace robopack::sim {
namespace {

using Pose3 = Eigen::Isometry3d;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kUr10 = ROBOPACK_SOURCE_DIR "/data/robots/ur10";
const std::string kTool = ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf";

RobotMjcfOptions ur10_options() {
  RobotMjcfOptions o;
  o.base_link = "base_link";
  o.tip_link = "tool0";
  o.packages["example-robot-data/robots/ur_description"] = kUr10;
  o.arm_dir = kUr10 + "/urdf";
  o.tool_dir = ROBOPACK_SOURCE_DIR "/data/robots";
  return o;
}

TEST(RobotMjcfMesh, TheUr10WithItsMeshesLoadsAndMatchesTheKinematics) {
  const RobotMjcf r = robot_mjcf(slurp(kUr10 + "/urdf/ur10_robot.urdf"), slurp(kTool), Pose3::Identity(), ur10_options());
  ASSERT_EQ(r.joints.size(), 6U);
  EXPECT_EQ(r.root_body, "base_link");
  EXPECT_EQ(r.joints[0].name, "shoulder_pan_joint");
  // 7 mesh links as hull assets; the off-chain ee_link box kept.
  int meshes = 0;
  for (std::size_t at = r.assets.find("<mesh "); at != std::string::npos; at = r.assets.find("<mesh ", at + 1)) ++meshes;
  EXPECT_EQ(meshes, 7);
  EXPECT_NE(r.bodies.find("type=\"mesh\""), std::string::npos);
  EXPECT_NE(r.bodies.find("<body name=\"ee_link\""), std::string::npos);
  EXPECT_EQ(r.bodies.find("<body name=\"world\""), std::string::npos);
  EXPECT_NEAR(r.mass, 32.7 + 0.85, 0.01);  // the links' 32.7 kg and the tool
  const std::string xml = "<mujoco><compiler angle=\"radian\"/><asset>" + r.assets + "</asset><worldbody>" + r.bodies +
                          "</worldbody><actuator>" + r.actuators + "</actuator></mujoco>";
  const std::string path = ::testing::TempDir() + "/ur10_mesh.xml";
  std::ofstream(path) << xml;
  char message[512] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, message, sizeof message);
  ASSERT_NE(m, nullptr) << message;
  mjData* d = mj_makeData(m);
  EXPECT_EQ(m->nmesh, 7);
  robot::UrdfOptions uo;
  uo.base_link = "base_link";
  uo.tip_link = "tool0";
  uo.packages["example-robot-data/robots/ur_description"] = kUr10;
  const robot::Model model = robot::attach_tool(robot::load_urdf(kUr10 + "/urdf/ur10_robot.urdf", uo),
                                                robot::load_urdf(kTool), robot::VecX::Zero(2));
  robot::Data data = robot::make_data(model);
  const int tcp = mj_name2id(m, mjOBJ_BODY, "tcp");
  ASSERT_GE(tcp, 0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 5; ++trial) {
    robot::VecX q(6);
    for (int j = 0; j < 6; ++j) q(j) = u(rng);
    for (int j = 0; j < 6; ++j) d->qpos[m->jnt_qposadr[j]] = q(j);
    mj_forward(m, d);
    const Pose3 X = robot::forward_kinematics(model, data, q);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(d->xpos[3 * tcp + a], X.translation()(a), 1e-9);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(d->xmat[9 * tcp + 3 * a + b], X.linear()(a, b), 1e-9);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(RobotMjcfMesh, ABranchingArmNeedsItsTipLink) {
  RobotMjcfOptions o = ur10_options();
  o.tip_link.clear();
  EXPECT_THROW(robot_mjcf(slurp(kUr10 + "/urdf/ur10_robot.urdf"), slurp(kTool), Pose3::Identity(), o), Error);
  o = ur10_options();
  o.packages.clear();  // the collision meshes cannot be found
  EXPECT_THROW(robot_mjcf(slurp(kUr10 + "/urdf/ur10_robot.urdf"), slurp(kTool), Pose3::Identity(), o), Error);
}

}  // namespace
}  // namespace robopack::sim
