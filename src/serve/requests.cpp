#include "robopack/serve/requests.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/limits.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/pack/plan.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

namespace robopack::serve {

namespace {

std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string type_name(const nlohmann::json& v) { return v.type_name(); }

double number(const nlohmann::json& v, const std::string& path, double lo, double hi) {
  if (!v.is_number()) throw BadRequest(400, path, "must be a number (got " + type_name(v) + ")");
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    throw BadRequest(400, path, "must be between " + nlohmann::json(lo).dump() + " and " + nlohmann::json(hi).dump() +
                                    " (got " + v.dump() + ")");
  return d;
}

long long integer(const nlohmann::json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number_integer() && !v.is_number_unsigned())
    throw BadRequest(400, path, "must be an integer (got " + v.dump() + ")");
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    throw BadRequest(400, path, "must be at most " + std::to_string(hi) + " (got " + v.dump() + ")");
  const long long k = v.get<long long>();
  if (k < lo || k > hi)
    throw BadRequest(400, path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
                                    v.dump() + ")");
  return k;
}

bool boolean(const nlohmann::json& v, const std::string& path) {
  if (!v.is_boolean()) throw BadRequest(400, path, "must be true or false (got " + v.dump() + ")");
  return v.get<bool>();
}

/// Apply one plan setting; false if `key` is not one.
bool plan_setting(pack::PlanOptions& s, const std::string& key, const nlohmann::json& v, const std::string& path,
                  const RequestLimits& limits) {
  if (key == "planner") {
    try {
      s.planner = pack::parse_planner(v.is_string() ? v.get<std::string>() : v.dump());
    } catch (const Error&) {
      throw BadRequest(400, path, "must be \"robopack\", \"pso\" or \"pso-compared\" (got " + v.dump() + ")");
    }
  } else if (key == "seed") {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      throw BadRequest(400, path, "must be an integer >= 0 (got " + v.dump() + ")");
    s.seed = v.get<std::uint64_t>();
  } else if (key == "clearance") {
    s.clearance = number(v, path, 0, 0.0999);
  } else if (key == "tip_acceleration") {
    s.tip_acceleration = number(v, path, 0, 50);
  } else if (key == "min_support") {
    s.min_support = number(v, path, 0, 1);
  } else if (key == "cup_diameter") {
    s.cup_diameter = number(v, path, 0, 1);
  } else if (key == "max_suction_load") {
    s.max_suction_load = number(v, path, 1e-9, 1);
  } else if (key == "brace") {
    s.brace = boolean(v, path);
  } else if (key == "time_limit_s") {
    s.time_limit_s = number(v, path, 1e-3, limits.max_plan_time_s);
  } else if (key == "particles") {
    s.particles = static_cast<int>(integer(v, path, 1, 1000));
  } else if (key == "iterations") {
    s.iterations = static_cast<int>(integer(v, path, 1, 100000));
  } else {
    return false;
  }
  return true;
}

void check_planner_options(const pack::PlanOptions& s, const std::string& path) {
  if (s.planner == pack::Planner::robopack && (s.particles || s.iterations))
    throw BadRequest(400, child(path, s.particles ? "particles" : "iterations"), "applies to the PSO planners only");
  try {
    s.validate();
  } catch (const Error& e) {
    throw BadRequest(400, path, e.what());
  }
}

}  // namespace

nlohmann::json parse_body(const std::string& text) {
  // The files' reader: malformed JSON with its line and column, a number beyond a double's
  // range, and a key named twice in one object (with its path) are all refused.
  nlohmann::json j;
  try {
    j = io::parse_json_text(text, "body");
  } catch (const Error& e) {
    throw bad_request_from(e, "body", "");
  }
  if (!j.is_object()) throw BadRequest(400, "", "the body must be a JSON object (got " + type_name(j) + ")");
  return j;
}

Order read_order(const nlohmann::json& value, const std::string& path, const RequestLimits& limits) {
  if (!value.is_object()) throw BadRequest(400, path, "must be an order object (got " + type_name(value) + ")");
  // Count the items before the library parses them: a huge order is refused cheaply.
  if (value.contains("items") && value.at("items").is_array()) {
    long long n = 0;
    for (const auto& item : value.at("items")) {
      const auto q = item.is_object() ? item.find("quantity") : item.end();
      n += (item.is_object() && q != item.end() && q->is_number_integer()) ? std::max<long long>(1, q->get<long long>()) : 1;
    }
    if (n > limits.max_items)
      throw BadRequest(413, child(path, "items"), "the order has " + std::to_string(n) + " items; this server takes at most " +
                                                      std::to_string(limits.max_items) + " per order");
  }
  try {
    return io::parse_order(value, "order");
  } catch (const Error& e) {
    throw bad_request_from(e, "order", path);
  }
}

