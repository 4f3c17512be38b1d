#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/complete.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace robopack::cli {

namespace {

/// PLAN with `suffix` before its extension: plan.json -> plan<suffix>.json.
std::filesystem::path with_suffix(const std::filesystem::path& plan, const std::string& suffix) {
  std::filesystem::path p = plan;
  const std::string ext = p.has_extension() ? p.extension().string() : std::string(".json");
  p.replace_extension();
  p += suffix + ext;
  return p;
}

}  // namespace

void add_plan_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, output, boxes, order_output, keep;
    int max_boxes = 0;
    PlanningArgs planning;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("plan", "Arrange the items of an order in its container");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Plan file to write (JSON)")->required();
  add_planning_options(*cmd, args->planning);
  auto* boxes = cmd->add_option("--boxes", args->boxes,
                                "Offered box sizes W x D x H, comma-separated, in m or with a unit suffix "
                                "(e.g. 320x270x360mm,0.4x0.3x0.3): use the smallest that takes every item; "
                                "also writes PLAN's order in that box as <PLAN>.order.json (or --order-output)");
  auto* order_output = cmd->add_option("--order-output", args->order_output,
                                       "With --boxes: the file to write the order in the chosen box to (default: "
                                       "<PLAN>.order.json beside the plan)");
  order_output->needs(boxes);
  auto* multi = cmd->add_option("--max-boxes", args->max_boxes,
                                "Split the order over at most N boxes of its container's size; writes "
                                "<PLAN>-boxK.json and <PLAN>-boxK.order.json for each box K used")
                    ->check(CLI::Range(1, 1000));
  boxes->excludes(multi);
  auto* keep = cmd->add_option("--keep", args->keep,
                               "Complete a partly packed box: the items this plan of ORDER packs stay exactly "
                               "where it puts them (e.g. as a camera saw them), the rest is planned around and "
                               "on them; the plan's sequence lists the kept items first");
  keep->excludes(boxes);
  keep->excludes(multi);
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const std::filesystem::path out = args->output;
    std::vector<std::filesystem::path> inputs = {args->order};
    if (!args->keep.empty()) inputs.emplace_back(args->keep);
    io::refuse_overwriting_inputs(out, inputs, "-o");
    if (!args->boxes.empty() || args->max_boxes > 0) {
      const std::string opt = !args->boxes.empty() ? "--boxes" : "--max-boxes";
      if (args->planning.planner != "robopack")
        throw Error(opt + ": works with --planner robopack only (got '" + args->planning.planner + "')");
    }
    if (!args->boxes.empty()) {
      const std::vector<Vec3> sizes = parse_box_list(args->boxes);
      const std::filesystem::path order_out =
          args->order_output.empty() ? with_suffix(out, ".order") : std::filesystem::path(args->order_output);
      io::refuse_overwriting_inputs(order_out, inputs,
                                    args->order_output.empty() ? "--boxes: the chosen box's order (name another "
                                                                 "with --order-output)"
                                                               : "--order-output");
      if (std::filesystem::weakly_canonical(order_out) == std::filesystem::weakly_canonical(out))
        throw Error("--order-output: '" + order_out.string() + "' is the plan's own file (-o)");
      const arrange::CupFilter cup = cup_filter(order, args->planning);
      arrange::PlannerOptions po = robopack_options(args->planning, io.err);
      po.cups = cup.cups;
      arrange::BoxChoice c = arrange::plan_smallest_box(cup.order, sizes, po);
      arrange::apply_cup_filter(cup, order, c.plan);
      Order chosen = order;
      if (c.box >= 0) {
        chosen.container.size = sizes[static_cast<std::size_t>(c.box)];
      } else {  // The plan is in the largest offered box.
        chosen.container.size = sizes.front();
        for (const Vec3& s : sizes)
          if (s.prod() >= chosen.container.size.prod()) chosen.container.size = s;
      }
      const arrange::Metrics m = arrange::evaluate(chosen, c.plan);
      io::write_text_file(out, io::plan_to_json(chosen, c.plan, &m).dump(2) + "\n");
      io::write_text_file(order_out, io::order_to_json(chosen).dump(2) + "\n");
      if (c.box >= 0)
        io.out << "box " << c.box + 1 << " of " << sizes.size() << " offered (" << size_mm(chosen.container.size)
               << ") is the smallest that takes all " << m.items_total << " items";
      else
        io.out << "no offered box takes all " << m.items_total << " items; the largest ("
               << size_mm(chosen.container.size) << ") takes " << m.items_packed;
      io.out << "; utilisation " << std::lround(100 * m.utilization) << " %; wrote " << out.string() << " and "
             << order_out.string() << "\n";
      io.report(arrange::status_of(m));
      return;
    }
    if (args->max_boxes > 0) {
      for (int k = 1; k <= args->max_boxes; ++k) {
        const std::string suffix = "-box" + std::to_string(k);
        io::refuse_overwriting_inputs(with_suffix(out, suffix), inputs, "--max-boxes: box " + std::to_string(k) + "'s plan");
        io::refuse_overwriting_inputs(with_suffix(out, suffix + ".order"), inputs,
                                      "--max-boxes: box " + std::to_string(k) + "'s order");
      }
      // The boxes' orders carry the orientations the cup filter leaves.
      const arrange::CupFilter cup = cup_filter(order, args->planning);
      arrange::PlannerOptions po = robopack_options(args->planning, io.err);
      po.cups = cup.cups;
      arrange::MultiPlan mp = arrange::plan_multi(cup.order, po, args->max_boxes);
      for (std::size_t k = 0; k < mp.plans.size(); ++k) arrange::assign_cups(mp.orders[k], cup.cups, mp.plans[k]);
      for (std::size_t k = 0; k < mp.plans.size(); ++k) {
        const std::string suffix = "-box" + std::to_string(k + 1);
        const std::filesystem::path plan_out = with_suffix(out, suffix), order_out = with_suffix(out, suffix + ".order");
        const arrange::Metrics m = arrange::evaluate(mp.orders[k], mp.plans[k]);
        io::write_text_file(plan_out, io::plan_to_json(mp.orders[k], mp.plans[k], &m).dump(2) + "\n");
        io::write_text_file(order_out, io::order_to_json(mp.orders[k]).dump(2) + "\n");
        if (arrange::status_of(m) == Status::failed) io.report(Status::failed);
        io.out << "box " << k + 1 << ": " << m.items_packed << " items, utilisation "
               << std::lround(100 * m.utilization) << " %; wrote " << plan_out.string() << " and "
               << order_out.string() << "\n";
      }
      io.out << mp.plans.size() << " box" << (mp.plans.size() == 1 ? "" : "es") << " used for "
             << order.items.size() - mp.unpacked.size() << " of " << order.items.size() << " items";
      if (!mp.unpacked.empty()) {
        io.report(mp.unpacked.size() >= order.items.size() ? Status::failed : Status::partial);
        io.out << "; not packed:";
        for (int i : mp.unpacked) io.out << " " << order.items[static_cast<std::size_t>(i)].id;
      }
      io.out << "\n";
      return;
    }
    Plan plan;
    std::size_t kept = 0;
    if (!args->keep.empty()) {
      const std::vector<arrange::FixedItem> fixed = arrange::fixed_items(io::read_plan_file(args->keep, order));
      kept = fixed.size();
      try {
        plan = pack::complete(order, fixed, plan_options(args->planning, io.err));
      } catch (const Error& e) {
        throw Error("--keep " + args->keep + ": " + e.what());
      }
    } else {
      plan = run_planner(order, args->planning, io.err);
    }
    const arrange::Metrics metrics = arrange::evaluate(order, plan);
    io::write_text_file(out, io::plan_to_json(order, plan, &metrics).dump(2) + "\n");
    io.out << plan.summary.planner << ": packed " << metrics.items_packed << " of " << metrics.items_total
           << " items"
           << (args->keep.empty() ? std::string() : " (" + std::to_string(kept) + " kept)")
           << " in " << plan.summary.time_s << " s"
           << (plan.summary.success ? "" : " (FAILED: " + plan.summary.message + ")") << "; wrote "
           << args->output << "\n";
    io.report(arrange::status_of(metrics));
  });
}

}  // namespace robopack::cli
