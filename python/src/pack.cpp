// robopack.pack (the whole job, pack::run), robopack.verify (the physics check) and their results.

#include "backend.hpp"
#include "json_py.hpp"
#include "kwargs.hpp"
#include "objects.hpp"

#include "robopack/robopack.hpp"

#include <pybind11/stl.h>

#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace robopack::python {

namespace {

/// robopack.PackResult: what pack::run returned, with the JSON of each file the CLI writes.
/// A result unpickled in another process keeps the JSON but not the native result (write()
/// then refuses: pass out_dir to pack()).
struct PackResultObj {
  std::shared_ptr<const Order> order;                   // the order as packed (in the chosen box, if any)
  std::string source;                                   // the order's file, as pack.json names it
  std::shared_ptr<const pack::PackOptions> options;     // null when unpickled
  std::shared_ptr<const pack::PackResult> result;       // null when unpickled
  PlanObj plan;
  std::string status, summary;
  std::vector<std::pair<std::string, std::string>> stages;  // stage -> status
  std::vector<std::string> files;                       // the run folder's, once written
  nlohmann::json pack, verify, execution, trajectories;   // null when the stage did not run
  std::optional<std::string> report_html;
};

PackResultObj make_result(std::shared_ptr<const Order> given, std::string source,
                          std::shared_ptr<const pack::PackOptions> options, std::shared_ptr<const pack::PackResult> r,
                          std::vector<std::string> files) {
  // The order the plan is of (pack::packed_order): in a chosen box, or one box's share.
  std::shared_ptr<const Order> order = r->order.items.empty() ? std::move(given) : std::make_shared<const Order>(r->order);
  PackResultObj o{order, std::move(source), options, r, PlanObj{order, r->plan, r->metrics}, std::string(to_string(r->status)),
                  r->summary(), {}, std::move(files), {}, {}, {}, {}, r->report_html};
  for (const auto& [stage, status] : r->stage_status)
    o.stages.emplace_back(std::string(pack::to_string(stage)), std::string(to_string(status)));
  o.pack = pack::pack_json(*order, *options, *r, o.source, o.files);
  if (r->verify) o.verify = sim::verify_to_json(*r->verify, r->verify_options);
  if (r->execution) o.execution = sim::execution_to_json(*r->execution, r->execute_options);
  if (r->trajectories) o.trajectories = *r->trajectories;
  return o;
}

/// The job's callbacks: progress to a Python callable, and Ctrl-C (or an exception the
/// callable raised) stopping the job at its next check. Called on the planning thread with
/// the GIL released; each call takes the GIL for the time it needs it.
struct PythonCallbacks {
  py::object progress;  // None or callable(dict)
  bool stop = false;    // a Python exception is pending in this thread

  pack::Callbacks callbacks() {
    pack::Callbacks cb;
    if (!progress.is_none())
      cb.progress = [this](const pack::Event& e) {
        py::gil_scoped_acquire gil;
        if (stop) return;
        try {
          progress(py::dict(py::arg("stage") = std::string(pack::to_string(e.stage)),
                            py::arg("stage_number") = e.stage_number, py::arg("stages") = e.stages,
                            py::arg("started") = e.stage_started, py::arg("text") = e.text));
        } catch (py::error_already_set& err) {
          err.restore();  // re-raised after the job stops
          stop = true;
        }
      };
    cb.cancelled = [this] {
      if (stop) return true;
      py::gil_scoped_acquire gil;
      // Runs Python's signal handlers (main thread only): Ctrl-C raises KeyboardInterrupt here.
      if (PyErr_CheckSignals() != 0) stop = true;
      return stop;
    };
    return cb;
  }
};

std::string fspath(py::handle p) { return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>(); }

const char* kPackDoc = R"doc(The whole job on one order, as `robopack pack` runs it; returns a PackResult.

Stages: arrange (candidates planned and screened in physics), motion (the robot's motions,
checked densely), verify (the physics check), execute (the simulated robot), report (HTML).
out_dir: write the run folder there as `robopack pack -o` does (plan.json, pack.json, ...;
written whole at the end or not at all); None: keep everything in the result only.
Options: robopack.plan()'s (seed, clearance, ...) and `robopack pack`'s, by the same names
and defaults:
  cell             robot cell file; None: the bundled one
  boxes            offered box sizes, a list of (width, depth, height) lengths: pack into the
                   smallest that takes every item the cup can hold (the largest if none does;
                   PackResult.box says which); None: the order's container
  motion, verify, execute, report   the stages (True; execute needs motion)
  candidates       physics-screened candidates, seeds seed, seed+1, ... (None: 3; with
                   verify=False: 1)
  feedback_rounds  further candidates with the physics feedback (None: 8; 0 when
                   candidates=1 or verify=False and neither is given)
  replan_rounds    arrangement + motion rounds (3)
  fallback_clearance  a length, "none" or None (3/4 of clearance)
  brace_fallback   screen braced candidates last (True)
  reach_cache      the reachability map's cache file (None: in the temporary folder)
  progress         callable(dict(stage, stage_number, stages, started, text)) or None
The GIL is released while the job runs. Ctrl-C stops it at the next stage or candidate and
raises KeyboardInterrupt; nothing is written then. An exception raised by `progress` stops
it the same way and is re-raised.)doc";

}  // namespace

