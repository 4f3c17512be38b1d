#pragma once
/// @file
/// The service's request bodies: validated into the library's types, with the HTTP code and
/// the JSON path of the first thing wrong. Pure functions (no HTTP, no files), tested alone.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/pack/options.hpp"
#include "robopack/pack/plan.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace robopack::serve {

/// A request the service refuses: `code` (400 bad input, 413 too large), `path` the JSON path of
/// the offending value in the request ("" for the body as a whole, "order.items[2].size",
/// "query.seed"), the message without the path.
class BadRequest : public std::runtime_error {
 public:
  BadRequest(int code, std::string path, const std::string& what)
      : std::runtime_error(what), code_(code), path_(std::move(path)) {}
  int code() const { return code_; }
  const std::string& path() const { return path_; }

 private:
  int code_;
  std::string path_;
};

/// What the service takes per request.
struct RequestLimits {
  int max_items = 500;            ///< Items per order (counting quantities); more: 413.
  double max_plan_time_s = 10.0;  ///< Largest planning budget a request may ask for [s].
};

/// Parse `text` as JSON with the files' reader (io::parse_json_text: a key named twice in an
/// object is refused too); BadRequest 400 with the path, at "" if it is not JSON or not an object.
nlohmann::json parse_body(const std::string& text);

/// The order at `path` of a request ("" for the whole body, "order" for body.order), parsed and
/// validated by the library; BadRequest 400 naming the path, or 413 at `path.items` with more
/// than limits.max_items items.
Order read_order(const nlohmann::json& value, const std::string& path, const RequestLimits& limits);

/// Query parameters as JSON values: "true"/"false" as booleans, numbers as numbers, the rest as
/// strings. BadRequest 400 at "query.NAME" for a parameter given twice or not valid UTF-8.
nlohmann::json query_to_json(const std::multimap<std::string, std::string>& params);

/// The plan options of a request, from the object `options` at `path` (a request's "options", or
/// its query parameters): planner ("robopack", "pso", "pso-compared"), seed, clearance [m],
/// tip_acceleration [m/s^2], min_support, cup_diameter [m], max_suction_load, brace,
/// time_limit_s, particles, iterations; the library's defaults for the rest. BadRequest 400
/// naming an unknown key or a bad value.
pack::PlanOptions read_plan_options(const nlohmann::json& options, const std::string& path,
                                    const RequestLimits& limits);

/// The whole job's options: the plan options and motion, verify, execute, report (the stages),
/// replan_rounds, candidates, feedback_rounds, boxes (offered box sizes, [[width, depth, height],
/// ...] in m: the job packs into the smallest that takes every item, pack::PackOptions::boxes),
/// max_boxes (1 to 64: an order one box cannot take is shared out, pack::run_boxes).
pack::PackOptions read_pack_options(const nlohmann::json& options, const std::string& path,
                                    const RequestLimits& limits);

/// Plan the order (pack::plan, as `robopack plan`), evaluated: the plan file's JSON with its
/// "metrics" and "status".
nlohmann::json plan_json(const Order& order, const pack::PlanOptions& options);

/// The metrics of `plan` for `order`, as `robopack evaluate --json` prints them.
nlohmann::json evaluate_json(const Order& order, const Plan& plan);

/// The library's Error message "source: path: what" split into the path (prefixed by `prefix`)
/// and what; a message without a path gives `prefix` and the message after the source.
BadRequest bad_request_from(const std::exception& e, const std::string& source, const std::string& prefix);

}  // namespace robopack::serve
