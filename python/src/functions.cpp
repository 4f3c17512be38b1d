// robopack.plan, evaluate, generate and report.

#include "backend.hpp"
#include "kwargs.hpp"
#include "objects.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/io/report.hpp"

#include <pybind11/stl.h>

#include <filesystem>
#include <string>

namespace py = pybind11;

namespace robopack::python {


namespace {

const char* kPlanDoc = R"doc(Arrange the items of `order` in its box, as `robopack plan` does; returns a Plan.

order: a robopack.Order, or what robopack.Order() takes (a dict, a JSON string or a path).
The options are `robopack plan`'s, by the same names and with the same defaults:
  seed             random seed (same seed, same plan)
  planner          "robopack" (default), "pso" or "pso-compared"
  clearance        gap kept per side between items and to the walls: metres as a float, or a
                   string with a unit suffix ("2mm", "0.2cm"); default 2 mm; 0: plain loading
  tip_acceleration transport acceleration the packing must bear without items tipping
                   [m/s^2], default 3; 0: no tipping check
  min_support      minimum supported fraction of every item's base, 0..1 (default 0.75)
  cup_diameter     one suction cup the arrangement leaves a face for: a length as clearance
                   (default None: the default cell's cups, 20, 30, 40 and 60 mm, each item
                   held by the largest its orientation leaves a face for; 0: no cup filter)
  max_suction_load the share of the cup's holding force a held motion may reach, (0, 1]
                   (default 0.85)
  brace            brace the arrangement against the transport's last push (default False)
  time_limit       planning budget [s] (default None: the planner's)
  particles, iterations   PSO's swarm size and iterations (default None: the planner's)
An unknown keyword raises TypeError, a bad value ValueError naming the option, a bad order
robopack.OrderError. The GIL is released while planning: Python threads plan in parallel.)doc";

PlanOptions plan_options(std::uint64_t seed, const std::string& planner, py::handle clearance,
                         double tip_acceleration, double min_support, py::handle cup_diameter,
                         double max_suction_load, bool brace, std::optional<double> time_limit,
                         std::optional<int> particles, std::optional<int> iterations) {
  PlanOptions o;
  o.planner = pack::parse_planner(planner == "pso_compared" ? "pso-compared" : planner);
  o.seed = seed;
  o.clearance = length_arg(clearance, "clearance");
  o.tip_acceleration = tip_acceleration;
  o.min_support = min_support;
  if (!cup_diameter.is_none()) o.cup_diameter = length_arg(cup_diameter, "cup_diameter");
  o.max_suction_load = max_suction_load;
  o.brace = brace;
  o.time_limit_s = time_limit;
  o.particles = particles;
  o.iterations = iterations;
  o.validate();
  return o;
}

}  // namespace

PlanOptions plan_options_from(Kwargs& kw) {
  const PlanOptions d;
  const auto length = [&](const char* name, py::object fallback) { return kw.has(name) ? kw.object(name) : fallback; };
  return plan_options(kw.get<std::uint64_t>("seed", d.seed), kw.get<std::string>("planner", std::string(pack::to_string(d.planner))),
                      length("clearance", py::float_(d.clearance)), kw.get<double>("tip_acceleration", d.tip_acceleration),
                      kw.get<double>("min_support", d.min_support), length("cup_diameter", py::none()),
                      kw.get<double>("max_suction_load", d.max_suction_load), kw.get<bool>("brace", d.brace),
                      kw.get<std::optional<double>>("time_limit", std::nullopt),
                      kw.get<std::optional<int>>("particles", std::nullopt),
                      kw.get<std::optional<int>>("iterations", std::nullopt));
}

