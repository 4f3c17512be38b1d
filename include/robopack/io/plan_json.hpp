#pragma once
/// @file
/// The plan format (JSON, `docs/formats.md`, `schemas/plan.schema.json`) and the metrics
/// report.

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace robopack::io {

/// The plan as JSON; with `metrics`, its "metrics" member holds metrics_to_json(*metrics).
nlohmann::json plan_to_json(const Order& order, const Plan& plan,
                            const arrange::Metrics* metrics = nullptr);

/// Parse and validate a plan for `order` (item ids must match the order's). Throws
/// robopack::Error "<source>: <json path>: <what is wrong>".
Plan parse_plan(const nlohmann::json& j, const Order& order, const std::string& source = "plan");

/// Read, parse and validate a plan file.
Plan read_plan_file(const std::filesystem::path& path, const Order& order);

/// A digest of what a trajectory depends on: the container, each item's id, size, whether it
/// is packed, its position and orientation, and the sequence ("fnv1a64:<16 hex digits>"; not
/// cryptographic). `motion` stores it in the trajectory file as "plan_digest", `execute`
/// refuses a trajectory whose digest is not its plan's.
std::string plan_digest(const Order& order, const Plan& plan);

/// The metrics as JSON, with at least the keys scripts rely on: items_total, items_packed,
/// overlap_volume_m3, outside_volume_m3, unsupported_area_m2, paper_unsupported_area_m2,
/// rule_violations, violations, cog_height_m, cog_offset_m, min_support_ratio,
/// unstable_items, utilization, objective_F; plus "paper" (every term) and "items".
nlohmann::json metrics_to_json(const Order& order, const arrange::Metrics& metrics);

}  // namespace robopack::io

namespace robopack::io {

/// A human-readable table of the metrics (one figure a line, units in brackets), with the
/// rule violations listed by rule id and item ids.
std::string metrics_table(const Order& order, const arrange::Metrics& metrics);

}  // namespace robopack::io
