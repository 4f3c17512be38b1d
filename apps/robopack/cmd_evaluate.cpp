#include "commands.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <ostream>
#include <string>

namespace robopack::cli {

// robopack evaluate ORDER PLAN [--json]: every metric of a plan (the paper's terms and
// robopack's precise measures) as a table, or as JSON (docs/formats.md, "Metrics").
void add_evaluate_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, plan;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd =
      app.add_subcommand("evaluate", "Measure a plan: the paper's terms and robopack's metrics");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("PLAN", args->plan, "Plan file (JSON)")->required();
  cmd->add_flag("--json", args->json, "Print the metrics as JSON");
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = io::read_plan_file(args->plan, order);
    const arrange::Metrics metrics = arrange::evaluate(order, plan);
    const Status status = arrange::status_of(metrics);
    io.report(status);
    if (args->json) {
      nlohmann::json j = io::metrics_to_json(order, metrics);
      j["status"] = std::string(to_string(status));
      io.out << j.dump(2) << "\n";
    } else {
      io.out << io::metrics_table(order, metrics) << "status: " << to_string(status) << "\n";
    }
  });
}

}  // namespace robopack::cli
