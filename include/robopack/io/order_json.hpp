#pragma once
/// @file
/// The order format (JSON, `docs/formats.md`, `schemas/order.schema.json`).

#include "robopack/core/order.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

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

/// One non-blank line of a JSON Lines text and its number in the text (1-based, blank lines counted).
struct NumberedLine {
  std::size_t number = 0;
  std::string text;
};

/// The non-blank lines of a JSON Lines text (`robopack batch`'s input), each with its line
/// number. Throws robopack::Error "<source>: ..." above limits::kMaxBatchLines lines.
std::vector<NumberedLine> jsonl_lines(const std::string& text, const std::string& source);

/// Read a whole file as text, throwing robopack::Error naming the file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// Write `text` to `path` atomically (temporary file, then rename), creating parent folders.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// Throw robopack::Error "<what> '<output>' is the input file '<input>': refusing to overwrite
/// it" if `output` is the same file as one of `inputs`, by identity (device and inode:
/// std::filesystem::equivalent, which sees through links, "./" and other spellings), not by
/// name. Inputs that do not exist are skipped; so is an output that does not exist yet.
void refuse_overwriting_inputs(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs,
                               const std::string& what);

}  // namespace robopack::io