/// pack()'s keywords (pack_boxes()'s with `boxes_call`: max_boxes too, required): the job's
/// options (checked) and the progress callable.
std::pair<std::shared_ptr<pack::PackOptions>, py::object> pack_args(py::dict kwargs, bool boxes_call = false) {
  Kwargs kw(kwargs, boxes_call ? "pack_boxes" : "pack");
  auto options = std::make_shared<pack::PackOptions>();
  pack::PackOptions& o = *options;
  o.plan = plan_options_from(kw);
  if (boxes_call) {
    if (!kw.has("max_boxes")) throw py::type_error("pack_boxes() missing the keyword argument 'max_boxes'");
    o.max_boxes = kw.get<int>("max_boxes", 1);
  }
  if (auto v = kw.object("cell"); !v.is_none()) o.cell = fspath(v);
  if (auto v = kw.object("boxes"); !v.is_none()) {
    if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
      throw py::type_error("boxes: expected a list of (width, depth, height) lengths");
    for (py::handle b : v) {
      const std::string name = "boxes[" + std::to_string(o.boxes.size()) + "]";
      if (!py::isinstance<py::sequence>(b) || py::isinstance<py::str>(b) || py::len(b) != 3)
        throw py::type_error(name + ": expected (width, depth, height), three lengths");
      const py::sequence side = py::reinterpret_borrow<py::sequence>(b);
      o.boxes.emplace_back(length_arg(side[0], name), length_arg(side[1], name), length_arg(side[2], name));
    }
  }
  o.motion = kw.get<bool>("motion", o.motion);
  o.verify = kw.get<bool>("verify", o.verify);
  o.execute = kw.get<bool>("execute", o.execute) && o.motion;
  o.report = kw.get<bool>("report", o.report);
  o.replan_rounds = kw.get<int>("replan_rounds", o.replan_rounds);
  const std::optional<int> candidates = kw.get<std::optional<int>>("candidates", std::nullopt);
  const std::optional<int> feedback = kw.get<std::optional<int>>("feedback_rounds", std::nullopt);
  // As `robopack pack`: candidates=1 alone plans once; the screening is a physics check, so
  // verify=False turns it off too unless candidates or feedback_rounds is given.
  if (candidates) o.candidates = *candidates;
  if (feedback) o.feedback_rounds = *feedback;
  if (o.candidates == 1 && !feedback) o.feedback_rounds = 0;
  if (!o.verify && !candidates && !feedback) {
    o.candidates = 1;
    o.feedback_rounds = 0;
  }
  if (auto v = kw.object("fallback_clearance"); !v.is_none()) {
    if (py::isinstance<py::str>(v) && v.cast<std::string>() == "none")
      o.clearance_fallback = false;
    else
      o.fallback_clearance = length_arg(v, "fallback_clearance");
  }
  o.brace_fallback = kw.get<bool>("brace_fallback", o.brace_fallback);
  if (auto v = kw.object("reach_cache"); !v.is_none()) o.reach_cache = fspath(v);
  py::object progress = kw.object("progress");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) throw py::type_error("progress: expected a callable or None");
  kw.finish();
  o.validate();
  return {options, progress};
}