nlohmann::json query_to_json(const std::multimap<std::string, std::string>& params) {
  // Text that is not UTF-8 (a decoded %E3, say) cannot be a JSON string: refused here, before an
  // error message quoting it could fail to be written (the route then answered 500).
  const auto utf8 = [](const std::string& text) {
    try {
      (void)nlohmann::json(text).dump();
      return true;
    } catch (const nlohmann::json::type_error&) {
      return false;
    }
  };
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, text] : params) {
    if (!utf8(key)) throw BadRequest(400, "query", "a parameter name is not valid UTF-8");
    const std::string path = child("query", key);
    if (!utf8(text)) throw BadRequest(400, path, "is not valid UTF-8");
    if (j.contains(key)) throw BadRequest(400, path, "is given twice");
    if (text == "true" || text == "false") {
      j[key] = text == "true";
      continue;
    }
    nlohmann::json number = nlohmann::json::parse(text, nullptr, false);
    j[key] = (!number.is_discarded() && number.is_number()) ? number : nlohmann::json(text);
  }
  return j;
}

pack::PlanOptions read_plan_options(const nlohmann::json& options, const std::string& path, const RequestLimits& limits) {
  if (!options.is_object()) throw BadRequest(400, path, "must be an object (got " + type_name(options) + ")");
  pack::PlanOptions s;
  for (auto it = options.begin(); it != options.end(); ++it)
    if (!plan_setting(s, it.key(), it.value(), child(path, it.key()), limits))
      throw BadRequest(400, child(path, it.key()), "unknown option");
  check_planner_options(s, path);
  return s;
}

namespace {

/// "boxes": a list of [width, depth, height] in metres, each side in [1 cm, 20 m], at most 64.
std::vector<Vec3> box_sizes(const nlohmann::json& v, const std::string& path) {
  if (!v.is_array() || v.empty() || v.size() > io::limits::kMaxListEntries)
    throw BadRequest(400, path, "must be a list of 1 to " + std::to_string(io::limits::kMaxListEntries) +
                                    " boxes [width, depth, height] in m");
  std::vector<Vec3> sizes;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    if (!v[k].is_array() || v[k].size() != 3) throw BadRequest(400, p, "must be [width, depth, height] in m");
    Vec3 s;
    for (int a = 0; a < 3; ++a)
      s[a] = number(v[k][static_cast<std::size_t>(a)], p + "[" + std::to_string(a) + "]", io::limits::kMinContainerSide,
                    io::limits::kMaxContainerSide);
    sizes.push_back(s);
  }
  return sizes;
}

}  // namespace

pack::PackOptions read_pack_options(const nlohmann::json& options, const std::string& path, const RequestLimits& limits) {
  if (!options.is_object()) throw BadRequest(400, path, "must be an object (got " + type_name(options) + ")");
  pack::PackOptions s;
  for (auto it = options.begin(); it != options.end(); ++it) {
    const std::string& key = it.key();
    const std::string p = child(path, key);
    const nlohmann::json& v = it.value();
    if (plan_setting(s.plan, key, v, p, limits)) continue;
    if (key == "motion") s.motion = boolean(v, p);
    else if (key == "verify") s.verify = boolean(v, p);
    else if (key == "execute") s.execute = boolean(v, p);
    else if (key == "report") s.report = boolean(v, p);
    else if (key == "replan_rounds") s.replan_rounds = static_cast<int>(integer(v, p, 1, 20));
    else if (key == "candidates") s.candidates = static_cast<int>(integer(v, p, 1, 64));
    else if (key == "feedback_rounds") s.feedback_rounds = static_cast<int>(integer(v, p, 0, 16));
    else if (key == "boxes") s.boxes = box_sizes(v, p);
    else if (key == "max_boxes") s.max_boxes = static_cast<int>(integer(v, p, 1, 64));
    else throw BadRequest(400, p, "unknown option");
  }
  check_planner_options(s.plan, path);
  if (s.execute && !s.motion) throw BadRequest(400, child(path, "execute"), "needs \"motion\": true (it plays the motions)");
  try {
    s.validate();
  } catch (const Error& e) {
    throw BadRequest(400, path, e.what());
  }
  return s;
}

BadRequest bad_request_from(const std::exception& e, const std::string& source, const std::string& prefix) {
  std::string_view m = e.what();
  const std::string head = source + ": ";
  if (m.substr(0, head.size()) == head) m.remove_prefix(head.size());
  const std::size_t colon = m.find(": ");
  std::string path = prefix;
  if (colon != std::string_view::npos && m.substr(0, colon).find(' ') == std::string_view::npos) {
    const std::string_view inner = m.substr(0, colon);
    if (inner != "(top level)") path = prefix.empty() ? std::string(inner) : prefix + "." + std::string(inner);
    m.remove_prefix(colon + 2);
  }
  return BadRequest(400, path, std::string(m));
}

}  // namespace robopack::serve
