// run(): the whole job, the stages in order; the result's summary.
#include "robopack/pack/run.hpp"

#include "robopack/core/error.hpp"

#include <chrono>
#include <sstream>

namespace robopack::pack {

std::string_view to_string(Stage s) {
  switch (s) {
    case Stage::arrange: return "arrange";
    case Stage::motion: return "motion";
    case Stage::verify: return "verify";
    case Stage::execute: return "execute";
    case Stage::report: return "report";
  }
  return "arrange";
}

PackResult run(const Order& order, const PackOptions& options, const Callbacks& callbacks) {
  if (options.max_boxes > 1)
    throw Error("pack options: max_boxes: " + std::to_string(options.max_boxes) +
                " boxes need pack::run_boxes(); pack::run() packs one box");
  return run(prepare(order, options), callbacks);
}

PackResult run(const Setup& s, const Callbacks& callbacks) {
  const PackOptions& options = s.options;
  PackResult r;
  r.order = s.order;
  r.box = s.box;
  using StageFn = void (*)(const Setup&, PackResult&, const Callbacks&);
  struct Step {
    Stage stage;
    bool on;
    StageFn fn;
  };
  const Step steps[] = {{Stage::arrange, true, &arrange},
                        {Stage::motion, options.motion, &check_motions},
                        {Stage::verify, options.verify, &verify},
                        {Stage::execute, options.execute, &execute},
                        {Stage::report, options.report, &report}};
  for (const Step& step : steps) {
    if (!step.on) continue;
    if (r.interrupted || (callbacks.cancelled && callbacks.cancelled())) {
      r.interrupted = true;
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    step.fn(s, r, callbacks);
    r.stage_wall_time_s.emplace_back(step.stage,
                                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  r.status = r.stage_status.empty() ? Status::failed : Status::ok;
  for (const auto& [stage, status] : r.stage_status) r.status = worst(r.status, status);
  return r;
}

std::string PackResult::summary() const {
  std::ostringstream o;
  o << to_string(status) << (interrupted ? " (interrupted)" : "") << ": " << metrics.items_packed << " of "
    << metrics.items_total << " items packed";
  if (motions) o << ", " << motions->succeeded << " of " << motions->attempted << " with valid motions";
  if (verify) o << ", physics check " << verify->items_within_tolerance << " of " << verify->items_checked << " within tolerance";
  if (execution)
    o << ", the robot placed " << execution->items_placed_ok << " of " << execution->items_total << " within tolerance";
  return o.str();
}

}  // namespace robopack::pack
