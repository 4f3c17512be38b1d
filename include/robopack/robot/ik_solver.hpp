#pragma once
/// @file
/// The IK solvers by name: what a cell file's `ik` field says (arm_ik.hpp builds them).

#include <string>
#include <string_view>

namespace robopack::robot {

/// The IK solvers.
enum class IkSolver { Auto, Srs, Ur, Numeric };

/// "auto", "srs", "ur", "numeric".
std::string_view to_string(IkSolver s);
/// The solver named `name` (to_string()'s names); throws robopack::Error listing them.
IkSolver ik_solver_from_string(const std::string& name);

}  // namespace robopack::robot
