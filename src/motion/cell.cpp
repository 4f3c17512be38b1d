#include "robopack/motion/cell.hpp"

#include "robopack/core/error.hpp"

#include <sstream>

namespace robopack::motion {

robot::UrdfOptions urdf_options(const Cell& cell, bool tool, std::vector<std::string>* warnings) {
  robot::UrdfOptions o;
  if (!tool) {
    o.base_link = cell.base_link;
    o.tip_link = cell.tip_link;
  }
  o.packages = cell.packages;
  o.warnings = warnings;
  return o;
}

namespace {

// The IK of the arm + tool model, with the cell's field named in an error.
robot::ArmIk cell_ik(const robot::Model& model, robot::IkSolver solver) {
  try {
    return robot::make_arm_ik(model, solver);
  } catch (const Error& e) {
    throw Error(std::string("cell: robot.ik: \"") + std::string(robot::to_string(solver)) + "\" does not fit: " + e.what());
  }
}

}  // namespace

RobotCell load_robot_cell(const Cell& cell) {
  RobotCell out;
  out.cell = cell;
  out.arm = robot::load_urdf(cell.robot_urdf, urdf_options(cell, false, &out.warnings));
  out.tool = robot::load_urdf(cell.tool_urdf, urdf_options(cell, true, &out.warnings));
  if (out.arm.nq() < 6 || out.arm.nq() > 7) {
    throw Error("cell: robot.urdf: the chain " + out.arm.links.front().name + " .. " + out.arm.tip_name + " has " +
                std::to_string(out.arm.nq()) + " moving joints; robopack plans for arms of 6 or 7");
  }
  out.q_tool = VecX::Zero(out.tool.nq());
  out.model = robot::attach_tool(out.arm, out.tool, out.q_tool);
  out.ik = cell_ik(out.model, cell.ik);
  if (out.ik.solver == robot::IkSolver::Srs) out.kin = out.ik.srs;
  for (int k = 0; k < out.tool.nq(); ++k)
    if (out.tool.joints[k].name == kCupPitchJoint) out.cup_pitch = k;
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
  if (!out.cell.rack.cups.empty()) {
    if (out.cell.rack.q.size() != out.model.nq())
      throw Error("cell: tool_rack.q_deg: has " + std::to_string(out.cell.rack.q.size()) + " values, the robot has " +
                  std::to_string(out.model.nq()) + " joints");
    if (!out.model.within_limits(out.cell.rack.q)) {
      std::ostringstream s;
      s << "cell: tool_rack.q_deg: outside the joint limits: " << out.cell.rack.q.transpose();
      throw Error(s.str());
    }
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

RobotCell with_tool_joints(const RobotCell& cell, const VecX& q_tool) {
  if (q_tool.size() != cell.tool.nq()) {
    throw Error("tool joints: " + std::to_string(q_tool.size()) + " values, the tool '" + cell.tool.name + "' has " +
                std::to_string(cell.tool.nq()) + " joints");
  }
  if (!cell.tool.within_limits(q_tool, 1e-9)) {
    std::ostringstream s;
    s << "tool joints: " << q_tool.transpose() << " outside the tool's joint limits";
    throw Error(s.str());
  }
  RobotCell out = cell;
  out.q_tool = q_tool;
  out.model = robot::attach_tool(cell.arm, cell.tool, q_tool);
  out.ik = cell_ik(out.model, cell.ik.solver);
  if (out.ik.solver == robot::IkSolver::Srs) out.kin = out.ik.srs;
  return out;
}

VecX side_grasp_tool_joints(const RobotCell& cell) {
  if (cell.cup_pitch < 0) return {};
  VecX q = cell.q_tool;
  q(cell.cup_pitch) = cell.tool.joints[cell.cup_pitch].upper;
  return q;
}

}  // namespace robopack::motion
