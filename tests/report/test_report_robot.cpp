// The arm in the report: link shapes and link poses along a trajectory, by forward
// kinematics, in the container frame.
#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/report_robot.hpp"
#include "robopack/robot/kinematics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cmath>

using nlohmann::json;
using namespace robopack;

namespace {

const motion::RobotCell& cell() {
  static const motion::RobotCell c =
      motion::load_robot_cell(io::read_cell_file(io::default_cell_path()));
  return c;
}

json q_json(const robot::VecX& q) {
  json a = json::array();
  for (int i = 0; i < q.size(); ++i) a.push_back(q[i]);
  return a;
}

}  // namespace

TEST(RobotAnimation, SamplesLinkPosesByForwardKinematics) {
  const motion::RobotCell& c = cell();
  const robot::VecX q0 = c.cell.home;
  robot::VecX q1 = q0;
  q1[0] += 0.2;
  const json traj = {
      {"items",
       {{{"id", "a"}, {"trajectory", {{"t", {0.0, 0.25}}, {"q", {q_json(q0), q_json(q1)}}}}},
        {{"id", "b"}, {"status", "unreachable"}}}}};
  const json r = io::robot_animation_json(c, traj, 0.1);
  ASSERT_EQ(r["links"].size(), c.model.links.size());
  ASSERT_EQ(r["items"].size(), 1U);  // "b" has no trajectory
  const json& a = r["items"][0];
  EXPECT_EQ(a["id"], "a");
  EXPECT_DOUBLE_EQ(a["duration_s"].get<double>(), 0.25);
  // Samples at 0, 0.1, 0.2 and the last point at 0.25.
  ASSERT_EQ(a["frames"].size(), 4U);
  // Frame 1 (t = 0.1) is q0 + 0.4 (q1 - q0); compare with forward kinematics.
  robot::Data d = robot::make_data(c.model);
  robot::forward_kinematics(c.model, d, q0 + 0.4 * (q1 - q0));
  const robot::Pose X_cb = c.cell.X_world_container.inverse() * c.cell.X_world_base;
  for (std::size_t k = 0; k < c.model.links.size(); ++k) {
    const json& p = a["frames"][1][k];
    ASSERT_EQ(p.size(), 7U);
    const Eigen::Vector3d want = (X_cb * d.X_base_link[k]).translation();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i].get<double>(), want[i], 1e-4) << "link " << k;
    const Eigen::Vector4d qv(p[3].get<double>(), p[4].get<double>(), p[5].get<double>(),
                             p[6].get<double>());
    const double qn = qv.norm();
    EXPECT_NEAR(qn, 1.0, 1e-3);
  }
  // The base does not move; the last link does.
  EXPECT_EQ(a["frames"][0][0], a["frames"][3][0]);
  EXPECT_NE(a["frames"][0].back(), a["frames"][3].back());
}

TEST(RobotAnimation, NamesTheBadField) {
  const motion::RobotCell& c = cell();
  const json traj = {
      {"items", {{{"id", "a"}, {"trajectory", {{"t", {0.0}}, {"q", {{0.1, 0.2}}}}}}}}};
  try {
    (void)io::robot_animation_json(c, traj);
    FAIL() << "a 2-joint configuration for a 7-joint arm was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("items[0].trajectory.q[0]"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)io::robot_animation_json(c, json::object(), 0.0), Error);
}
