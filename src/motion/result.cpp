#include "robopack/motion/planner.hpp"

namespace robopack::motion {

Status status_of(const MotionResult& result) { return status_of_count(result.succeeded, result.attempted); }

}  // namespace robopack::motion
