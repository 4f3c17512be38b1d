#include "robopack/arrange/metrics.hpp"
