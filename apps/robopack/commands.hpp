#pragma once
/// @file
/// The robopack command-line tool: one file per subcommand, each a thin layer over the
/// library. A subcommand's callback throws robopack::Error on bad input; `run()` turns it
/// into "robopack: error: ..." on stderr and exit code 1. A callback reports its result's
/// status (Io::report); `run()` returns its exit code (core/status.hpp: 0 ok, 2 partial,
/// 3 failed).

#include "robopack/core/status.hpp"

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace robopack::cli {

/// Streams the subcommands write to (tests pass string streams).
struct Io {
  std::ostream& out;  ///< Results (tables, JSON).
  std::ostream& err;  ///< Progress and diagnostics.
  Status status = Status::ok;  ///< The command's result (set by its callback; run() maps it to the exit code).

  /// Record a result's status: the command's status is the worst of those it reported.
  void report(Status s) { status = worst(status, s); }
};

void add_plan_command(CLI::App& app, Io& io);      // robopack plan ORDER -o PLAN
void add_evaluate_command(CLI::App& app, Io& io);  // robopack evaluate ORDER PLAN [--json]
void add_pack_command(CLI::App& app, Io& io);      // robopack pack ORDER -o DIR (the main job)
void add_table7_command(CLI::App& app, Io& io);    // robopack table7 (paper's Table 7)
void add_generate_command(CLI::App& app, Io& io);  // robopack generate --items N --seed S
void add_bench_command(CLI::App& app, Io& io);     // robopack bench
void add_batch_command(CLI::App& app, Io& io);     // robopack batch IN.jsonl -o OUT.jsonl
void add_verify_command(CLI::App& app, Io& io);    // robopack verify ORDER PLAN (MuJoCo)
void add_execute_command(CLI::App& app, Io& io);   // robopack execute ORDER PLAN TRAJ (MuJoCo robot)
void add_motion_command(CLI::App& app, Io& io);    // robopack motion ORDER PLAN -o TRAJ
void add_report_command(CLI::App& app, Io& io);    // robopack report ORDER PLAN -o report.html
void add_serve_command(CLI::App& app, Io& io);     // robopack serve [--bind H:P] [--data DIR] (HTTP service)
void add_cell_command(CLI::App& app, Io& io);      // robopack cell check CELL
void add_import_order_command(CLI::App& app, Io& io);  // robopack import-order FILE -o ORDER

/// Thrown by a command stopped by SIGINT or SIGTERM after writing what it had: run() returns
/// kExitInterrupted.
struct Interrupted {};

/// Whether the command line asks for --help-all: the options hidden from --help (a command's
/// advanced and experiment options) are then shown, each in its group.
bool show_all_options();

/// Run the tool with `args` (args[0] is the program name). Returns the exit code.
int run(int argc, const char* const* argv, Io& io);

/// Run the tool with `args` (without the program name), as if typed on the command line.
int run(const std::vector<std::string>& args, Io& io);

}  // namespace robopack::cli
