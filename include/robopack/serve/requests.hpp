#pragma once
/// @file
/// The service's request bodies: validated into the library's types, with the HTTP code and
/// the JSON path of the first thing wrong. Pure functions (no HTTP, no files), tested alone.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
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

/// The planner and its options, as a request gives them (body "options" or query parameters),
/// defaults those of `robopack plan`.
struct PlanSettings {
  std::string planner = "robopack";           ///< robopack | pso | pso_compared
  std::uint64_t seed = 1;
  double clearance = 0.002;                   ///< [m] per side
  double tip_acceleration = 3.0;              ///< [m/s^2]; 0: no tipping check
  double min_support = 0.75;
  std::optional<double> cup_diameter;         ///< [m]; unset: 0.040; 0: no cup filter
  double max_suction_load = 0.85;
  bool brace = false;
  std::optional<double> time_limit_s;         ///< unset: the planner's default
  std::optional<int> particles, iterations;   ///< PSO
};

/// The stages and screening of a whole job (POST /v1/jobs "options"), besides the plan's.
struct JobSettings {
  PlanSettings plan;
  bool motion = true, verify = true, execute = true, report = true;
  int replan_rounds = 3, candidates = 3, feedback_rounds = 8;
};

/// Parse `text` as JSON; BadRequest 400 at "" if it is not, or is not an object.
nlohmann::json parse_body(const std::string& text);

/// The order at `path` of a request ("" for the whole body, "order" for body.order), parsed and
/// validated by the library; BadRequest 400 naming the path, or 413 at `path.items` with more
/// than limits.max_items items.
Order read_order(const nlohmann::json& value, const std::string& path, const RequestLimits& limits);

/// Query parameters as JSON values: "true"/"false" as booleans, numbers as numbers, the rest as
/// strings.
nlohmann::json query_to_json(const std::multimap<std::string, std::string>& params);

/// Plan settings from the object `options` at `path` (BadRequest 400 on an unknown key or a bad
/// value, naming it). Keys of JobSettings are refused here unless `job` is given, which gets them.
PlanSettings read_plan_settings(const nlohmann::json& options, const std::string& path,
                                const RequestLimits& limits);
JobSettings read_job_settings(const nlohmann::json& options, const std::string& path, const RequestLimits& limits);

/// Plan the order (cup filter and planner, as `robopack plan`), evaluated: the plan file's JSON
/// with its "metrics".
nlohmann::json plan_json(const Order& order, const PlanSettings& settings,
                         const std::function<void(double)>& progress = {});

/// The metrics of `plan` for `order` (as `robopack evaluate --json`), and its status.
nlohmann::json evaluate_json(const Order& order, const Plan& plan);

/// The library's Error message "source: path: what" split into the path (prefixed by `prefix`)
/// and what; a message without a path gives `prefix` and the message after the source.
BadRequest bad_request_from(const std::exception& e, const std::string& source, const std::string& prefix);

}  // namespace robopack::serve
