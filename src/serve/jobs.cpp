#include "robopack/serve/jobs.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/report.hpp"
#include "robopack/serve/requests.hpp"

namespace robopack::serve {

JobOutcome run_job(const nlohmann::json& request, const JobContext& context) {
  RequestLimits unlimited;
  unlimited.max_items = 1 << 30;
  unlimited.max_plan_time_s = 1e9;
  const Order order = read_order(request.at("order"), "order", unlimited);
  const JobSettings settings =
      read_job_settings(request.value("options", nlohmann::json::object()), "options", unlimited);
  auto check = [&] {
    if (context.cancelled && context.cancelled()) throw JobCancelled();
  };
  auto progress = [&](const std::string& stage, double f) {
    if (context.progress) context.progress(stage, f);
  };
  check();
  progress("plan", 0);
  const nlohmann::json plan_file = plan_json(order, settings.plan, [&](double f) { progress("plan", f); });
  const Plan plan = io::parse_plan(plan_file, order, "plan");
  const arrange::Metrics metrics = arrange::evaluate(order, plan);
  io::write_text_file(context.folder / "order.json", io::order_to_json(order).dump(2) + "\n");
  io::write_text_file(context.folder / "plan.json", plan_file.dump(2) + "\n");
  io::write_text_file(context.folder / "metrics.json", io::metrics_to_json(order, metrics).dump(2) + "\n");
  check();
  if (settings.report && !io::embedded_viewer_js().empty()) {
    progress("report", 0);
    io::write_report(context.folder / "report.html", order, plan);
  }
  const bool all = metrics.items_packed == metrics.items_total;
  JobOutcome out;
  out.status = all ? "ok" : (metrics.items_packed > 0 ? "partial" : "failed");
  out.summary = "packed " + std::to_string(metrics.items_packed) + " of " + std::to_string(metrics.items_total) +
                " items, utilisation " + std::to_string(static_cast<int>(100 * metrics.utilization + 0.5)) + " %";
  if (settings.motion || settings.verify || settings.execute)
    out.summary += "; motion, physics check and execution not run (this server plans and reports only)";
  return out;
}

}  // namespace robopack::serve