PackResultObj pack_fn(py::handle order_in, py::object out_dir, py::kwargs kwargs) {
  auto [options, progress] = pack_args(kwargs);
  const pack::PackOptions& o = *options;
  PythonCallbacks cbs{progress};
  std::shared_ptr<const Order> order = order_arg(order_in);
  const std::string source = order_source(order_in);
  const std::optional<std::string> dir = out_dir.is_none() ? std::nullopt : std::optional<std::string>(fspath(out_dir));
  const pack::Callbacks callbacks = cbs.callbacks();
  std::shared_ptr<pack::PackResult> r;
  std::vector<std::string> files;
  {
    py::gil_scoped_release release;
    r = std::make_shared<pack::PackResult>(pack::run(*order, o, callbacks));
    // Stopped by Ctrl-C or by the progress callable: its exception is raised below and
    // nothing is written.
    if (dir && !cbs.stop) files = pack::write_run_folder(*dir, *order, o, *r, source);
  }
  if (cbs.stop) {
    if (PyErr_Occurred()) throw py::error_already_set();
    throw Error("pack: stopped");
  }
  return make_result(order, source, options, r, std::move(files));
}

/// robopack.BoxesResult: what pack::run_boxes returned, one PackResult per box.
struct BoxesResultObj {
  std::string status, summary;
  bool split = false;
  std::vector<PackResultObj> boxes;
  std::vector<std::string> unpacked;  // the ids of the items no box holds
  std::vector<std::string> files;     // the run folder's, once written
  nlohmann::json pack;                // pack.json
  std::shared_ptr<const Order> order; // the order as given
  std::string source;
  std::shared_ptr<const pack::PackOptions> options;  // null when unpickled
  std::shared_ptr<const pack::BoxesResult> result;   // null when unpickled
};

/// The files of box k among a split run folder's ("box-K/NAME" -> "NAME").
std::vector<std::string> box_files(const std::vector<std::string>& files, bool split, std::size_t k) {
  if (!split) return files;
  const std::string prefix = "box-" + std::to_string(k + 1) + "/";
  std::vector<std::string> out;
  for (const std::string& f : files)
    if (f.rfind(prefix, 0) == 0) out.push_back(f.substr(prefix.size()));
  return out;
}

void describe(BoxesResultObj& o) {
  const pack::BoxesResult& r = *o.result;
  o.status = std::string(to_string(r.status));
  o.summary = r.summary();
  o.split = r.split;
  o.boxes.clear();
  for (std::size_t k = 0; k < r.boxes.size(); ++k)
    o.boxes.push_back(make_result(o.order, o.source, o.options, std::make_shared<const pack::PackResult>(r.boxes[k]),
                                  box_files(o.files, r.split, k)));
  o.unpacked.clear();
  for (const int i : r.unpacked) o.unpacked.push_back(o.order->items[static_cast<std::size_t>(i)].id);
  o.pack = r.split ? pack::boxes_json(*o.order, *o.options, r, o.source, o.files)
                   : pack::pack_json(*o.order, *o.options, r.boxes.front(), o.source, o.files);
}

const char* kPackBoxesDoc = R"doc(The whole job over at most max_boxes boxes, as `robopack pack --max-boxes` runs it.

When robopack's planner does not pack every item the cup can hold in one box (the one chosen
from `boxes`, else the order's container), the items are shared out over boxes of that size
and the whole job runs on each share; else the one job runs. Returns a BoxesResult: `boxes`,
one PackResult per box; `unpacked`, the ids of the items no box holds; `split`. out_dir:
write the run folder as the CLI does (box-1/, box-2/, ... and pack.json when split). The
other options are pack()'s.)doc";

