#include "robopack/motion/cell.hpp"

#include "robopack/core/error.hpp"

#include <sstream>

namespace robopack::motion {

RobotCell load_robot_cell(const Cell& cell) {
  RobotCell out;
  out.cell = cell;
  const robot::Model arm = robot::load_urdf(cell.robot_urdf);
  const robot::Model tool = robot::load_urdf(cell.tool_urdf);
  out.model = robot::attach_tool(arm, tool, VecX::Zero(tool.nq()));
  out.kin = robot::make_srs_kinematics(out.model);
  if (out.cell.home.size() == 0) out.cell.home = VecX::Zero(out.model.nq());
  if (out.cell.home.size() != out.model.nq()) {
    throw Error("cell: robot.home: has " + std::to_string(out.cell.home.size()) + " values, the robot has " +
                std::to_string(out.model.nq()) + " joints");
  }
  if (!out.model.within_limits(out.cell.home)) {
    std::ostringstream s;
    s << "cell: robot.home: outside the joint limits: " << out.cell.home.transpose();
    throw Error(s.str());
  }
  const auto z_up = [](const Pose& X, const char* field) {
    if (!X.linear().col(2).isApprox(Vec3::UnitZ(), 1e-9)) {
      throw Error(std::string("cell: ") + field + ": its z axis must point up (only a rotation about z is allowed)");
    }
  };
  z_up(cell.X_world_container, "container.pose");
  z_up(cell.X_world_pick, "pick_station.pose");
  return out;
}

}  // namespace robopack::motion
