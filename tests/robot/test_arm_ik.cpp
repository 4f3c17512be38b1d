// IK for any 6- or 7-joint arm (issue 27): the closed-form UR solver and the general numerical
// solver, successes counted on seeded random reachable poses (FK of random joint vectors).
#include "robopack/core/error.hpp"
#include "robopack/robot/arm_ik.hpp"
#include "robopack/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace robopack::robot {
namespace {

Model tool() { return load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/suction_tool.urdf"); }

Model ur10_with_tool() {
  UrdfOptions o;
  o.base_link = "base_link";
  o.tip_link = "tool0";
  o.packages["example-robot-data/robots/ur_description"] = ROBOPACK_SOURCE_DIR "/data/robots/ur10";
  return attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/ur10/urdf/ur10_robot.urdf", o), tool(),
                     VecX::Zero(2));
}

Model iiwa_with_tool() {
  return attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/iiwa14.urdf"), tool(), VecX::Zero(2));
}

VecX random_q(const Model& m, std::mt19937_64& rng) {
  VecX q(m.nq());
  for (int k = 0; k < m.nq(); ++k) q(k) = std::uniform_real_distribution<double>(m.joints[k].lower, m.joints[k].upper)(rng);
  return q;
}

// Solutions within limits reproducing the pose, out of `n` random poses.
int count_solved(const Model& m, const ArmIk& ik, int n, std::uint64_t seed) {
  Data d = make_data(m);
  std::mt19937_64 rng(seed);
  const VecX zero = VecX::Zero(m.nq());
  VecX q;
  int ok = 0;
  for (int i = 0; i < n; ++i) {
    const Pose X = forward_kinematics(m, d, random_q(m, rng));
    if (!ik.solve(X, zero, q)) continue;
    const auto e = pose_error(forward_kinematics(m, d, q), X);
    ok += (m.within_limits(q) && e.head<3>().norm() < 1e-4 && e.tail<3>().norm() < 1e-3) ? 1 : 0;
  }
  return ok;
}

TEST(ArmIk, AutoPicksTheSolverTheStructureAllows) {
  EXPECT_EQ(make_arm_ik(iiwa_with_tool()).solver, IkSolver::Srs);
  const ArmIk ur = make_arm_ik(ur10_with_tool());
  EXPECT_EQ(ur.solver, IkSolver::Ur);
  EXPECT_THROW(make_arm_ik(ur10_with_tool(), IkSolver::Srs), Error);
  EXPECT_THROW(make_arm_ik(iiwa_with_tool(), IkSolver::Ur), Error);
  EXPECT_EQ(make_arm_ik(ur10_with_tool(), IkSolver::Numeric).solver, IkSolver::Numeric);
  EXPECT_EQ(ik_solver_from_string("ur"), IkSolver::Ur);
  EXPECT_THROW(ik_solver_from_string("kdl"), Error);
}

TEST(UrIk, EveryBranchReproducesThePoseAndOneIsTheSampledConfiguration) {
  const Model m = ur10_with_tool();
  const UrKinematics kin = make_ur_kinematics(m);
  Data d = make_data(m);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const VecX q0 = random_q(m, rng);
    const Pose X = forward_kinematics(m, d, q0);
    IkSolutions sol{};
    IkValid valid{};
    const int n = ur_ik_all(kin, X, q0.data(), sol, valid);
    ASSERT_GE(n, 1) << trial;
    bool found = false;
    for (int b = 0; b < 8; ++b) {
      if (!valid[static_cast<std::size_t>(b)]) continue;
      VecX q(6);
      for (int k = 0; k < 6; ++k) q(k) = sol[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
      const auto e = pose_error(forward_kinematics(m, d, q), X);
      EXPECT_LT(e.norm(), 1e-6) << trial << " branch " << b;
      found = found || (q - q0).cwiseAbs().maxCoeff() < 1e-6;
    }
    EXPECT_TRUE(found) << trial;
  }
}

TEST(UrIk, SolvesAtLeast9999Of10000RandomPoses) {
  const Model m = ur10_with_tool();
  EXPECT_GE(count_solved(m, make_arm_ik(m, IkSolver::Ur), 10000, 2026), 9999);
}

TEST(NumericIk, SolvesAtLeast995PerMilleOnTheUr10AndTheIiwa) {
  const Model ur = ur10_with_tool();
  EXPECT_GE(count_solved(ur, make_arm_ik(ur, IkSolver::Numeric), 2000, 2026), 1990);
  const Model iiwa = iiwa_with_tool();
  EXPECT_GE(count_solved(iiwa, make_arm_ik(iiwa, IkSolver::Numeric), 2000, 2026), 1990);
}

TEST(NumericIk, SolvesAtLeast995PerMilleOnTheSphericalWristArm) {
  // The third arm: neither S-R-S nor UR, so Auto takes the numerical solver.
  const Model kr = attach_tool(load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/kr16/kr16_spherical_wrist.urdf", "base_link",
                                         "tool0"),
                               tool(), VecX::Zero(2));
  const ArmIk ik = make_arm_ik(kr);
  EXPECT_EQ(ik.solver, IkSolver::Numeric);
  EXPECT_NE(ik.why_numeric.find("not parallel"), std::string::npos) << ik.why_numeric;
  EXPECT_GE(count_solved(kr, ik, 2000, 2026), 1990);
}

TEST(NumericIk, SameArgumentsSameAnswer) {
  const Model m = iiwa_with_tool();
  const ArmIk ik = make_arm_ik(m, IkSolver::Numeric);
  Data d = make_data(m);
  std::mt19937_64 rng(3);
  const Pose X = forward_kinematics(m, d, random_q(m, rng));
  VecX a, b;
  ASSERT_TRUE(ik.solve(X, VecX::Zero(7), a));
  ASSERT_TRUE(ik.solve(X, VecX::Zero(7), b));
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace robopack::robot
