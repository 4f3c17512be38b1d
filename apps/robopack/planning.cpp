#include "planning.hpp"

#include "commands.hpp"

#include "robopack/arrange/planner.hpp"
#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/motion/suction.hpp"
#include "robopack/pack/plan.hpp"

#include <iostream>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>
#include <exception>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>

namespace robopack::cli {

void add_planning_options(CLI::App& cmd, PlanningArgs& args, bool hide_advanced) {
  // The planner's finer settings: shown by --help, or (hide_advanced) by --help-all only.
  const std::string main = "Planner";
  const std::string advanced = !hide_advanced ? main : show_all_options() ? "Planner (advanced)" : "";
  cmd.add_option("--planner", args.planner, "Planner: robopack (default), pso, pso-compared")
      ->check(CLI::IsMember({"robopack", "pso", "pso-compared"}))
      ->group(main);
  cmd.add_option("--seed", args.seed, "Random seed (same seed, same plan)")
      ->group(main);
  cmd.add_option("--time-limit", args.time_limit_s,
                 "Wall-time cap of the planning [s], 0 .. 86400 (default: none; the planner's work budget bounds it, so "
                 "the same seed gives the same plan on any machine; a cap that binds does not)")
      ->check(CLI::Range(0.0, 86400.0))
      ->group(advanced);
  cmd.add_option("--particles", args.particles, "PSO: swarm size, 2 .. 100000")
      ->check(CLI::Range(2, 100000))
      ->group(advanced);
  cmd.add_option("--iterations", args.iterations, "PSO: iterations, 1 .. 10000000")
      ->check(CLI::Range(1, 10000000))
      ->group(advanced);
  cmd.add_option("--min-support", args.min_support,
                 "robopack: minimum supported fraction of every item's base, 0..1 (default " +
                     std::to_string(pack::PlanOptions{}.min_support).substr(0, 4) +
                     "; deformable items: the lower of this and --deformable-min-support)")
      ->check(CLI::Range(0.0, 1.0))
      ->group(advanced);
  cmd.add_option("--deformable-min-support", args.deformable_min_support,
                 "robopack: minimum supported fraction of a deformable item's base, 0..1; the lower of this and "
                 "--min-support applies (default " +
                     std::to_string(pack::PlanOptions{}.deformable_min_support).substr(0, 4) + ")")
      ->check(CLI::Range(0.0, 1.0))
      ->group(advanced);
  cmd.add_option("--clearance", args.clearance,
                 "robopack: gap kept per side between items and to the walls, in m or with a unit suffix "
                 "mm, cm or m (default " + std::to_string(static_cast<int>(1000 * pack::PlanOptions{}.clearance)) +
                     "mm; 0 for plain container loading)")
      ->group(main);
  cmd.add_option("--tip-acceleration", args.tip_acceleration,
                 "robopack: horizontal transport acceleration [m/s^2] the packing must bear without items "
                 "tipping (default " + std::to_string(static_cast<int>(pack::PlanOptions{}.tip_acceleration)) +
                     "; 0: no tipping check)")
      ->check(CLI::Range(0.0, 50.0))
      ->group(main);
  cmd.add_flag("--brace", args.brace,
               "robopack: brace the arrangement against the physics check's transport: whole groups are "
               "mirrored or slid so that items that may tip have a holder on the side the transport's last "
               "push throws them to (+x and +y); raises the COG offset (off by default)")
      ->group(advanced);
  cmd.add_option("--cup-diameter", args.cup_diameter,
                 "robopack: suction cup lip diameter, a length with a unit suffix (e.g. 40mm); only orientations whose grasp face (top, or for items "
                 "not graspable from above a vertical face) is at least this plus 1 mm per side are used "
                 "(default: the cell's cups, each item held by the largest its face takes; plan, batch: the default "
                 "cell's 20, 30, 40 and 60 mm; this option names one cup instead; 0: no cup filter)")
      ->group(main);
  cmd.add_option("--max-suction-load", args.max_suction_load,
                 "The largest load a held motion may put on the suction cup, as a share of its holding force, (0, 1] "
                 "(default " + std::to_string(pack::PlanOptions{}.max_suction_load).substr(0, 4) +
                     ": the margin for the dynamics the motion planner does not model); side faces whose "
                 "static load is over it are used neither by robopack's cup filter nor by the motion planner")
      ->check(CLI::Range(0.0, 1.0))
      ->group(advanced);
  cmd.add_flag("--quiet,-q", args.quiet, "Do not show progress")
      ->group("Input and output");
}

namespace {

/// Remove the first of `suffixes` (name, factor) that ends `body` and return its factor; 1
/// when none does (the suffixes are tried in order: longer ones first).
double strip_unit(std::string& body, std::initializer_list<std::pair<std::string_view, double>> suffixes) {
  for (const auto& [suffix, factor] : suffixes)
    if (body.size() > suffix.size() && body.compare(body.size() - suffix.size(), suffix.size(), suffix) == 0) {
      body.resize(body.size() - suffix.size());
      return factor;
    }
  return 1.0;
}

/// The whole of `body` as a finite number; nullopt if it is not one.
std::optional<double> finite_number(const std::string& body) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(body, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != body.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

double strip_length_unit(std::string& body) { return strip_unit(body, {{"mm", 1e-3}, {"cm", 1e-2}, {"m", 1.0}}); }

double parse_length(const std::string& text, const std::string& option) {
  std::string body = text;
  const double unit = strip_length_unit(body);
  const std::optional<double> v = finite_number(body);
  if (!v) throw Error(option + ": '" + text + "' is not a length (expected e.g. 1mm, 0.1cm or 0.001)");
  if (*v < 0) throw Error(option + ": '" + text + "' must be >= 0");
  return *v * unit;
}

double parse_cup_diameter(const std::string& text, const std::string& option) {
  const double v = parse_length(text, option);
  if (!(v <= 1.0))
    throw Error(option + ": '" + text + "' is " + std::to_string(v) +
                " m, over 1 m (a number without a unit is in metres: did you mean " + text + "mm?)");
  return v;
}

double parse_vacuum(const std::string& text, const std::string& option) {
  std::string body = text;
  const double unit = strip_unit(body, {{"kPa", 1e3}, {"Pa", 1.0}});
  const std::optional<double> number = finite_number(body);
  if (!number) throw Error(option + ": '" + text + "' is not a pressure (expected e.g. 60kPa or 60000Pa)");
  const double v = *number * unit;
  if (v < 1e3)
    throw Error(option + ": '" + text + "' is " + std::to_string(v) +
                " Pa below ambient, under 1 kPa (a number without a unit is in Pa: did you mean " + text + "kPa?)");
  if (v > 1e5) throw Error(option + ": '" + text + "' is over 100 kPa: a vacuum cannot be lower than no air at all");
  return v;
}

double parse_clearance(const std::string& text, const std::string& option) {
  const double v = parse_length(text, option);
  if (!(v < 0.1)) throw Error(option + ": '" + text + "' must be below 0.1 m");
  return v;
}

namespace {
/// Progress on one stderr line, updated every whole percent.
arrange::ProgressFn progress_printer(std::ostream& err, const std::string& what) {
  auto last = std::make_shared<int>(-1);
  return [&err, what, last](double fraction) {
    const int pct = static_cast<int>(std::floor(100.0 * fraction));
    if (pct == *last) return;
    *last = pct;
    err << "\r" << what << ": " << pct << " %" << (pct >= 100 ? "\n" : "") << std::flush;
  };
}
}  // namespace

pack::PlanOptions plan_options(const PlanningArgs& args, std::ostream& err) {
  pack::PlanOptions o;
  o.planner = pack::parse_planner(args.planner);
  o.seed = args.seed;
  if (args.time_limit_s >= 0) o.time_limit_s = args.time_limit_s;
  if (args.particles >= 0) o.particles = args.particles;
  if (args.iterations >= 0) o.iterations = args.iterations;
  if (o.planner == pack::Planner::robopack) {
    if (args.min_support >= 0) o.min_support = args.min_support;
    if (args.deformable_min_support >= 0) o.deformable_min_support = args.deformable_min_support;
    if (!args.clearance.empty()) o.clearance = parse_clearance(args.clearance, "--clearance");
    if (args.tip_acceleration >= 0) o.tip_acceleration = args.tip_acceleration;
    o.brace = args.brace;
    if (!args.cup_diameter.empty()) o.cup_diameter = parse_cup_diameter(args.cup_diameter, "--cup-diameter");
  } else {
    if (!args.cup_diameter.empty()) throw Error("--cup-diameter: applies to --planner robopack only");
    if (args.min_support >= 0)
      throw Error("--min-support: applies to --planner robopack only (PSO minimises unsupported area instead)");
    if (args.deformable_min_support >= 0) throw Error("--deformable-min-support: applies to --planner robopack only");
    if (!args.clearance.empty()) throw Error("--clearance: applies to --planner robopack only");
    if (args.tip_acceleration >= 0) throw Error("--tip-acceleration: applies to --planner robopack only");
    if (args.brace) throw Error("--brace: applies to --planner robopack only");
  }
  o.max_suction_load = max_suction_load(args);
  if (!args.quiet) o.progress = progress_printer(err, "planning (" + args.planner + ")");
  o.validate();
  return o;
}

arrange::PlannerOptions robopack_options(const PlanningArgs& args, std::ostream& err) {
  if (args.planner != "robopack") throw Error("--planner: '" + args.planner + "' is not robopack's planner");
  return pack::planner_options(plan_options(args, err));
}

double max_suction_load(const PlanningArgs& args) {
  if (args.max_suction_load < 0) return pack::PlanOptions{}.max_suction_load;
  if (!(args.max_suction_load > 0)) throw Error("--max-suction-load: must be in (0, 1], got 0");
  return args.max_suction_load;
}

arrange::CupFilter cup_filter(const Order& order, const PlanningArgs& args) {
  PlanningArgs quiet = args;
  quiet.quiet = true;
  return pack::cup_filter(order, plan_options(quiet, std::cerr));
}

Plan run_planner(const Order& order, const PlanningArgs& args, std::ostream& err) {
  return pack::plan(order, plan_options(args, err));
}

std::vector<Vec3> parse_box_list(const std::string& text, const std::string& option) {
  std::vector<Vec3> out;
  std::stringstream ss(text);
  std::string entry;
  int k = 0;
  while (std::getline(ss, entry, ',')) {
    ++k;
    const std::string where = option + ": box " + std::to_string(k) + " '" + entry + "': ";
    std::string body = entry;
    const double unit = strip_length_unit(body);
    Vec3 s;
    std::stringstream es(body);
    std::string part;
    int a = 0;
    while (std::getline(es, part, 'x')) {
      if (a >= 3) throw Error(where + "expected W x D x H (three sizes), e.g. 320x270x360mm");
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(part, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != part.size()) throw Error(where + "'" + part + "' is not a number");
      if (!(v > 0) || !std::isfinite(v)) throw Error(where + "every size must be > 0");
      s[a++] = v * unit;
    }
    if (a != 3) throw Error(where + "expected W x D x H (three sizes), e.g. 320x270x360mm");
    out.push_back(s);
  }
  if (out.empty()) throw Error(option + ": no box given (expected e.g. 320x270x360mm,400x300x300mm)");
  return out;
}

std::string size_mm(const Vec3& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.0f x %.0f x %.0f mm", 1e3 * s.x(), 1e3 * s.y(), 1e3 * s.z());
  return buf;
}

}  // namespace robopack::cli
