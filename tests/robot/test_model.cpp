#include "robopack/core/error.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace robopack::robot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Model iiwa() { return load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf"); }
Model tool() { return load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf"); }

TEST(Model, LoadsTheIiwaWithItsPublishedData) {
  const Model m = iiwa();
  ASSERT_EQ(m.nq(), 7);
  ASSERT_EQ(m.links.size(), 8U);
  EXPECT_EQ(m.joints[0].name, "iiwa_joint_1");
  EXPECT_EQ(m.tip_name, "iiwa_link_ee");
  const double pos[7] = {170, 120, 170, 120, 170, 120, 175};
  const double vel[7] = {85, 85, 100, 75, 130, 135, 135};
  const double eff[7] = {320, 320, 176, 176, 110, 40, 40};
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(m.joints[k].upper, pos[k] * kDeg, 1e-6) << k;
    EXPECT_NEAR(m.joints[k].lower, -pos[k] * kDeg, 1e-6) << k;
    EXPECT_NEAR(m.joints[k].velocity, vel[k] * kDeg, 1e-6) << k;
    EXPECT_DOUBLE_EQ(m.joints[k].effort, eff[k]) << k;
  }
  EXPECT_TRUE(m.joints[3].axis.isApprox(Vec3(0, -1, 0)));
  double mass = 0;
  for (const Link& l : m.links) {
    mass += l.mass;
    EXPECT_FALSE(l.shapes.empty()) << l.name;
  }
  EXPECT_NEAR(mass, 5 + 5.76 + 6.35 + 3.5 + 3.5 + 3.5 + 1.8 + 1.2, 1e-9);
}

TEST(Kinematics, ForwardKinematicsMatchesHandValues) {
  const Model m = iiwa();
  Data d = make_data(m);
  VecX q = VecX::Zero(7);
  // Straight up: the offsets add up to 1.306 m.
  EXPECT_TRUE(forward_kinematics(m, d, q).translation().isApprox(Vec3(0, 0, 1.306), 1e-12));
  // Joint 2 at +90° (axis y) lays the arm along +x from the shoulder at 0.36 m.
  q(1) = 90 * kDeg;
  EXPECT_TRUE(forward_kinematics(m, d, q).translation().isApprox(Vec3(0.946, 0, 0.36), 1e-12));
  EXPECT_TRUE(d.X_base_tip.linear().col(2).isApprox(Vec3(1, 0, 0), 1e-12));
  // And joint 1 at +90° turns that onto +y.
  q(0) = 90 * kDeg;
  EXPECT_TRUE(forward_kinematics(m, d, q).translation().isApprox(Vec3(0, 0.946, 0.36), 1e-12));
  // Joint 4 at +90° (axis −y) bends the forearm (0.4 + 0.126 m) towards −x at the elbow (0.78 m).
  q.setZero();
  q(3) = 90 * kDeg;
  const Pose& X = forward_kinematics(m, d, q);
  EXPECT_TRUE(X.translation().isApprox(Vec3(-0.526, 0, 0.78), 1e-12));
  EXPECT_TRUE(d.X_base_link[4].translation().isApprox(Vec3(0, 0, 0.78), 1e-12));
}

TEST(Kinematics, ToolAddsItsLengthAndShapes) {
  const Model arm = iiwa();
  const Model t = tool();
  EXPECT_EQ(t.nq(), 2);  // cup_joint (about the tool axis), cup_pitch_joint (the cup's direction)
  EXPECT_EQ(t.joint_index("cup_pitch_joint"), 1);
  EXPECT_THROW(t.joint_index("nope"), Error);
  EXPECT_EQ(t.tip_name, "tcp");
  const Model m = attach_tool(arm, t, VecX::Zero(2));
  EXPECT_EQ(m.nq(), 7);
  EXPECT_EQ(m.links.back().shapes.size(), arm.links.back().shapes.size() + 4);
  Data d = make_data(m);
  EXPECT_TRUE(forward_kinematics(m, d, VecX::Zero(7)).translation().isApprox(Vec3(0, 0, 1.696), 1e-12));
  EXPECT_THROW(attach_tool(arm, t, VecX::Zero(3)), Error);
  // The cup turned sideways: the lip 0.36 m below the housing's joint plus 0.03 m out along the
  // tube frame's -y, the cup axis along -y; the shapes follow.
  const Model side = attach_tool(arm, t, Eigen::Vector2d(0.0, std::numbers::pi / 2));
  Data ds = make_data(side);
  const Pose X = forward_kinematics(side, ds, VecX::Zero(7));
  EXPECT_TRUE(X.translation().isApprox(Vec3(0, -0.03, 1.306 + 0.36), 1e-9)) << X.translation().transpose();
  EXPECT_TRUE(X.linear().col(2).isApprox(Vec3(0, -1, 0), 1e-9));
  const Shape& cup = side.links.back().shapes.back();
  EXPECT_EQ(cup.name, "cup");
  EXPECT_NEAR((cup.X_link_shape.translation() - m.links.back().shapes.back().X_link_shape.translation()).norm(),
              0.015 * std::sqrt(2.0), 1e-9);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  const Model m = attach_tool(iiwa(), tool(), VecX::Zero(2));
  Data d = make_data(m);
  Data d2 = make_data(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    VecX q(7);
    for (int k = 0; k < 7; ++k) q(k) = u(rng);
    const Pose X0 = forward_kinematics(m, d, q);
    compute_jacobian(m, d);
    const double h = 1e-7;
    for (int k = 0; k < 7; ++k) {
      VecX qh = q;
      qh(k) += h;
      const Pose X1 = forward_kinematics(m, d2, qh);
      const Eigen::Matrix<double, 6, 1> fd = pose_error(X0, X1) / h;
      EXPECT_TRUE(fd.isApprox(d.J.col(k), 1e-5)) << "joint " << k << "\n" << fd.transpose() << "\n"
                                                  << d.J.col(k).transpose();
    }
  }
}

TEST(Model, BadUrdfThrowsNamingTheProblem) {
  EXPECT_THROW(parse_urdf("<robot"), Error);
  const std::string prismatic =
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='slide' type='prismatic'><parent link='a'/><child link='b'/>"
      "<axis xyz='1 0 0'/><limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>";
  try {
    parse_urdf(prismatic);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("slide"), std::string::npos) << e.what();
  }
  try {
    load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf", "", "no_such_link");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_urdf("/nonexistent.urdf"), Error);
}

TEST(Model, LimitsCheck) {
  const Model m = iiwa();
  VecX q = VecX::Zero(7);
  EXPECT_TRUE(m.within_limits(q));
  q(3) = 121 * kDeg;
  EXPECT_FALSE(m.within_limits(q));
  EXPECT_FALSE(m.within_limits(VecX::Zero(6)));
  EXPECT_EQ(m.link_index("iiwa_link_3"), 3);
  EXPECT_THROW(m.link_index("nope"), Error);
}

}  // namespace
}  // namespace robopack::robot
