#pragma once
/// @file
/// The order format (JSON, `docs/formats.md`, `schemas/order.schema.json`).

#include "robopack/core/order.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace robopack::io {

/// Parse and validate an order. Throws robopack::Error whose message is
/// "<source>: <json path>: <what is wrong>", e.g. "order.json: items[3].size[1]: must be > 0".
Order parse_order(const nlohmann::json& j, const std::string& source = "order");

/// Read, parse and validate an order file (malformed JSON is reported with its position).
Order read_order_file(const std::filesystem::path& path);

/// The order as JSON in SI units ("units": "m", "mass_units": "kg"); parse_order() of it
/// gives back an equal order.
nlohmann::json order_to_json(const Order& order);

/// Parse text as JSON, throwing robopack::Error "<source>: malformed JSON: ..." on failure.
nlohmann::json parse_json_text(const std::string& text, const std::string& source);

/// Read a whole file as text, throwing robopack::Error naming the file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// Write `text` to `path` atomically (temporary file, then rename), creating parent folders.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace robopack::io
