// robopack.Order, robopack.Plan, robopack.Placement and robopack.Metrics.

#include "objects.hpp"

#include "backend.hpp"
#include "json_py.hpp"

#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

namespace py = pybind11;

namespace robopack::python {

namespace {

py::tuple vec(const Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

std::string mm(const Vec3& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%g x %g x %g mm", 1e3 * s.x(), 1e3 * s.y(), 1e3 * s.z());
  return buf;
}

std::string dump(const nlohmann::json& j, py::object indent) {
  return indent.is_none() ? j.dump() : j.dump(indent.cast<int>());
}

bool is_path(py::handle obj) {
  // Not a static: a py::object must not outlive the interpreter.
  return py::isinstance(obj, py::module_::import("os").attr("PathLike"));
}

std::string fspath(py::handle obj) {
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

std::shared_ptr<const Order> order_from_dict(py::handle d, const std::string& source) {
  return as_order_input([&] { return std::make_shared<const Order>(io::parse_order(to_json(d, source), source)); });
}

std::shared_ptr<const Order> order_from_json(const std::string& text, const std::string& source) {
  return as_order_input(
      [&] { return std::make_shared<const Order>(io::parse_order(io::parse_json_text(text, source), source)); });
}

std::shared_ptr<const Order> order_from_path(const std::string& path) {
  return as_order_input([&] { return std::make_shared<const Order>(io::read_order_file(path)); });
}

/// A string is JSON text when its first non-blank character opens an object; else a path.
bool looks_like_json(const std::string& s) {
  const auto k = s.find_first_not_of(" \t\r\n");
  return k != std::string::npos && s[k] == '{';
}

Plan plan_from_json(const nlohmann::json& j, const Order& order, const std::string& source) {
  return as_order_input([&] { return io::parse_plan(j, order, source); });
}

const char* kOrderDoc = R"doc(An order: the box (container), the items and the rules; immutable and validated.

Order(source) takes a dict, a JSON string or a path (str or os.PathLike) in robopack's order
format (docs/formats.md): lengths in "units" (m, cm or mm), masses in "mass_units" (kg or g).
Bad input raises robopack.OrderError (a ValueError) whose message names the source, the JSON
path and the problem, e.g. "order.json: items[3].size[1]: must be > 0 (got -70)".)doc";

void bind_order(py::module_& m) {
  py::class_<OrderObj>(m, "Order", kOrderDoc)
      .def(py::init([](py::handle source) { return OrderObj{order_arg(source), order_source(source)}; }),
           py::arg("source"))
      .def_static("from_dict", [](py::dict d, const std::string& source) { return OrderObj{order_from_dict(d, source), source}; },
                  py::arg("data"), py::arg("source") = "order",
                  "An order from a dict in the order format; `source` names it in error messages.")
      .def_static("from_json", [](const std::string& text, const std::string& source) {
                    return OrderObj{order_from_json(text, source), source};
                  }, py::arg("text"), py::arg("source") = "order",
                  "An order from JSON text; `source` names it in error messages.")
      .def_static("from_path", [](py::handle path) {
        const std::string p = fspath(path);
        return OrderObj{order_from_path(p), p};
      }, py::arg("path"),
                  "An order from a JSON file (str or os.PathLike); errors name the file.")
      .def_property_readonly("name", [](const OrderObj& o) { return o.order->name; }, "The order's name (free text).")
      .def_readonly("source", &OrderObj::source, "Its file's path, or the source it was given (\"order\").")
      .def_property_readonly("container_size", [](const OrderObj& o) { return vec(o.order->container.size); },
                             "The box's inner size (W, D, H) [m].")
      .def_property_readonly("item_ids", [](const OrderObj& o) {
        std::vector<std::string> ids;
        for (const Item& i : o.order->items) ids.push_back(i.id);
        return ids;
      }, "The items' ids, in order (quantities expanded).")
      .def_property_readonly("items_volume", [](const OrderObj& o) { return o.order->items_volume(); },
                             "Total item volume [m^3].")
      .def_property_readonly("items_mass", [](const OrderObj& o) { return o.order->items_mass(); },
                             "Total item mass [kg].")
      .def("__len__", [](const OrderObj& o) { return o.order->items.size(); })
      .def("to_dict", [](const OrderObj& o) { return from_json(io::order_to_json(*o.order)); },
           "The order as a dict in SI units (\"units\": \"m\", \"mass_units\": \"kg\"); Order(d) gives it back.")
      .def("to_json", [](const OrderObj& o, py::object indent) { return dump(io::order_to_json(*o.order), indent); },
           py::arg("indent") = 2, "The order as JSON text in SI units (indent=None: one line).")
      .def("__repr__", [](const OrderObj& o) {
        return "<robopack.Order '" + o.order->name + "': " + std::to_string(o.order->items.size()) + " items, box " +
               mm(o.order->container.size) + ">";
      })
      .def(py::pickle([](const OrderObj& o) { return py::make_tuple(io::order_to_json(*o.order).dump(), o.source); },
                      [](const py::tuple& t) {
                        return OrderObj{order_from_json(t[0].cast<std::string>(), "pickled order"),
                                        t[1].cast<std::string>()};
                      }));
}

const char* kMetricsDoc = R"doc(Everything measured about a plan: the paper's objective terms and robopack's measures.

Lengths in m, areas in m^2, volumes in m^3. str() is `robopack evaluate`'s table, to_dict()
its --json output (the "metrics" of the CLI's plan.json).)doc";

void bind_metrics(py::module_& m) {
  using M = MetricsObj;
  py::class_<M>(m, "Metrics", kMetricsDoc)
      .def_property_readonly("items_total", [](const M& x) { return x.metrics.items_total; }, "Items in the order.")
      .def_property_readonly("items_packed", [](const M& x) { return x.metrics.items_packed; }, "Items the plan packs.")
      .def_property_readonly("utilization", [](const M& x) { return x.metrics.utilization; },
                             "Packed volume / box volume (the fill).")
      .def_property_readonly("cog", [](const M& x) { return vec(x.metrics.cog); },
                             "Centre of gravity of the packed items (x, y, z) [m], box frame.")
      .def_property_readonly("cog_height", [](const M& x) { return x.metrics.cog_height; }, "COG height [m].")
      .def_property_readonly("cog_offset", [](const M& x) { return x.metrics.cog_offset; },
                             "Horizontal distance of the COG from the floor's centre [m].")
      .def_property_readonly("overlap_volume", [](const M& x) { return x.metrics.overlap_volume; },
                             "Sum of pairwise overlaps [m^3].")
      .def_property_readonly("outside_volume", [](const M& x) { return x.metrics.outside_volume; },
                             "Item volume outside the box [m^3].")
      .def_property_readonly("unsupported_area", [](const M& x) { return x.metrics.unsupported_area; },
                             "Unsupported base area, summed [m^2].")
      .def_property_readonly("min_support_ratio", [](const M& x) { return x.metrics.min_support_ratio; },
                             "Smallest supported fraction of a packed item's base.")
      .def_property_readonly("unstable_items", [](const M& x) { return x.metrics.unstable_items; },
                             "Packed items whose centre of mass is outside their support.")
      .def_property_readonly("rule_violations", [](const M& x) { return x.metrics.rule_violations; },
                             "Broken (rule, item) pairs.")
      .def_property_readonly("fill_height", [](const M& x) { return x.metrics.fill_height; }, "Highest top face [m].")
      .def_property_readonly("objective_F", [](const M& x) { return x.metrics.paper.f; }, "The paper's objective F.")
      .def_property_readonly("valid", [](const M& x) { return x.metrics.valid(*x.order); },
                             "No overlap, nothing outside, every packed item stable, no hard rule broken.")
      .def_property_readonly("status", [](const M& x) { return status_of(*x.order, x.metrics); },
                             "\"ok\" (all packed), \"partial\" (some left out) or \"failed\" (none packed, or items overlap or stick out).")
      .def("to_dict", [](const M& x) { return from_json(io::metrics_to_json(*x.order, x.metrics)); },
           "The metrics as `robopack evaluate --json` prints them.")
      .def("__str__", [](const M& x) { return io::metrics_table(*x.order, x.metrics); })
      .def("__repr__", [](const M& x) {
        const arrange::Metrics& v = x.metrics;
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "<robopack.Metrics: %d of %d packed, utilization %.3f, COG height %.4f m, offset %.4f m, "
                      "%d unstable, %d rule violations, %s>",
                      v.items_packed, v.items_total, v.utilization, v.cog_height, v.cog_offset, v.unstable_items,
                      v.rule_violations, status_of(*x.order, v).c_str());
        return std::string(buf);
      });
}

struct PlacementObj {
  std::string id;
  bool packed = false;
  std::optional<Vec3> position, size;
  std::optional<std::string> orientation;
  std::string reason;
};

void bind_placement(py::module_& m) {
  using P = PlacementObj;
  const auto opt_vec = [](const std::optional<Vec3>& v) -> py::object {
    return v ? py::object(vec(*v)) : py::object(py::none());
  };
  py::class_<P>(m, "Placement", "Where one item goes (box frame, metres), or why it is left out.")
      .def_readonly("id", &P::id, "The item's id.")
      .def_readonly("packed", &P::packed, "Whether the plan packs it.")
      .def_property_readonly("position", [opt_vec](const P& p) { return opt_vec(p.position); },
                             "Its centre (x, y, z) [m]; None when not packed.")
      .def_property_readonly("size", [opt_vec](const P& p) { return opt_vec(p.size); },
                             "Its size as placed (along x, y, z) [m]; None when not packed.")
      .def_readonly("orientation", &P::orientation, "Its orientation (\"WDH\", ...); None when not packed.")
      .def_readonly("reason", &P::reason, "Why it is not packed (empty when packed).")
      .def("__repr__", [](const P& p) {
        return "<robopack.Placement '" + p.id + "' " + (p.packed ? *p.orientation : "not packed: " + p.reason) + ">";
      });
}

std::vector<PlacementObj> placements(const PlanObj& p) {
  std::vector<PlacementObj> out;
  for (std::size_t i = 0; i < p.order->items.size(); ++i) {
    const Placement& pl = p.plan.placements[i];
    PlacementObj o{p.order->items[i].id, pl.packed, {}, {}, {}, pl.reason};
    if (pl.packed) {
      o.position = pl.position;
      o.size = p.plan.placed_size(*p.order, static_cast<int>(i));
      o.orientation = std::string(to_string(pl.orientation));
    }
    out.push_back(std::move(o));
  }
  return out;
}

const char* kPlanDoc = R"doc(A plan: where each item of an order goes, in what sequence, and how it was found.

to_dict() is exactly the JSON `robopack plan` writes (with its "metrics"); Plan.from_dict(d,
order) and Plan.from_json(text, order) read it back (bad input raises robopack.OrderError).)doc";

void bind_plan(py::module_& m) {
  py::class_<PlanObj>(m, "Plan", kPlanDoc)
      .def_static("from_dict", [](py::dict d, py::handle order, const std::string& source) {
        auto o = order_arg(order);
        const nlohmann::json j = as_order_input([&] { return to_json(d, source); });
        return make_plan(o, plan_from_json(j, *o, source));
      }, py::arg("data"), py::arg("order"), py::arg("source") = "plan",
                  "A plan for `order` from a dict in the plan format (its metrics are computed anew).")
      .def_static("from_json", [](const std::string& text, py::handle order, const std::string& source) {
        auto o = order_arg(order);
        const nlohmann::json j = as_order_input([&] { return io::parse_json_text(text, source); });
        return make_plan(o, plan_from_json(j, *o, source));
      }, py::arg("text"), py::arg("order"), py::arg("source") = "plan", "A plan for `order` from JSON text.")
      .def_static("from_path", [](py::handle path, py::handle order) {
        auto o = order_arg(order);
        const std::string p = fspath(path);
        return make_plan(o, as_order_input([&] { return io::read_plan_file(p, *o); }));
      }, py::arg("path"), py::arg("order"), "A plan for `order` from a JSON file.")
      .def_property_readonly("order", [](const PlanObj& p) { return OrderObj{p.order, "order"}; }, "The order planned.")
      .def_property_readonly("items", &placements, "One Placement per order item, in the order's item order.")
      .def_property_readonly("sequence", [](const PlanObj& p) {
        std::vector<std::string> ids;
        for (int i : p.plan.sequence) ids.push_back(p.order->items[static_cast<std::size_t>(i)].id);
        return ids;
      }, "The packed items' ids, first placed first.")
      .def_property_readonly("metrics", [](const PlanObj& p) { return MetricsObj{p.order, p.metrics}; },
                             "The plan's Metrics.")
      .def_property_readonly("status", [](const PlanObj& p) { return status_of(*p.order, p.metrics); },
                             "\"ok\" (all packed), \"partial\" (some left out) or \"failed\" (none packed, or items overlap or stick out).")
      .def_property_readonly("packed_count", [](const PlanObj& p) { return p.plan.packed_count(); })
      .def_property_readonly("planner", [](const PlanObj& p) { return p.plan.summary.planner; })
      .def_property_readonly("seed", [](const PlanObj& p) { return p.plan.summary.seed; })
      .def_property_readonly("time_s", [](const PlanObj& p) { return p.plan.summary.time_s; },
                             "Wall time spent planning [s].")
      .def_property_readonly("success", [](const PlanObj& p) { return p.plan.summary.success; },
                             "False when the planner itself reports failure.")
      .def_property_readonly("message", [](const PlanObj& p) { return p.plan.summary.message; })
      .def("to_dict", [](const PlanObj& p) { return from_json(io::plan_to_json(*p.order, p.plan, &p.metrics)); },
           "The plan as the JSON `robopack plan` writes (same keys, same values).")
      .def("to_json", [](const PlanObj& p, py::object indent) {
        return dump(io::plan_to_json(*p.order, p.plan, &p.metrics), indent);
      }, py::arg("indent") = 2, "The plan as JSON text (indent=2: as `robopack plan` writes it; None: one line).")
      .def("__repr__", [](const PlanObj& p) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "<robopack.Plan (%s): %d of %d packed, utilization %.3f, %s>",
                      p.plan.summary.planner.c_str(), p.metrics.items_packed, p.metrics.items_total,
                      p.metrics.utilization, status_of(*p.order, p.metrics).c_str());
        return std::string(buf);
      })
      .def(py::pickle(
          [](const PlanObj& p) {
            return py::make_tuple(io::order_to_json(*p.order).dump(), io::plan_to_json(*p.order, p.plan).dump());
          },
          [](const py::tuple& t) {
            auto o = order_from_json(t[0].cast<std::string>(), "pickled order");
            return make_plan(o, plan_from_json(nlohmann::json::parse(t[1].cast<std::string>()), *o, "pickled plan"));
          }));
}

}  // namespace

