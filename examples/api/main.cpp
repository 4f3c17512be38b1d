// robopack as a library: read an order, plan it, measure the plan, print (docs/build.md).
// Usage: robopack_api_example ORDER.json
#include "robopack/robopack.hpp"

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " ORDER.json\n";
    return robopack::kExitError;
  }
  try {
    const robopack::Order order = robopack::read_order(argv[1]);  // SI units inside
    const robopack::Plan plan = robopack::plan(order);            // the CLI's defaults
    const robopack::Metrics m = robopack::evaluate(order, plan);
    const robopack::Status status = robopack::status_of(m);
    std::printf("%s: %s, packed %d of %d items, utilization %.1f %%, COG height %.1f mm\n",
                order.name.c_str(), std::string(robopack::to_string(status)).c_str(), m.items_packed,
                m.items_total, 100.0 * m.utilization, 1000.0 * m.cog_height);
    for (const int i : plan.sequence) {
      const robopack::Vec3 c = plan.box(order, i).centre();
      std::printf("  %-18s at (%.0f, %.0f, %.0f) mm\n", order.items[static_cast<std::size_t>(i)].id.c_str(),
                  1000 * c.x(), 1000 * c.y(), 1000 * c.z());
    }
    return robopack::exit_code(status);  // 0 ok, 2 partial, 3 failed
  } catch (const robopack::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return robopack::kExitError;
  }
}
