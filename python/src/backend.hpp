#pragma once
// What the binding calls in the library: its public API (robopack/robopack.hpp, issue 25).

#include "robopack/robopack.hpp"

#include <string>

namespace robopack::python {

using PlanOptions = robopack::PlanOptions;

class Kwargs;
/// robopack.plan()'s options read from keywords, checked (the rest of `kw` left to the caller;
/// python/src/functions.cpp).
PlanOptions plan_options_from(Kwargs& kw);

/// "ok", "partial" or "failed" (arrange::status_of, the plan.json "status").
inline std::string status_of(const Order&, const arrange::Metrics& m) {
  return std::string(to_string(robopack::status_of(m)));
}

}  // namespace robopack::python
