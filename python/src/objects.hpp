#pragma once
// The Python objects' C++ state and the conversions every binding file shares.

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

namespace robopack::python {

/// Bad order or plan input: Python's robopack.OrderError (a ValueError).
class OrderInputError : public Error {
 public:
  using Error::Error;
};

/// robopack.Order: an immutable, validated order.
struct OrderObj {
  std::shared_ptr<const Order> order;
  std::string source = "order";  ///< Its file, or the `source` it was given; pack.json names it.
};

/// robopack.Metrics: everything measured about a plan of an order.
struct MetricsObj {
  std::shared_ptr<const Order> order;
  arrange::Metrics metrics;
};

/// robopack.Plan: a plan for an order, with its metrics (as the CLI's plan.json has them).
struct PlanObj {
  std::shared_ptr<const Order> order;
  Plan plan;
  arrange::Metrics metrics;
};

/// Run `f`, turning robopack::Error and JSON library errors into OrderInputError.
template <class F>
auto as_order_input(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const OrderInputError&) {
    throw;
  } catch (const Error& e) {
    throw OrderInputError(e.what());
  } catch (const nlohmann::json::exception& e) {
    throw OrderInputError(e.what());
  }
}

/// An order from what robopack.Order() takes: an Order, a dict, a JSON string or a path.
std::shared_ptr<const Order> order_arg(pybind11::handle obj);

/// What names the order given as `obj` in results: the file's path, the Order's source, "order".
std::string order_source(pybind11::handle obj);

/// A plan for `order` from a robopack.Plan (whose items must be the order's) or a plan dict.
Plan plan_arg(pybind11::handle obj, const Order& order);

/// A PlanObj with the metrics of `plan`.
PlanObj make_plan(std::shared_ptr<const Order> order, Plan plan);

/// A length option: a number in metres or a string with a unit suffix mm, cm or m ("2mm").
/// Throws TypeError for other types and ValueError (robopack::Error) naming `name`.
double length_arg(pybind11::handle value, const std::string& name);

void bind_objects(pybind11::module_& m);
void bind_pack(pybind11::module_& m);
void bind_functions(pybind11::module_& m);

}  // namespace robopack::python