std::shared_ptr<const Order> order_arg(py::handle obj) {
  if (py::isinstance<OrderObj>(obj)) return obj.cast<const OrderObj&>().order;
  if (py::isinstance<py::dict>(obj)) return order_from_dict(obj, "order");
  if (py::isinstance<py::str>(obj)) {
    const std::string s = obj.cast<std::string>();
    return looks_like_json(s) ? order_from_json(s, "order") : order_from_path(s);
  }
  if (is_path(obj)) return order_from_path(fspath(obj));
  throw py::type_error("order: expected a robopack.Order, a dict, a JSON string or a path, got " +
                       py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

std::string order_source(py::handle obj) {
  if (py::isinstance<OrderObj>(obj)) return obj.cast<const OrderObj&>().source;
  if (py::isinstance<py::str>(obj)) {
    const std::string s = obj.cast<std::string>();
    return looks_like_json(s) ? "order" : s;
  }
  if (is_path(obj)) return fspath(obj);
  return "order";
}

Plan plan_arg(py::handle obj, const Order& order) {
  if (py::isinstance<PlanObj>(obj)) {
    const PlanObj& p = obj.cast<const PlanObj&>();
    if (p.order.get() == &order) return p.plan;
    // A plan made for another Order object: read it for this one (its ids must be this order's).
    return plan_from_json(io::plan_to_json(*p.order, p.plan), order, "plan");
  }
  if (py::isinstance<py::dict>(obj))
    return plan_from_json(as_order_input([&] { return to_json(obj, "plan"); }), order, "plan");
  throw py::type_error("plan: expected a robopack.Plan or a dict, got " +
                       py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

PlanObj make_plan(std::shared_ptr<const Order> order, Plan plan) {
  arrange::Metrics metrics = arrange::evaluate(*order, plan);
  return PlanObj{std::move(order), std::move(plan), std::move(metrics)};
}

double length_arg(py::handle value, const std::string& name) {
  if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::str>(value) || py::isinstance<py::float_>(value) ||
                                            py::isinstance<py::int_>(value)))
    throw py::type_error(name + ": expected a length in metres (float) or a string with a unit suffix "
                         "mm, cm or m such as '2mm', got " +
                         py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
  double v = 0;
  if (py::isinstance<py::str>(value)) {
    std::string body = value.cast<std::string>();
    double unit = 1.0;
    const auto strip = [&](const char* suffix, double factor) {
      const std::string s(suffix);
      if (unit == 1.0 && body.size() > s.size() && body.compare(body.size() - s.size(), s.size(), s) == 0) {
        body.resize(body.size() - s.size());
        unit = factor;
        return true;
      }
      return false;
    };
    if (!strip("mm", 1e-3) && !strip("cm", 1e-2)) strip("m", 1.0);
    std::size_t used = 0;
    try {
      v = std::stod(body, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != body.size())
      throw Error(name + ": '" + value.cast<std::string>() + "' is not a length (expected e.g. '2mm', '0.1cm' or 0.002)");
    v *= unit;
  } else {
    v = value.cast<double>();
  }
  if (!std::isfinite(v)) throw Error(name + ": must be a finite length");
  if (v < 0) throw Error(name + ": must be >= 0");
  return v;
}

void bind_objects(py::module_& m) {
  bind_order(m);
  bind_metrics(m);
  bind_placement(m);
  bind_plan(m);
}

}  // namespace robopack::python
