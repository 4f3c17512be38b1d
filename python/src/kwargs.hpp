#pragma once
// Keyword options read one by one, so that an unknown keyword is a TypeError naming it.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <set>
#include <string>

namespace robopack::python {

class Kwargs {
 public:
  Kwargs(pybind11::dict kwargs, std::string function) : d_(std::move(kwargs)), function_(std::move(function)) {}

  bool has(const char* name) const { return d_.contains(name); }

  /// The keyword's value, or None when it is not given.
  pybind11::object object(const char* name) {
    used_.insert(name);
    return d_.contains(name) ? pybind11::reinterpret_borrow<pybind11::object>(d_[name]) : pybind11::none();
  }

  /// The keyword's value as T, or `fallback` when it is not given (or None for an optional T).
  template <class T>
  T get(const char* name, T fallback) {
    pybind11::object v = object(name);
    if (!d_.contains(name)) return fallback;
    try {
      return v.cast<T>();
    } catch (const pybind11::cast_error&) {
      throw pybind11::type_error(function_ + "(): " + name + ": unexpected type " +
                                 pybind11::str(pybind11::type::handle_of(v).attr("__name__")).cast<std::string>());
    }
  }

  /// TypeError for the first keyword not read, as Python's own calls report it.
  void finish() const {
    for (const auto& kv : d_) {
      const std::string key = pybind11::str(kv.first).cast<std::string>();
      if (!used_.count(key)) throw pybind11::type_error(function_ + "() got an unexpected keyword argument '" + key + "'");
    }
  }

 private:
  pybind11::dict d_;
  std::string function_;
  std::set<std::string> used_;
};

}  // namespace robopack::python
