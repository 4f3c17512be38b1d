#include "commands.hpp"

#include "robopack/core/error.hpp"

namespace robopack::cli {

// Placeholder until its issue lands; it refuses to run rather than pretend.
void add_table7_command(CLI::App& app, Io& /*io*/) {
  auto* cmd = app.add_subcommand("table7", "(not available yet)");
  cmd->callback([] { throw Error("'table7' is not implemented yet"); });
}

}  // namespace robopack::cli
