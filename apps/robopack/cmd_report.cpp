#include "commands.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/report.hpp"
#include "robopack/io/report_robot.hpp"
#include "robopack/motion/cell.hpp"

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

namespace robopack::cli {

// robopack report ORDER PLAN [--trajectories TRAJ] [--verify VERIFY] -o report.html:
// one self-contained HTML page with the 3D viewer (docs/viewer.md).
void add_report_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, plan, trajectories, verify, output = "report.html", title, viewer_js, cell;
    double robot_dt = 0.1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd =
      app.add_subcommand("report", "Write a self-contained HTML report with a 3D viewer of a plan");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("PLAN", args->plan, "Plan file (JSON) for that order")->required();
  cmd->add_option("--trajectories", args->trajectories,
                  "Robot trajectories (JSON, from 'robopack motion')");
  cmd->add_option("--cell", args->cell,
                  "With --trajectories: the cell the arm stands in (default: the bundled "
                  "data/cells/default.json)");
  cmd->add_option("--robot-dt", args->robot_dt,
                  "With --trajectories: animation sample interval [s], 0.01 .. 10")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--verify", args->verify, "Physics check (JSON, from 'robopack verify')");
  cmd->add_option("-o,--output", args->output, "HTML file to write")->capture_default_str();
  cmd->add_option("--title", args->title, "Page title (default: 'robopack report: <order name>')");
  cmd->add_option(
      "--viewer-js", args->viewer_js,
      "Viewer script to inline instead of the built-in one (e.g. viewer/dist/viewer.js)");
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = io::read_plan_file(args->plan, order);
    io::refuse_overwriting_inputs(args->output,
                                  {args->order, args->plan, args->trajectories, args->cell, args->verify, args->viewer_js},
                                  "-o");
    io::ReportOptions options;
    options.title = args->title;
    if (!args->trajectories.empty()) {
      options.trajectories =
          io::parse_json_text(io::read_text_file(args->trajectories), args->trajectories);
      const std::filesystem::path cell_path =
          args->cell.empty() ? io::default_cell_path() : std::filesystem::path(args->cell);
      const motion::RobotCell cell = motion::load_robot_cell(io::read_cell_file(cell_path));
      options.robot = io::robot_animation_json(cell, *options.trajectories, args->robot_dt);
    }
    if (!args->verify.empty())
      options.verify = io::parse_json_text(io::read_text_file(args->verify), args->verify);
    const std::string viewer_js =
        args->viewer_js.empty() ? std::string() : io::read_text_file(args->viewer_js);
    io::write_report(args->output, order, plan, options, viewer_js);
    io.out << "wrote " << args->output << " (" << std::filesystem::file_size(args->output)
           << " bytes)\n";
  });
}

}  // namespace robopack::cli
