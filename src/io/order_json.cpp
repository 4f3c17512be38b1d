#include "robopack/io/order_json.hpp"
