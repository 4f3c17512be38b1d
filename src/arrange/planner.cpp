#include "robopack/arrange/planner.hpp"
