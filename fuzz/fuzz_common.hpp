#pragma once
// Shared by the fuzz targets: the input as text, the orders they read against, and the
// properties every target checks beyond "no crash, no sanitizer report, no hang".

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace robopack::fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// An order of the source tree (read once: each target reads one order).
inline const Order& order(const char* relative) {
  static const Order o = io::read_order_file(std::string(ROBOPACK_SOURCE_DIR) + "/" + relative);
  return o;
}

/// A property does not hold: report and abort (libFuzzer keeps the input as a crash).
[[noreturn]] inline void broken(const std::string& what) {
  std::fprintf(stderr, "property broken: %s\n", what.c_str());
  std::abort();
}

/// Every number in `j` is finite (nothing robopack writes may say NaN, written as null).
inline void expect_finite(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) broken(where + ": a number is not finite");
  if (j.is_null()) broken(where + ": null (a NaN written out?)");
  if (j.is_structured())
    for (const auto& e : j) expect_finite(e, where);
}

}  // namespace robopack::fuzz
