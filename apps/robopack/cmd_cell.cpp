#include "commands.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/motion/cell_check.hpp"

#include <iomanip>
#include <memory>
#include <ostream>

namespace robopack::cli {

// robopack cell check CELL [--order ORDER | --container-mm W D H]: whether a cell can work.
void add_cell_command(CLI::App& app, Io& io) {
  struct Args {
    std::string cell, order;
    std::vector<double> container_mm;
  };
  auto args = std::make_shared<Args>();
  auto* cell = app.add_subcommand("cell", "Robot cells: check one before planning with it");
  cell->require_subcommand(1);
  auto* check = cell->add_subcommand(
      "check", "Load a cell and report the arm's reach, the reachable share of the box, the IK solver chosen and "
               "why the cell cannot work, if it cannot (exit code 1)");
  check->add_option("CELL", args->cell, "Cell file (JSON)")->required();
  check->add_option("--order", args->order, "An order whose container to check (default: the paper's 320 x 270 x 360 mm box)");
  check->add_option("--container-mm", args->container_mm, "The container's inner size W D H [mm]")->expected(3);
  check->callback([args, &io] {
    motion::Vec3 size(0.320, 0.270, 0.360);
    if (!args->order.empty()) size = io::read_order_file(args->order).container.size;
    if (!args->container_mm.empty()) {
      size = motion::Vec3(args->container_mm[0], args->container_mm[1], args->container_mm[2]) / 1000.0;
      if (!(size.minCoeff() > 0)) throw Error("--container-mm: every size must be > 0");
    }
    const motion::RobotCell rc = motion::load_robot_cell(io::read_cell_file(args->cell));
    const motion::CellReport r = motion::check_cell(rc, size);
    io.out << std::fixed << std::setprecision(3);
    io.out << "cell: " << args->cell << "\n";
    io.out << "robot: " << r.robot << ", " << r.joints << " joints, " << rc.arm.links.front().name << " .. "
           << rc.arm.tip_name << "; tool " << rc.tool.name << " (tip " << rc.model.tip_name << ")\n";
    io.out << "IK solver: " << r.ik_solver
           << (r.ik_solver == "srs"       ? " (analytical, S-R-S arm angle)"
               : r.ik_solver == "ur"      ? " (closed form, UR type)"
                                          : " (numerical: " + r.ik_why + ")")
           << "\n";
    io.out << "reach (sampled): flange " << r.reach << " m, tool centre point " << r.reach_tool
           << " m from the first joint\n";
    io.out << "container " << std::setprecision(0) << size.x() * 1000 << " x " << size.y() * 1000 << " x "
           << size.z() * 1000 << " mm: " << std::setprecision(1) << 100.0 * r.box_share
           << " % of its grid points reachable top-down\n";
    if (!rc.cell.rack.cups.empty()) {
      io.out << "tool rack: cups";
      for (const double d : rc.cell.rack.cups) io.out << " " << std::setprecision(0) << d * 1000;
      io.out << " mm, " << std::setprecision(1) << rc.cell.rack.change_time << " s per change, the cup at ("
             << std::setprecision(3) << r.rack_tip.x() << ", " << r.rack_tip.y() << ", " << r.rack_tip.z() << ") m\n";
    }
    for (const std::string& w : r.warnings) io.out << "warning: " << w << "\n";
    if (r.problems.empty()) {
      io.out << "the cell can work\n";
      return;
    }
    std::string what = "the cell cannot work:";
    for (const std::string& p : r.problems) what += "\n  - " + p;
    throw Error(what);
  });
}

}  // namespace robopack::cli
