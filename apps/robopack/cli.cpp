#include "commands.hpp"

#include "robopack/core/error.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace robopack::cli {

int run(int argc, const char* const* argv, Io& io) {
  CLI::App app{"robopack: plan how to pack an order into a box, and drive a robot arm to do it"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "robopack 0.1.0");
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
  add_report_command(app, io);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0.
    return app.exit(e, io.out, io.err);
  } catch (const robopack::Error& e) {
    io.err << "robopack: error: " << e.what() << "\n";
    return 1;
  } catch (const nlohmann::json::exception& e) {
    io.err << "robopack: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    io.err << "robopack: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

int run(const std::vector<std::string>& args, Io& io) {
  std::vector<const char*> argv = {"robopack"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run(static_cast<int>(argv.size()), argv.data(), io);
}

}  // namespace robopack::cli
