#pragma once
// Internal: walking a JSON document with its path, for error messages that name the field.

#include "robopack/core/error.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>

namespace robopack::io::detail {

/// A JSON value and where it sits in the document ("items[3].size[1]").
class Node {
 public:
  Node(const nlohmann::json& value, std::string source, std::string path)
      : v_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *v_; }
  const std::string& path() const { return path_; }

  /// Throw robopack::Error "<source>: <path>: <what>".
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + what);
  }

  bool has(std::string_view key) const { return v_->is_object() && v_->contains(key); }

  Node member(std::string_view key) const {
    require_object();
    auto it = v_->find(key);
    if (it == v_->end()) Node(*v_, source_, child_path(key)).fail("missing (required)");
    return Node(*it, source_, child_path(key));
  }

  Node at(std::size_t i) const {
    return Node((*v_)[i], source_, path_ + "[" + std::to_string(i) + "]");
  }

  void require_object() const {
    if (!v_->is_object()) fail("must be an object (got " + type_name() + ")");
  }
  void require_array() const {
    if (!v_->is_array()) fail("must be an array (got " + type_name() + ")");
  }
  /// An array of at most `max` entries ("what" names them in the error).
  void require_array(std::size_t max, const char* what) const {
    require_array();
    if (v_->size() > max)
      fail("lists " + std::to_string(v_->size()) + " " + what + ", more than the " + std::to_string(max) + " allowed");
  }
  /// Reject members not in `allowed` (catches typos).
  void allow_only(std::initializer_list<std::string_view> allowed) const {
    require_object();
    for (auto it = v_->begin(); it != v_->end(); ++it) {
      bool ok = false;
      for (std::string_view a : allowed) ok = ok || it.key() == a;
      if (!ok) Node(it.value(), source_, child_path(it.key())).fail("unknown field");
    }
  }

  double number() const {
    if (!v_->is_number()) fail("must be a number (got " + type_name() + ")");
    const double d = v_->get<double>();
    if (!std::isfinite(d)) fail("must be a finite number");
    return d;
  }
  double positive() const {
    const double d = number();
    if (!(d > 0)) fail("must be > 0 (got " + format(d) + ")");
    return d;
  }
  double non_negative() const {
    const double d = number();
    if (d < 0) fail("must be >= 0 (got " + format(d) + ")");
    return d;
  }
  std::string string() const {
    if (!v_->is_string()) fail("must be a string (got " + type_name() + ")");
    return v_->get<std::string>();
  }
  /// A string of at most `max` characters.
  std::string string(std::size_t max) const {
    std::string s = string();
    if (s.size() > max) fail("is " + std::to_string(s.size()) + " characters long, more than the " + std::to_string(max) + " allowed");
    return s;
  }
  /// number() * factor (a value converted to SI), which must lie in [lo, hi]; `range` says
  /// the bounds for the message ("between 0.1 g and 2 t").
  double bounded(double factor, double lo, double hi, const std::string& unit, const std::string& range) const {
    const double d = number();
    const double si = d * factor;
    if (!(si >= lo && si <= hi)) fail("must be between " + range + " (got " + format(d) + (unit.empty() ? "" : " " + unit) + ")");
    return si;
  }
  bool boolean() const {
    if (!v_->is_boolean()) fail("must be true or false (got " + type_name() + ")");
    return v_->get<bool>();
  }
  long long integer() const {
    if (!v_->is_number_integer()) fail("must be an integer (got " + type_name() + ")");
    return v_->get<long long>();
  }

  std::string type_name() const {
    if (v_->is_number()) return "a number";
    if (v_->is_string()) return "the string " + v_->dump();
    if (v_->is_null()) return "null";
    return std::string("a") + (v_->is_array() || v_->is_object() ? "n " : " ") + v_->type_name();
  }

  static std::string format(double d) {
    std::ostringstream s;
    s << d;
    return s.str();
  }

 private:
  std::string child_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const nlohmann::json* v_;
  std::string source_;
  std::string path_;
};

}  // namespace robopack::io::detail
