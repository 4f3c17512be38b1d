#pragma once
// Python objects <-> nlohmann::json, for orders and plans given as dicts and for to_dict().

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <string>

namespace robopack::python {

/// `obj` (None, bool, int, float, str, list, tuple or dict with str keys, nested) as JSON.
/// Throws robopack::Error "<source>: <json path>: ..." naming the first value that is not one
/// of these (a set, an object, a non-string key, a float that is not finite).
nlohmann::json to_json(pybind11::handle obj, const std::string& source);

/// `j` as Python objects (dict, list, str, int, float, bool, None).
pybind11::object from_json(const nlohmann::json& j);

}  // namespace robopack::python