BoxesResultObj pack_boxes_fn(py::handle order_in, py::object out_dir, py::kwargs kwargs) {
  auto [options, progress] = pack_args(kwargs, /*boxes_call=*/true);
  PythonCallbacks cbs{progress};
  BoxesResultObj o;
  o.order = order_arg(order_in);
  o.source = order_source(order_in);
  o.options = options;
  const std::optional<std::string> dir = out_dir.is_none() ? std::nullopt : std::optional<std::string>(fspath(out_dir));
  const pack::Callbacks callbacks = cbs.callbacks();
  {
    py::gil_scoped_release release;
    auto r = std::make_shared<pack::BoxesResult>(pack::run_boxes(*o.order, *options, callbacks));
    if (dir && !cbs.stop) o.files = pack::write_boxes_folder(*dir, *o.order, *options, *r, o.source);
    o.result = std::move(r);
  }
  if (cbs.stop) {
    if (PyErr_Occurred()) throw py::error_already_set();
    throw Error("pack_boxes: stopped");
  }
  describe(o);
  return o;
}

void bind_boxes(py::module_& m) {
  using B = BoxesResultObj;
  py::class_<B>(m, "BoxesResult", "What robopack.pack_boxes() found: one PackResult per box.")
      .def_readonly("status", &B::status, "\"ok\", \"partial\" or \"failed\": the worst of the boxes' (partial while an item is in no box).")
      .def_readonly("summary", &B::summary, "One line, e.g. \"ok: 11 of 11 items packed in 2 boxes\".")
      .def_readonly("split", &B::split, "The order was shared out over several boxes.")
      .def_readonly("boxes", &B::boxes, "One PackResult per box; each one's plan is of its box's items.")
      .def_readonly("unpacked", &B::unpacked, "The ids of the items no box holds.")
      .def_readonly("files", &B::files, "The run folder's files (relative paths) when out_dir was given, else [].")
      .def("to_dict", [](const B& b) { return from_json(b.pack); }, "pack.json (robopack.boxes/1 when split).")
      .def("write", [](B& b, py::handle dir) {
        if (!b.result) throw Error("write: this BoxesResult came from another process; pass out_dir to pack_boxes() there");
        const std::string d = fspath(dir);
        {
          py::gil_scoped_release release;
          b.files = pack::write_boxes_folder(d, *b.order, *b.options, *b.result, b.source);
        }
        describe(b);
        return b.files;
      }, py::arg("out_dir"), "Write the run folder as `robopack pack --max-boxes` does; returns its files.")
      .def("__repr__", [](const B& b) { return "<robopack.BoxesResult " + b.summary + ">"; })
      .def(py::pickle(
          [](const B& b) {
            return py::make_tuple(b.status, b.summary, b.split, py::cast(b.boxes), b.unpacked, b.files, b.pack.dump());
          },
          [](const py::tuple& t) {
            if (t.size() != 7) throw Error("BoxesResult: bad pickle");
            B b;
            b.status = t[0].cast<std::string>();
            b.summary = t[1].cast<std::string>();
            b.split = t[2].cast<bool>();
            b.boxes = t[3].cast<std::vector<PackResultObj>>();
            b.unpacked = t[4].cast<std::vector<std::string>>();
            b.files = t[5].cast<std::vector<std::string>>();
            b.pack = nlohmann::json::parse(t[6].cast<std::string>());
            return b;
          }));
  m.def("pack_boxes", &pack_boxes_fn, kPackBoxesDoc, py::arg("order"), py::arg("out_dir") = py::none());
}

/// robopack.VerifyResult: the physics check of a plan.
struct VerifyObj {
  std::string status;
  sim::VerifyResult result;
  nlohmann::json json;  // verify.json
};

const char* kVerifyDoc = R"doc(The physics check of `plan` for `order` in MuJoCo, as `robopack verify` runs it.

Every packed item is released just above its planned pose in the packing sequence and
settles, then the box is transported; returns a VerifyResult (to_dict(): `robopack verify
--json`). Options, as `robopack verify`'s (SI units): friction, impratio, timestep [s],
acceleration (the transport's [m/s^2], +a then -a along x then y, 0.3 s each; default 3),
transport (False: none), tolerance [m], angle_tolerance [rad], release_gap (a length).
The GIL is released while it runs.)doc";

