#include "robopack/io/plan_json.hpp"
