#pragma once
/// @file
/// The neutral external order format (docs/formats.md, "External orders"): {"container": [w, d,
/// h] mm, "rules": "paper", "items": [{"id", "name", "size": [mm], "mass_g", "types"}], "meta"}.
/// It states no units (they are fixed by the format: mm and g), so it is converted to a
/// robopack.order/1 document that states them, rather than read by the order reader.

#include <nlohmann/json.hpp>

#include <string>

namespace robopack::io {

/// Convert an external order to robopack.order/1 JSON: "units": "mm", "mass_units": "g", the
/// sizes and masses as given, "types" as given ([] is other), "rules": "paper" written out as
/// the paper's three rules (margin in mm), "meta" (free-form) dropped, `name` as the order's name. Every
/// field is validated; throws robopack::Error "<source>: <json path>: <what is wrong>". The
/// result is a valid order for parse_order() unless an item is larger than the container.
nlohmann::json convert_external_order(const nlohmann::json& j, const std::string& source,
                                      const std::string& name);

}  // namespace robopack::io
