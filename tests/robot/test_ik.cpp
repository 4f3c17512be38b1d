#include "robopack/core/error.hpp"
#include "robopack/robot/dls_ik.hpp"
#include "robopack/robot/kinematics.hpp"
#include "robopack/robot/srs_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace robopack::robot {
namespace {

Model arm_with_tool() {
  return attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf"),
                     load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf"), VecX::Zero(2));
}

VecX random_q(const Model& m, std::mt19937_64& rng) {
  VecX q(m.nq());
  for (int k = 0; k < m.nq(); ++k) {
    q(k) = std::uniform_real_distribution<double>(m.joints[k].lower, m.joints[k].upper)(rng);
  }
  return q;
}

bool same_pose(const Pose& a, const Pose& b, double tol) {
  const auto e = pose_error(a, b);
  return e.head<3>().norm() < tol && e.tail<3>().norm() < tol;
}

TEST(SrsIk, StructureOfTheIiwa) {
  const SrsKinematics kin = make_srs_kinematics(arm_with_tool());
  EXPECT_NEAR(kin.d_bs, 0.36, 1e-12);
  EXPECT_NEAR(kin.d_se, 0.42, 1e-12);
  EXPECT_NEAR(kin.d_ew, 0.40, 1e-12);
  EXPECT_NEAR(kin.d_w7, 0.081, 1e-12);
  EXPECT_NEAR(kin.X_7_tip.translation().z(), 0.045 + 0.39, 1e-12);
  EXPECT_EQ(kin.sign[3], -1.0);
  EXPECT_EQ(kin.sign[1], 1.0);
  // A 1-joint tool is not an S-R-S arm.
  EXPECT_THROW(make_srs_kinematics(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf")), Error);
}

TEST(SrsIk, EveryBranchAtTheArmAngleReproducesThePose) {
  const Model m = arm_with_tool();
  const SrsKinematics kin = make_srs_kinematics(m);
  Data d = make_data(m);
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const VecX q = random_q(m, rng);
    const Pose X = forward_kinematics(m, d, q);
    const double psi = arm_angle(kin, q);
    std::array<std::array<double, 7>, 8> sol{};
    std::array<bool, 8> valid{};
    srs_ik_at_arm_angle(kin, X, psi, sol, valid, -10.0);  // no limits: every branch
    bool found_q = false;
    for (int b = 0; b < 8; ++b) {
      ASSERT_TRUE(valid[b]);
      const VecX qb = Eigen::Map<const VecX>(sol[b].data(), 7);
      EXPECT_TRUE(same_pose(forward_kinematics(m, d, qb), X, 1e-9)) << "trial " << trial << " branch " << b;
      EXPECT_NEAR(std::remainder(arm_angle(kin, qb) - psi, 2 * std::numbers::pi), 0.0, 1e-6);
      if ((qb - q).norm() < 1e-7) found_q = true;
    }
    EXPECT_TRUE(found_q) << "trial " << trial;
  }
}

TEST(SrsIk, RoundTripsOnRandomReachablePoses) {
  const Model m = arm_with_tool();
  const SrsKinematics kin = make_srs_kinematics(m);
  Data d = make_data(m);
  std::mt19937_64 rng(1);
  int solved = 0;
  const int n = 1000;
  VecX q_ik(7);
  for (int trial = 0; trial < n; ++trial) {
    const Pose X = forward_kinematics(m, d, random_q(m, rng));
    if (!srs_ik(kin, X, VecX::Zero(7), q_ik)) continue;
    ++solved;
    EXPECT_TRUE(m.within_limits(q_ik));
    EXPECT_TRUE(same_pose(forward_kinematics(m, d, q_ik), X, 1e-9));
  }
  EXPECT_GE(solved, n * 995 / 1000);
}

TEST(SrsIk, SeedNearTheAnswerReturnsIt) {
  const Model m = arm_with_tool();
  const SrsKinematics kin = make_srs_kinematics(m);
  Data d = make_data(m);
  std::mt19937_64 rng(3);
  VecX q_ik(7);
  for (int trial = 0; trial < 100; ++trial) {
    VecX q = random_q(m, rng) * 0.8;  // away from the limits
    const Pose X = forward_kinematics(m, d, q);
    ASSERT_TRUE(srs_ik(kin, X, q, q_ik));
    EXPECT_LT((q_ik - q).norm(), 1e-7);
  }
}

TEST(SrsIk, OutOfReachFails) {
  const Model m = arm_with_tool();
  const SrsKinematics kin = make_srs_kinematics(m);
  Pose X = Pose::Identity();
  X.translation() = Vec3(2.0, 0, 0.36);
  VecX q(7);
  EXPECT_FALSE(srs_ik(kin, X, VecX::Zero(7), q));
  EXPECT_THROW(srs_ik(kin, X, VecX::Zero(6), q), Error);
}

TEST(DlsIk, SolvesMostRandomPosesWithinLimits) {
  const Model m = arm_with_tool();
  Data d = make_data(m);
  DlsIkWorkspace ws = make_dls_workspace(m, 11);
  std::mt19937_64 rng(5);
  int solved = 0;
  const int n = 100;
  VecX q_ik(7);
  for (int trial = 0; trial < n; ++trial) {
    const Pose X = forward_kinematics(m, d, random_q(m, rng));
    if (!dls_ik(m, ws, X, VecX::Zero(7), q_ik)) continue;
    ++solved;
    EXPECT_TRUE(m.within_limits(q_ik));
    EXPECT_TRUE(same_pose(forward_kinematics(m, d, q_ik), X, 2e-4));
  }
  EXPECT_GE(solved, 90);
}

}  // namespace
}  // namespace robopack::robot