VerifyObj verify_fn(py::handle order_in, py::handle plan_in, py::kwargs kwargs) {
  Kwargs kw(kwargs, "verify");
  sim::VerifyOptions o;
  o.friction = kw.get<double>("friction", o.friction);
  o.impratio = kw.get<double>("impratio", o.impratio);
  o.timestep = kw.get<double>("timestep", o.timestep);
  const double a = kw.get<double>("acceleration", 3.0);
  if (!(a >= 0)) throw Error("acceleration: must be >= 0");
  o.transport.clear();
  if (kw.get<bool>("transport", true) && a > 0)
    o.transport = {{Vec2(a, 0.0), 0.3}, {Vec2(-a, 0.0), 0.3}, {Vec2(0.0, a), 0.3}, {Vec2(0.0, -a), 0.3}};
  o.position_tolerance = kw.get<double>("tolerance", o.position_tolerance);
  o.orientation_tolerance = kw.get<double>("angle_tolerance", o.orientation_tolerance);
  if (kw.has("release_gap")) o.release_gap = length_arg(kw.object("release_gap"), "release_gap");
  kw.finish();
  o.validate();
  std::shared_ptr<const Order> order = order_arg(order_in);
  const Plan p = plan_arg(plan_in, *order);
  VerifyObj v;
  {
    py::gil_scoped_release release;
    v.result = robopack::verify(*order, p, o);
  }
  v.status = std::string(to_string(sim::status_of(v.result)));
  v.json = sim::verify_to_json(v.result, o);
  return v;
}

void bind_verify(py::module_& m) {
  py::class_<VerifyObj>(m, "VerifyResult", "The physics check's result (verify.json).")
      .def_readonly("status", &VerifyObj::status,
                    "\"ok\" (every item within tolerance, stable), \"partial\" or \"failed\" (the simulation failed).")
      .def_property_readonly("items_checked", [](const VerifyObj& v) { return v.result.items_checked; })
      .def_property_readonly("items_within_tolerance", [](const VerifyObj& v) { return v.result.items_within_tolerance; })
      .def_property_readonly("toppled_items", [](const VerifyObj& v) { return v.result.toppled_items; })
      .def_property_readonly("max_displacement", [](const VerifyObj& v) { return v.result.max_displacement; },
                             "Largest displacement of an item from its planned pose [m].")
      .def_property_readonly("stable", [](const VerifyObj& v) { return v.result.stable; })
      .def_property_readonly("message", [](const VerifyObj& v) { return v.result.message; })
      .def("to_dict", [](const VerifyObj& v) { return from_json(v.json); }, "As `robopack verify --json` prints it.")
      .def("__repr__", [](const VerifyObj& v) {
        return "<robopack.VerifyResult " + v.status + ": " + std::to_string(v.result.items_within_tolerance) + " of " +
               std::to_string(v.result.items_checked) + " within tolerance>";
      });
  m.def("verify", &verify_fn, kVerifyDoc, py::arg("order"), py::arg("plan"));
}

