// Fuzz target: the order reader (io::parse_json_text + io::parse_order). A refused input is a
// robopack::Error; an accepted order is written back and must be read again unchanged.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  Order o;
  try {
    o = io::parse_order(io::parse_json_text(fuzz::text(data, size), "fuzz"), "fuzz");
  } catch (const Error&) {
    return 0;
  }
  const nlohmann::json j = io::order_to_json(o);
  fuzz::expect_finite(j["container"], "order_to_json container");
  try {
    const Order back = io::parse_order(io::parse_json_text(j.dump(), "round trip"), "round trip");
    if (back.items.size() != o.items.size()) fuzz::broken("round trip changed the item count");
  } catch (const Error& e) {
    fuzz::broken(std::string("an accepted order, written back, is refused: ") + e.what());
  }
  return 0;
}
