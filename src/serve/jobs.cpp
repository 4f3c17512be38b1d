#include "robopack/serve/jobs.hpp"

#include "robopack/pack/boxes.hpp"
#include "robopack/pack/run.hpp"
#include "robopack/pack/run_folder.hpp"
#include "robopack/serve/requests.hpp"

namespace robopack::serve {

JobOutcome run_job(const nlohmann::json& request, const JobContext& context) {
  // The request was checked when it was accepted; the server's limits need not apply again.
  RequestLimits unlimited;
  unlimited.max_items = 1 << 30;
  unlimited.max_plan_time_s = 1e9;
  const Order order = read_order(request.at("order"), "order", unlimited);
  pack::PackOptions options = read_pack_options(request.value("options", nlohmann::json::object()), "options", unlimited);
  if (!context.reach_cache.empty()) options.reach_cache = context.reach_cache;
  pack::Callbacks callbacks;
  callbacks.progress = [&](const pack::Event& e) {
    if (e.stage_started && context.progress)
      context.progress(std::string(pack::to_string(e.stage)), static_cast<double>(e.stage_number - 1) / e.stages);
  };
  callbacks.cancelled = context.cancelled;
  // One box, or the order shared out over up to options.max_boxes (then box-1/, box-2/, ...).
  const pack::BoxesResult result = pack::run_boxes(order, options, callbacks);
  if (result.interrupted) throw JobCancelled();
  pack::write_boxes_folder(context.folder, order, options, result, "order.json");  // with order.json
  return JobOutcome{std::string(to_string(result.status)), result.summary()};
}

}  // namespace robopack::serve
