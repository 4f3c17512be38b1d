#pragma once
/// @file
/// The options `robopack verify` and `robopack execute` share (the physics check's: time
/// step, friction, transport, tolerances, pictures, output), and writing their pictures.

#include "robopack/core/error.hpp"
#include "robopack/sim/verify.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace robopack::cli {

/// `v` with `digits` decimals.
inline std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Whether `s` is the process's stderr or stdout and that is a terminal (progress may then be
/// updated in place with '\r'; in a log file it must be one line per step).
inline bool is_terminal(const std::ostream& s) {
  if (&s == &std::cerr || &s == &std::clog) return ::isatty(STDERR_FILENO) != 0;
  if (&s == &std::cout) return ::isatty(STDOUT_FILENO) != 0;
  return false;
}

/// Command-line values of the shared options.
struct PhysicsArgs {
  bool json = false, quiet = false, no_transport = false;
  std::string render_dir;
  double acceleration = 3.0;  ///< Transport acceleration [m/s^2].
};

/// Add --json, --render, --width/--height (into `width`, `height`), --friction, --impratio, --timestep,
/// --acceleration, --no-transport, --tolerance, --angle-tolerance and -q to `cmd`.
inline void add_physics_options(CLI::App* cmd, PhysicsArgs& a, sim::VerifyOptions& o, int& width, int& height,
                                const std::string& render_help) {
  cmd->add_flag("--json", a.json, "Print the result as JSON");
  cmd->add_option("--render", a.render_dir, render_help);
  cmd->add_option("--width", width, "Picture width [px]")->capture_default_str();
  cmd->add_option("--height", height, "Picture height [px]")->capture_default_str();
  cmd->add_option("--friction", o.friction, "Friction coefficient")->capture_default_str();
  cmd->add_option("--impratio", o.impratio,
                  "Frictional-to-normal contact impedance ratio (MuJoCo impratio; 1: MuJoCo's default, softer friction)")
      ->capture_default_str();
  cmd->add_option("--timestep", o.timestep, "Simulation time step [s]")->capture_default_str();
  cmd->add_option("--acceleration", a.acceleration,
                  "Transport acceleration [m/s^2]: +a then -a along x, then along y, 0.3 s each")
      ->capture_default_str();
  cmd->add_flag("--no-transport", a.no_transport, "No transport after the last item");
  cmd->add_option("--tolerance", o.position_tolerance, "Position tolerance [m]")->capture_default_str();
  cmd->add_option("--angle-tolerance", o.orientation_tolerance, "Orientation tolerance [rad]")->capture_default_str();
  cmd->add_flag("-q,--quiet", a.quiet, "No progress on stderr");
}

/// The transport profile of --acceleration and --no-transport.
inline void apply_transport(const PhysicsArgs& a, sim::VerifyOptions& o) {
  o.transport.clear();
  if (a.no_transport) return;
  if (!(a.acceleration >= 0.0)) throw Error("--acceleration: " + std::to_string(a.acceleration) + " m/s^2, must be >= 0");
  const double g = a.acceleration;
  if (g > 0.0) o.transport = {{Vec2(g, 0.0), 0.3}, {Vec2(-g, 0.0), 0.3}, {Vec2(0.0, g), 0.3}, {Vec2(0.0, -g), 0.3}};
}

}  // namespace robopack::cli
