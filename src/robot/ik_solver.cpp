#include "robopack/robot/ik_solver.hpp"

#include "robopack/core/error.hpp"

namespace robopack::robot {

std::string_view to_string(IkSolver s) {
  switch (s) {
    case IkSolver::Auto: return "auto";
    case IkSolver::Srs: return "srs";
    case IkSolver::Ur: return "ur";
    case IkSolver::Numeric: return "numeric";
  }
  return "?";
}

IkSolver ik_solver_from_string(const std::string& name) {
  for (const IkSolver s : {IkSolver::Auto, IkSolver::Srs, IkSolver::Ur, IkSolver::Numeric}) {
    if (name == to_string(s)) return s;
  }
  throw Error("unknown IK solver '" + name + "': one of auto, srs, ur, numeric");
}

}  // namespace robopack::robot
