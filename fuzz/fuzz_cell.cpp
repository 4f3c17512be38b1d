// Fuzz target: the cell reader (io::parse_cell; the URDFs it names are not loaded).
#include "fuzz_common.hpp"

#include "robopack/io/cell_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  try {
    const motion::Cell c = io::parse_cell(io::parse_json_text(fuzz::text(data, size), "fuzz"), "/nonexistent", "fuzz");
    if (!c.X_world_container.matrix().allFinite() || !c.X_world_pick.matrix().allFinite())
      fuzz::broken("a cell pose is not finite");
  } catch (const Error&) {
  }
  return 0;
}
