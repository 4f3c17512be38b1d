// Fuzz target: the plan reader (io::parse_plan against the paper's order), then the metrics of
// an accepted plan, which must all be finite numbers.
#include "fuzz_common.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/io/plan_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  const Order& order = fuzz::order("examples/paper/order.json");
  Plan plan;
  try {
    plan = io::parse_plan(io::parse_json_text(fuzz::text(data, size), "fuzz"), order, "fuzz");
  } catch (const Error&) {
    return 0;
  }
  const arrange::Metrics m = arrange::evaluate(order, plan);
  nlohmann::json j = io::metrics_to_json(order, m);
  j.erase("items");  // per-item support ratios of unpacked items aside
  fuzz::expect_finite(j, "metrics");
  (void)io::plan_digest(order, plan);
  try {
    io::parse_plan(io::plan_to_json(order, plan), order, "round trip");
  } catch (const Error& e) {
    fuzz::broken(std::string("an accepted plan, written back, is refused: ") + e.what());
  }
  return 0;
}
