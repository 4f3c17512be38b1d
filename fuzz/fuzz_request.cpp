// Fuzz target: the service's request reader (serve/requests.hpp), as its routes use it: the
// input's first line is a query string ("seed=2&clearance=0.001", split at & and =), the rest
// the body. POST /v1/plan reads the query's or the body's plan options and the order; POST
// /v1/jobs the order and the job's options. A refused request is a BadRequest of code 400 or
// 413 with a message; nothing else may escape (the route would answer 500).
#include "fuzz_common.hpp"

#include "robopack/serve/requests.hpp"

#include <map>
#include <string>

namespace {

std::multimap<std::string, std::string> query_of(const std::string& line) {
  std::multimap<std::string, std::string> q;
  std::size_t start = 0;
  while (start <= line.size()) {
    const std::size_t end = std::min(line.find('&', start), line.size());
    const std::string pair = line.substr(start, end - start);
    const std::size_t eq = pair.find('=');
    if (!pair.empty()) q.emplace(pair.substr(0, eq), eq == std::string::npos ? "" : pair.substr(eq + 1));
    start = end + 1;
  }
  return q;
}

template <class F>
void refused_cleanly(F&& read) {
  try {
    read();
  } catch (const robopack::serve::BadRequest& e) {
    if (e.code() != 400 && e.code() != 413) robopack::fuzz::broken("a refusal with code " + std::to_string(e.code()));
    if (std::string(e.what()).empty()) robopack::fuzz::broken("a refusal without a message");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robopack;
  using namespace robopack::serve;
  const std::string input = fuzz::text(data, size);
  const std::size_t nl = input.find('\n');
  const std::string query_line = input.substr(0, nl);
  const std::string body_text = nl == std::string::npos ? std::string() : input.substr(nl + 1);
  RequestLimits limits;
  limits.max_items = 200;
  refused_cleanly([&] {
    const nlohmann::json query = query_to_json(query_of(query_line));
    (void)read_plan_options(query, "query", limits);
  });
  refused_cleanly([&] {
    const nlohmann::json body = parse_body(body_text);
    if (body.contains("options")) {
      const pack::PlanOptions plan = [&] {
        try {
          return read_plan_options(body["options"], "options", limits);
        } catch (const BadRequest&) {
          return pack::PlanOptions{};
        }
      }();
      plan.validate();  // an accepted set of options is valid
      refused_cleanly([&] { read_pack_options(body["options"], "options", limits).validate(); });
    }
    const Order order = read_order(body.contains("order") ? body["order"] : body, body.contains("order") ? "order" : "",
                                   limits);
    if (order.items.empty() || static_cast<int>(order.items.size()) > limits.max_items)
      fuzz::broken("an accepted order with " + std::to_string(order.items.size()) + " items");
  });
  return 0;
}
