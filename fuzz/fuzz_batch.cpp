// Fuzz target: the batch line reader (io::jsonl_lines, then each line as an order, as
// `robopack batch` reads them): a bad line is that line's robopack::Error.
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  std::vector<io::NumberedLine> lines;
  try {
    lines = io::jsonl_lines(fuzz::text(data, size), "fuzz");
  } catch (const Error&) {
    return 0;
  }
  std::size_t last = 0;
  for (const io::NumberedLine& l : lines) {
    if (l.number <= last) fuzz::broken("line numbers do not increase");
    last = l.number;
    try {
      (void)io::parse_order(io::parse_json_text(l.text, "fuzz:" + std::to_string(l.number)), "fuzz");
    } catch (const Error&) {
    }
  }
  return 0;
}
