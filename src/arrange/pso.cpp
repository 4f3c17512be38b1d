#include "robopack/arrange/pso.hpp"
