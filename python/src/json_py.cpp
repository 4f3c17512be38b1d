#include "json_py.hpp"

#include "robopack/core/error.hpp"

#include <cmath>

namespace py = pybind11;

namespace robopack::python {

namespace {

std::string type_name(py::handle obj) { return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>(); }

nlohmann::json convert(py::handle obj, const std::string& source, const std::string& path, int depth) {
  const auto fail = [&](const std::string& what) -> nlohmann::json {
    throw Error(source + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + what);
  };
  if (depth > 200) return fail("nested too deeply");
  if (obj.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(obj)) return obj.cast<bool>();
  if (py::isinstance<py::int_>(obj) || (!py::isinstance<py::float_>(obj) && PyIndex_Check(obj.ptr()))) {
    // Beyond 64 bits: not representable in the formats (PyLong_AsLongLong sets OverflowError).
    const py::int_ as_int = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
    if (!as_int) throw py::error_already_set();
    // As nlohmann's parser: a non-negative integer is unsigned (formats check seeds that way).
    const long long v = PyLong_AsLongLong(as_int.ptr());
    if (v == -1 && PyErr_Occurred()) {
      PyErr_Clear();
      const unsigned long long u = PyLong_AsUnsignedLongLong(as_int.ptr());
      if (PyErr_Occurred()) {
        PyErr_Clear();
        return fail("integer out of range");
      }
      return u;
    }
    if (v >= 0) return static_cast<unsigned long long>(v);
    return v;
  }
  if (py::isinstance<py::float_>(obj)) {
    const double d = obj.cast<double>();
    if (!std::isfinite(d)) return fail("must be a finite number (got " + py::repr(obj).cast<std::string>() + ")");
    return d;
  }
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::dict>(obj)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : py::reinterpret_borrow<py::dict>(obj)) {
      if (!py::isinstance<py::str>(kv.first))
        return fail("key " + py::repr(kv.first).cast<std::string>() + " is not a string");
      const std::string key = kv.first.cast<std::string>();
      j[key] = convert(kv.second, source, path.empty() ? key : path + "." + key, depth + 1);
    }
    return j;
  }
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    nlohmann::json j = nlohmann::json::array();
    std::size_t k = 0;
    for (py::handle v : obj) {
      j.push_back(convert(v, source, path + "[" + std::to_string(k) + "]", depth + 1));
      ++k;
    }
    return j;
  }
  return fail("a " + type_name(obj) + " is not a JSON value (use dict, list, str, int, float, bool or None)");
}

}  // namespace

nlohmann::json to_json(py::handle obj, const std::string& source) { return convert(obj, source, "", 0); }

py::object from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(from_json(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = from_json(it.value());
      return d;
    }
    default: return py::none();  // binary / discarded: never produced by robopack
  }
}

}  // namespace robopack::python
