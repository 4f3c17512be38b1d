#include "commands.hpp"

#include "robopack/core/error.hpp"

namespace robopack::cli {

// Placeholder until its issue lands; it refuses to run rather than pretend.
void add_evaluate_command(CLI::App& app, Io& /*io*/) {
  auto* cmd = app.add_subcommand("evaluate", "(not available yet)");
  cmd->callback([] { throw Error("'evaluate' is not implemented yet"); });
}

}  // namespace robopack::cli
