#include "commands.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/io/order_json.hpp"

#include <memory>
#include <ostream>
#include <string>

namespace robopack::cli {

// robopack generate --items N --seed S [-o FILE]: a realistic e-commerce order (JSON).
void add_generate_command(CLI::App& app, Io& io) {
  struct Args {
    arrange::GeneratorOptions gen;
    std::string output;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("generate", "Generate a realistic e-commerce order (JSON)");
  cmd->add_option("--items,-n", args->gen.items, "Number of items (5-25)")->check(CLI::Range(5, 25));
  cmd->add_option("--seed", args->gen.seed, "Random seed (same seed, same order)");
  cmd->add_flag("--paper-box", args->gen.paper_box, "Use the paper's 320 x 270 x 360 mm box");
  cmd->add_option("--not-graspable", args->gen.not_graspable_share,
                  "Share of items not graspable from above [0, 1]");
  cmd->add_option("-o,--output", args->output, "Order file to write (default: standard output)");
  cmd->callback([args, &io] {
    const Order order = arrange::generate_order(args->gen);
    const std::string text = io::order_to_json(order).dump(2) + "\n";
    if (args->output.empty()) {
      io.out << text;
    } else {
      io::write_text_file(args->output, text);
      io.out << "generated " << order.items.size() << " items; wrote " << args->output << "\n";
    }
  });
}

}  // namespace robopack::cli
