#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <filesystem>
#include <memory>
#include <ostream>

namespace robopack::cli {

// The main job: plan the order, evaluate the plan, write the run folder.
void add_pack_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, output = "out";
    PlanningArgs planning;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("pack", "Plan an order end to end and write a run folder");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Run folder to write")->capture_default_str();
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io] {
    namespace fs = std::filesystem;
    const Order order = io::read_order_file(args->order);
    const Plan plan = run_planner(order, args->planning, io.err);
    const arrange::Metrics metrics = arrange::evaluate(order, plan);
    const fs::path dir = args->output;
    io::write_text_file(dir / "plan.json", io::plan_to_json(order, plan, &metrics).dump(2) + "\n");
    io::write_text_file(dir / "metrics.json", io::metrics_to_json(order, metrics).dump(2) + "\n");
    io.out << "order: " << (order.name.empty() ? args->order : order.name) << " ("
           << order.items.size() << " items)\n"
           << "planner: " << plan.summary.planner << ", seed " << plan.summary.seed << ", "
           << plan.summary.time_s << " s\n\n"
           << io::metrics_table(order, metrics) << "\nwrote " << (dir / "plan.json").string()
           << " and " << (dir / "metrics.json").string() << "\n";
  });
}

}  // namespace robopack::cli
