// robopack as a library: read an order, plan it, measure the plan, print (docs/build.md).
// Usage: robopack_api_example ORDER.json
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " ORDER.json\n";
    return 1;
  }
  try {
    const robopack::Order order = robopack::io::read_order_file(argv[1]);  // SI units inside
    const robopack::Plan plan = robopack::arrange::plan_robopack(order, {});
    const robopack::arrange::Metrics m = robopack::arrange::evaluate(order, plan);
    std::printf("%s: packed %d of %d items, utilization %.1f %%, COG height %.1f mm, %s\n",
                order.name.c_str(), m.items_packed, m.items_total, 100.0 * m.utilization,
                1000.0 * m.cog_height, m.valid(order) ? "valid" : "not valid");
    for (const int i : plan.sequence) {
      const robopack::Vec3 c = plan.box(order, i).centre();
      std::printf("  %-18s at (%.0f, %.0f, %.0f) mm\n", order.items[static_cast<std::size_t>(i)].id.c_str(),
                  1000 * c.x(), 1000 * c.y(), 1000 * c.z());
    }
    return m.items_packed == m.items_total ? 0 : 2;
  } catch (const robopack::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
