#include "robopack/core/error.hpp"
#include "robopack/motion/timing.hpp"

#include <gtest/gtest.h>

#include <random>

namespace robopack::motion {
namespace {

VecX v1(double a) { return VecX::Constant(1, a); }

TEST(Timing, TrapezoidHandValues) {
  // 1 rad at v = 1 rad/s, a = 2 rad/s²: 0.5 s up, 0.5 s cruise (0.5 rad), 0.5 s down.
  std::vector<TrajectoryPoint> out;
  const double T = time_parameterize({v1(0), v1(1)}, v1(1), v1(2), true, 0.0, 0.01, out);
  EXPECT_NEAR(T, 1.5, 1e-12);
  EXPECT_NEAR(out.back().t, 1.5, 1e-12);
  EXPECT_NEAR(out.back().q(0), 1.0, 1e-12);
  EXPECT_NEAR(out.back().qd(0), 0.0, 1e-12);
  for (const auto& p : out) EXPECT_LE(p.qd(0), 1.0 + 1e-12);
  // At t = 0.25 s: s = ½ a t² = 0.0625, v = 0.5.
  EXPECT_NEAR(out[25].t, 0.25, 1e-12);
  EXPECT_NEAR(out[25].q(0), 0.0625, 1e-12);
  EXPECT_NEAR(out[25].qd(0), 0.5, 1e-12);
}

TEST(Timing, TriangleWhenShort) {
  // 0.1 rad at v = 1, a = 2: never reaches 1 rad/s; peak sqrt(S a) = sqrt(0.2), T = 2 sqrt(S/a).
  std::vector<TrajectoryPoint> out;
  const double T = time_parameterize({v1(0), v1(0.1)}, v1(1), v1(2), true, 2.0, 0.01, out);
  EXPECT_NEAR(T, 2 * std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(out.front().t, 2.0, 1e-12);
}

TEST(Timing, SynchronisedJointsRespectLimitsOnRandomPaths) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-2, 2);
  const VecX v = (VecX(3) << 1.0, 0.5, 2.0).finished();
  const VecX a = 2 * v;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<VecX> path;
    for (int i = 0; i < 5; ++i) path.push_back(VecX::NullaryExpr(3, [&] { return u(rng); }));
    for (const bool stop : {true, false}) {
      std::vector<TrajectoryPoint> out;
      time_parameterize(path, v, a, stop, 0.0, 0.02, out);
      EXPECT_TRUE(out.back().q.isApprox(path.back(), 1e-12));
      for (std::size_t k = 0; k < out.size(); ++k) {
        EXPECT_TRUE(((out[k].qd.cwiseAbs() - v).array() <= 1e-9).all());
        if (k > 0) {
          EXPECT_GT(out[k].t, out[k - 1].t);
        }
      }
    }
  }
}

TEST(Timing, ReversingJointSlowsAtTheVertex) {
  // Joint 1 reverses at the middle vertex. Without the vertex speed cap the one profile ran
  // through it at speed (joint 1 from +0.45 to -0.45 rad/s between two samples); with it,
  // no joint's sampled velocity changes by more than 2 a dt between two samples (the
  // acceleration within the piece plus the jump at the vertex, each at most a dt).
  const VecX v = VecX::Constant(2, 1.0), a = VecX::Constant(2, 2.0);
  const double dt = 0.02;
  std::vector<TrajectoryPoint> out;
  time_parameterize({VecX::Zero(2), (VecX(2) << 1.0, 0.5).finished(), (VecX(2) << 2.0, 0.0).finished()}, v, a,
                    false, 0.0, dt, out);
  double slowest = 1e9;
  for (std::size_t k = 1; k < out.size(); ++k) {
    EXPECT_LE((out[k].qd - out[k - 1].qd).cwiseAbs().maxCoeff(), 2 * 2.0 * dt + 1e-9) << "sample " << k;
    if (std::abs(out[k].q(0) - 1.0) < 0.05) slowest = std::min(slowest, std::abs(out[k].qd(0)) + std::abs(out[k].qd(1)));
  }
  EXPECT_LT(slowest, 0.25);  // near the vertex (cap a dt / |Δu| = 0.045 rad/s along the path; uncapped: 1.5)
  EXPECT_TRUE(out.back().q.isApprox((VecX(2) << 2.0, 0.0).finished(), 1e-12));
  // A straight polyline (collinear pieces) keeps its single trapezoid.
  std::vector<TrajectoryPoint> line, one;
  const double T1 = time_parameterize({v1(0), v1(0.3), v1(0.6), v1(1)}, v1(1), v1(2), false, 0.0, 0.01, line);
  const double T2 = time_parameterize({v1(0), v1(1)}, v1(1), v1(2), false, 0.0, 0.01, one);
  EXPECT_NEAR(T1, T2, 1e-12);
  EXPECT_NEAR(T1, 1.5, 1e-12);
}

TEST(Timing, VelocityChangesPerSampleAreBoundedOnRandomPaths) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const VecX v = (VecX(3) << 1.0, 0.5, 2.0).finished();
  const VecX a = 2 * v;
  const double dt = 0.02;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<VecX> path{VecX::Zero(3)};
    for (int i = 0; i < 40; ++i) path.push_back(path.back() + VecX::NullaryExpr(3, [&] { return u(rng); }));
    std::vector<TrajectoryPoint> out;
    time_parameterize(path, v, a, false, 0.0, dt, out);
    for (std::size_t k = 1; k < out.size(); ++k) {
      EXPECT_TRUE((((out[k].qd - out[k - 1].qd).cwiseAbs() - 2 * a * dt).array() <= 1e-9).all())
          << "trial " << trial << " sample " << k;
    }
  }
}

TEST(Timing, BadInputThrows) {
  std::vector<TrajectoryPoint> out;
  EXPECT_THROW(time_parameterize({}, v1(1), v1(1), true, 0, 0.01, out), Error);
  EXPECT_THROW(time_parameterize({v1(0)}, v1(0), v1(1), true, 0, 0.01, out), Error);
  EXPECT_THROW(time_parameterize({v1(0)}, v1(1), v1(1), true, 0, 0.0, out), Error);
}

}  // namespace
}  // namespace robopack::motion