namespace {

PlanObj plan_fn(py::handle order_in, std::uint64_t seed, const std::string& planner, py::handle clearance,
                double tip_acceleration, double min_support, py::handle cup_diameter, double max_suction_load,
                bool brace, std::optional<double> time_limit, std::optional<int> particles,
                std::optional<int> iterations) {
  const PlanOptions o = plan_options(seed, planner, clearance, tip_acceleration, min_support, cup_diameter,
                                     max_suction_load, brace, time_limit, particles, iterations);
  std::shared_ptr<const Order> order = order_arg(order_in);
  py::gil_scoped_release release;
  Plan p = robopack::plan(*order, o);  // as `robopack plan`: the cup filter, then the planner
  return make_plan(std::move(order), std::move(p));
}

const char* kCompleteDoc = R"doc(Complete a partly packed box, as `robopack plan --keep` does; returns a Plan.

order: as for robopack.plan(). partial: a Plan (or a plan dict, as plan.json holds it) of the
order whose packed items are already in the box (e.g. where a camera saw them): they stay
exactly where it puts them and come first in the sequence; the other items are arranged
around and on them. margin: room kept free around and above each kept item [m], 0..0.05
(e.g. a camera's pose error). The other options are robopack.plan()'s (robopack's planner
only). A kept item more than 5 mm beyond the box raises ValueError naming it.)doc";

PlanObj complete_fn(py::handle order_in, py::handle partial_in, std::uint64_t seed, const std::string& planner,
                    py::handle clearance, double tip_acceleration, double min_support, py::handle cup_diameter,
                    double max_suction_load, bool brace, std::optional<double> time_limit,
                    std::optional<int> particles, std::optional<int> iterations, double margin) {
  const PlanOptions o = plan_options(seed, planner, clearance, tip_acceleration, min_support, cup_diameter,
                                     max_suction_load, brace, time_limit, particles, iterations);
  std::shared_ptr<const Order> order = order_arg(order_in);
  const Plan partial = plan_arg(partial_in, *order);
  py::gil_scoped_release release;
  Plan p = robopack::complete(*order, partial, o, margin);
  return make_plan(std::move(order), std::move(p));
}

MetricsObj evaluate_fn(py::handle order_in, py::handle plan_in) {
  std::shared_ptr<const Order> order = order_arg(order_in);
  const Plan p = plan_arg(plan_in, *order);
  py::gil_scoped_release release;
  return MetricsObj{order, arrange::evaluate(*order, p)};
}

OrderObj generate_fn(int items, std::uint64_t seed, bool paper_box, double not_graspable) {
  arrange::GeneratorOptions g;
  g.items = items;
  g.seed = seed;
  g.paper_box = paper_box;
  g.not_graspable_share = not_graspable;
  g.validate();
  return OrderObj{std::make_shared<const Order>(arrange::generate_order(g)), "generated"};
}

std::string report_fn(py::handle order_in, py::handle plan_in, py::handle path, const std::string& title) {
  std::shared_ptr<const Order> order = order_arg(order_in);
  const Plan p = plan_arg(plan_in, *order);
  const std::string out = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
  io::ReportOptions options;
  options.title = title;
  py::gil_scoped_release release;
  io::write_report(out, *order, p, options);
  return out;
}

}  // namespace

void bind_functions(py::module_& m) {
  const PlanOptions d;
// robopack.plan()'s keywords after `seed` (shared with _check_plan_options).
#define ROBOPACK_PLAN_KWARGS                                                                                 \
  py::kw_only(), py::arg("planner") = std::string(pack::to_string(d.planner)), py::arg("clearance") = d.clearance,                        \
      py::arg("tip_acceleration") = d.tip_acceleration, py::arg("min_support") = d.min_support,             \
      py::arg("cup_diameter") = py::none(), py::arg("max_suction_load") = d.max_suction_load,               \
      py::arg("brace") = d.brace, py::arg("time_limit") = py::none(), py::arg("particles") = py::none(),    \
      py::arg("iterations") = py::none()
  m.def("plan", &plan_fn, kPlanDoc, py::arg("order"), py::arg("seed") = d.seed, ROBOPACK_PLAN_KWARGS);
  m.def("_check_plan_options",
        [](std::uint64_t seed, const std::string& planner, py::handle clearance, double tip_acceleration,
           double min_support, py::handle cup_diameter, double max_suction_load, bool brace,
           std::optional<double> time_limit, std::optional<int> particles, std::optional<int> iterations) {
          plan_options(seed, planner, clearance, tip_acceleration, min_support, cup_diameter, max_suction_load,
                       brace, time_limit, particles, iterations);
        },
        "Raise as robopack.plan() would for these options (TypeError, ValueError); else None.",
        py::arg("seed") = d.seed, ROBOPACK_PLAN_KWARGS);
  m.def("complete", &complete_fn, kCompleteDoc, py::arg("order"), py::arg("partial"), py::arg("seed") = d.seed,
        ROBOPACK_PLAN_KWARGS, py::arg("margin") = 0.0);
#undef ROBOPACK_PLAN_KWARGS
  m.def("evaluate", &evaluate_fn, py::arg("order"), py::arg("plan"),
        R"doc(Measure `plan` (a Plan or a plan dict) for `order`, as `robopack evaluate` does; returns Metrics.)doc");
  const arrange::GeneratorOptions g;
  m.def("generate", &generate_fn, py::kw_only(), py::arg("items") = g.items, py::arg("seed") = g.seed,
        py::arg("paper_box") = g.paper_box, py::arg("not_graspable") = g.not_graspable_share,
        R"doc(A realistic e-commerce order, as `robopack generate` makes it; returns an Order.

items: number of items (1-200); seed: same seed, same order; paper_box: the paper's
320 x 270 x 360 mm box instead of a chosen shipping box; not_graspable: share of items not
graspable from above, 0..1.)doc");
  m.def("report", &report_fn, py::arg("order"), py::arg("plan"), py::arg("path"), py::kw_only(),
        py::arg("title") = "",
        R"doc(Write the HTML report of `plan` for `order` to `path` (one self-contained page, as
`robopack report` writes it; parent folders created, written atomically); returns the path.)doc");
}

}  // namespace robopack::python
