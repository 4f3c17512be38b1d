#include "commands.hpp"

#include "robopack/core/error.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string_view>
#include <vector>
#include <string>

namespace robopack::cli {

namespace {
bool g_show_all = false;  // --help-all on the command line being parsed

/// Every numeric option of every subcommand refuses what its type lets through: a float
/// option "nan", "inf" or an overflow (1e999), an unsigned option a negative number (which
/// would wrap around: --seed -1). Ranges that depend on the option are each option's own.
void refuse_nonsense_numbers(CLI::App& app) {
  const CLI::Validator finite(
      [](std::string& v) -> std::string {
        errno = 0;
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (end != v.c_str() && (!std::isfinite(d) || errno == ERANGE)) return "must be a finite number (got " + v + ")";
        return {};
      },
      "");
  const CLI::Validator unsigned_number(
      [](std::string& v) -> std::string {
        const auto k = v.find_first_not_of(" \t");
        if (k != std::string::npos && v[k] == '-') return "must not be negative (got " + v + ")";
        return {};
      },
      "");
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    for (CLI::Option* o : sub->get_options([](CLI::Option*) { return true; })) {
      const std::string type = o->get_type_name();
      if (type.rfind("FLOAT", 0) == 0) o->check(finite);
      if (type.rfind("UINT", 0) == 0) o->check(unsigned_number);
    }
  }
}

}  // namespace

bool show_all_options() { return g_show_all; }

int run(int argc, const char* const* argv_in, Io& io) {
  // --help-all is --help with the hidden options shown: they are registered in their groups.
  std::vector<const char*> args(argv_in, argv_in + argc);
  g_show_all = false;
  for (const char*& a : args)
    if (std::string_view(a) == "--help-all") {
      g_show_all = true;
      a = "--help";
    }
  const char* const* argv = args.data();
  CLI::App app{"robopack: plan how to pack an order into a box, and drive a robot arm to do it"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "robopack 0.1.0");
  app.footer("Exit codes: 0 ok, 1 error (bad input; nothing written), 2 partial (the result falls short), "
             "3 failed (nothing usable), 130 interrupted. --help-all shows every option.");
  add_plan_command(app, io);
  add_evaluate_command(app, io);
  add_pack_command(app, io);
  add_table7_command(app, io);
  add_generate_command(app, io);
  add_bench_command(app, io);
  add_batch_command(app, io);
  add_verify_command(app, io);
  add_execute_command(app, io);
  add_motion_command(app, io);
  add_cell_command(app, io);
  add_report_command(app, io);
  add_serve_command(app, io);
  add_import_order_command(app, io);
  io.status = Status::ok;
  refuse_nonsense_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other parse error is bad
    // input: exit code 1, whatever CLI11's own code.
    const int code = app.exit(e, io.out, io.err);
    return code == 0 ? kExitOk : kExitError;
  } catch (const Interrupted&) {
    return kExitInterrupted;
  } catch (const robopack::Error& e) {
    io.err << "robopack: error: " << e.what() << "\n";
    return 1;
  } catch (const nlohmann::json::exception& e) {
    io.err << "robopack: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    io.err << "robopack: internal error: " << e.what() << "\n";
    return kExitError;
  }
  return exit_code(io.status);
}

int run(const std::vector<std::string>& args, Io& io) {
  std::vector<const char*> argv = {"robopack"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run(static_cast<int>(argv.size()), argv.data(), io);
}

}  // namespace robopack::cli
