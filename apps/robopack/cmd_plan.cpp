#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <memory>
#include <ostream>

namespace robopack::cli {

void add_plan_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, output;
    PlanningArgs planning;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "Arrange the items of an order in its container");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Plan file to write (JSON)")->required();
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = run_planner(order, args->planning, io.err);
    const arrange::Metrics metrics = arrange::evaluate(order, plan);
    io::write_text_file(args->output, io::plan_to_json(order, plan, &metrics).dump(2) + "\n");
    io.out << plan.summary.planner << ": packed " << metrics.items_packed << " of "
           << metrics.items_total << " items in " << plan.summary.time_s << " s"
           << (plan.summary.success ? "" : " (FAILED: " + plan.summary.message + ")") << "; wrote "
           << args->output << "\n";
  });
}

}  // namespace robopack::cli