void bind_pack(py::module_& m) {
  bind_verify(m);
  using R = PackResultObj;
  const auto json_or_none = [](const nlohmann::json& j) { return j.is_null() ? py::object(py::none()) : from_json(j); };
  py::class_<R>(m, "PackResult", "What robopack.pack() found: the kept plan and each stage's result, with its status.")
      .def_readonly("status", &R::status, "\"ok\", \"partial\" or \"failed\": the worst of the stages' (pack.json's status).")
      .def_readonly("summary", &R::summary, "One line, e.g. \"ok: 11 of 11 packed, 11 motions, physics 11 of 11\".")
      .def_readonly("plan", &R::plan, "The kept Plan (plan.json).")
      .def_property_readonly("metrics", [](const R& r) { return MetricsObj{r.plan.order, r.plan.metrics}; },
                             "The kept plan's Metrics (metrics.json).")
      .def_property_readonly("stages", [](const R& r) {
        py::dict d;
        for (const auto& [stage, status] : r.stages) d[py::str(stage)] = status;
        return d;
      }, "Each stage that ran and its status, in order.")
      .def_property_readonly("box", [json_or_none](const R& r) { return json_or_none(r.pack.value("box", nlohmann::json())); },
                             "The box chosen from the offered `boxes` as pack.json holds it (chosen: its index, "
                             "None if none takes every item and the largest was used; size_m), or None.")
      .def_readonly("files", &R::files, "The run folder's files (relative paths) when out_dir was given, else [].")
      .def_property_readonly("verify", [json_or_none](const R& r) { return json_or_none(r.verify); },
                             "The physics check as verify.json holds it, or None when it did not run.")
      .def_property_readonly("execution", [json_or_none](const R& r) { return json_or_none(r.execution); },
                             "The simulated robot's execution as execute.json holds it, or None.")
      .def_property_readonly("trajectories", [json_or_none](const R& r) { return json_or_none(r.trajectories); },
                             "The robot's motions as trajectories.json holds them, or None.")
      .def_readonly("report_html", &R::report_html, "The report page (report.html), or None.")
      .def("to_dict", [](const R& r) { return from_json(r.pack); }, "pack.json: status, stages, files, options, candidates.")
      .def("write", [](R& r, py::handle dir) {
        if (!r.result) throw Error("write: this PackResult came from another process; pass out_dir to pack() there");
        const std::string d = fspath(dir);
        {
          py::gil_scoped_release release;
          r.files = pack::write_run_folder(d, *r.order, *r.options, *r.result, r.source);
        }
        r.pack = pack::pack_json(*r.order, *r.options, *r.result, r.source, r.files);
        return r.files;
      }, py::arg("out_dir"), "Write the run folder as `robopack pack -o` does; returns its files.")
      .def("__repr__", [](const R& r) { return "<robopack.PackResult " + r.summary + ">"; })
      .def(py::pickle(
          [](const R& r) {
            const auto text = [](const nlohmann::json& j) { return j.dump(); };
            py::list stages;
            for (const auto& [stage, status] : r.stages) stages.append(py::make_tuple(stage, status));
            return py::make_tuple(io::order_to_json(*r.order).dump(), r.source, io::plan_to_json(*r.order, r.plan.plan).dump(),
                                  r.status, r.summary, stages, r.files, text(r.pack), text(r.verify),
                                  text(r.execution), text(r.trajectories), r.report_html);
          },
          [](const py::tuple& t) {
            if (t.size() != 12) throw Error("PackResult: bad pickle");
            auto order = as_order_input([&] {
              return std::make_shared<const Order>(io::parse_order(nlohmann::json::parse(t[0].cast<std::string>()), "pickled order"));
            });
            R r;
            r.order = order;
            r.source = t[1].cast<std::string>();
            r.plan = make_plan(order, io::parse_plan(nlohmann::json::parse(t[2].cast<std::string>()), *order, "pickled plan"));
            r.status = t[3].cast<std::string>();
            r.summary = t[4].cast<std::string>();
            for (py::handle s : t[5].cast<py::list>()) {
              const auto p = s.cast<py::tuple>();
              r.stages.emplace_back(p[0].cast<std::string>(), p[1].cast<std::string>());
            }
            r.files = t[6].cast<std::vector<std::string>>();
            r.pack = nlohmann::json::parse(t[7].cast<std::string>());
            r.verify = nlohmann::json::parse(t[8].cast<std::string>());
            r.execution = nlohmann::json::parse(t[9].cast<std::string>());
            r.trajectories = nlohmann::json::parse(t[10].cast<std::string>());
            r.report_html = t[11].cast<std::optional<std::string>>();
            return r;
          }));
  m.def("pack", &pack_fn, kPackDoc, py::arg("order"), py::arg("out_dir") = py::none());
  bind_boxes(m);
  m.def("_check_pack_options", [](py::kwargs kw) { pack_args(kw); },
        "Raise as robopack.pack() would for these options (TypeError, ValueError); else None.");
}

}  // namespace robopack::python
