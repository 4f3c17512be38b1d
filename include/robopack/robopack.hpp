#pragma once
/// @file
/// robopack's public API: the few calls a user needs, with the product's defaults (those of
/// the `robopack` command line). CMake: `find_package(robopack)`, target `robopack::robopack`.
///
///     #include "robopack/robopack.hpp"
///
///     robopack::Order order = robopack::read_order("my-order.json");   // units stated in the file
///     robopack::Plan plan = robopack::plan(order);                      // PlanOptions{} defaults
///     robopack::Metrics m = robopack::evaluate(order, plan);
///     robopack::PackResult job = robopack::pack::run(order);            // the whole job, in stages
///     robopack::pack::write_run_folder("out/my", order, {}, job, "my-order.json");
///     return robopack::exit_code(job.status);                           // 0 ok, 2 partial, 3 failed
///
/// Every result says what happened (Status: ok, partial, failed; core/status.hpp). Bad input
/// and misuse throw robopack::Error, whose message names the file, the JSON path and the
/// problem. Lengths are metres, masses kilograms, angles radians, times seconds.

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/core/status.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/report.hpp"
#include "robopack/pack/boxes.hpp"
#include "robopack/pack/options.hpp"
#include "robopack/pack/plan.hpp"
#include "robopack/pack/result.hpp"
#include "robopack/pack/run.hpp"
#include "robopack/pack/run_folder.hpp"
#include "robopack/sim/result_json.hpp"
#include "robopack/sim/verify.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace robopack {

using arrange::Metrics;
using pack::PackOptions;
using pack::PackResult;
using pack::Planner;
using pack::PlanOptions;
using sim::VerifyOptions;
using sim::VerifyResult;

/// Read and validate an order file (robopack.order/1; "units" and "mass_units" required).
inline Order read_order(const std::filesystem::path& path) { return io::read_order_file(path); }

/// Parse and validate an order; errors name `source` and the JSON path.
inline Order parse_order(const nlohmann::json& order, const std::string& source = "order") {
  return io::parse_order(order, source);
}

/// Arrange the order's items in its container (robopack's planner, or the PSO baseline).
inline Plan plan(const Order& order, const PlanOptions& options = {}) { return pack::plan(order, options); }

/// Complete a partly packed box: the items `partial` packs stay exactly where it puts them (e.g.
/// the poses a camera saw after the robot placed them), the rest is arranged around and on them;
/// the sequence lists the kept items first. `margin` [m] is kept free around each kept item.
inline Plan complete(const Order& order, const Plan& partial, const PlanOptions& options = {}, double margin = 0.0) {
  return pack::complete(order, arrange::fixed_items(partial, margin), options);
}
/// Measure a plan: packed items, overlap, support, rules, centre of gravity, the paper's terms.
inline Metrics evaluate(const Order& order, const Plan& plan) { return arrange::evaluate(order, plan); }

/// Each result's status: a plan's (arrange), the motions' (motion), the physics check's, the
/// execution's (sim). A plan is ok when every item is packed, partial when some are left out,
/// failed when none is or items overlap or stick out.
using arrange::status_of;
using motion::status_of;
using sim::status_of;

/// The plan as plan.json holds it (with its metrics and status when `metrics` is given).
inline nlohmann::json to_json(const Order& order, const Plan& plan, const Metrics* metrics = nullptr) {
  return io::plan_to_json(order, plan, metrics);
}

/// Parse and validate a plan of `order` (plan.json); errors name `source` and the JSON path.
inline Plan parse_plan(const nlohmann::json& plan, const Order& order, const std::string& source = "plan") {
  return io::parse_plan(plan, order, source);
}

/// The physics check in MuJoCo: place every item, settle, transport, measure.
inline VerifyResult verify(const Order& order, const Plan& plan, const VerifyOptions& options = {}) {
  return sim::verify(order, plan, options);
}

/// Write the self-contained HTML report of a plan (3D viewer, metrics, steps).
inline void write_report(const std::filesystem::path& path, const Order& order, const Plan& plan) {
  io::write_report(path, order, plan);
}

}  // namespace robopack
