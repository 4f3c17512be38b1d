#include "commands.hpp"

#include "robopack/core/error.hpp"
#include "robopack/core/order.hpp"
#include "robopack/io/external_order.hpp"
#include "robopack/io/order_json.hpp"

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <system_error>

namespace robopack::cli {
namespace {

// The order as text a person reads: the header fields first, one item and one rule a line.
std::string import_order_text(const nlohmann::json& o) {
  std::string t = "{\n";
  for (const char* key : {"format", "name", "units", "mass_units", "container"})
    t += "  \"" + std::string(key) + "\": " + o.at(key).dump() + ",\n";
  for (const char* key : {"items", "rules"}) {
    t += "  \"" + std::string(key) + "\": [\n";
    const auto& list = o.at(key);
    for (std::size_t k = 0; k < list.size(); ++k) t += "    " + list[k].dump() + (k + 1 < list.size() ? ",\n" : "\n");
    t += std::string("  ]") + (std::string(key) == "items" ? ",\n" : "\n");
  }
  return t + "}\n";
}

}  // namespace

// robopack import-order FILE [-o ORDER] [--name NAME]: an order of the neutral external format
// (docs/formats.md, "External orders") converted to robopack.order/1 with its units stated.
void add_import_order_command(CLI::App& app, Io& io) {
  struct Args {
    std::string input, output, name;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "import-order", "Convert an order of the neutral external format (mm, mass_g) to robopack's order format");
  cmd->add_option("FILE", args->input, "External order file (JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Order file to write (default: standard output)");
  cmd->add_option("--name", args->name, "The order's name (default: FILE's name without .json)");
  cmd->callback([args, &io] {
    namespace fs = std::filesystem;
    const nlohmann::json in = io::parse_json_text(io::read_text_file(args->input), args->input);
    const std::string name = args->name.empty() ? fs::path(args->input).stem().string() : args->name;
    const nlohmann::json order_json = io::convert_external_order(in, args->input, name);
    // The converted items keep their index, so an error of the order reader (an item larger
    // than the box) names the input's field.
    const Order order = io::parse_order(order_json, args->input);
    const std::string text = import_order_text(order_json);
    if (args->output.empty()) {
      io.out << text;
      return;
    }
    std::error_code ec;
    if (fs::equivalent(args->input, args->output, ec))
      throw Error(args->output + ": is the input file; give another output file");
    io::write_text_file(args->output, text);
    const auto& size = order_json.at("container").at("size");
    io.out << "wrote " << args->output << ": " << order.items.size() << " items, container "
           << size[0].dump() << " x " << size[1].dump() << " x " << size[2].dump()
           << " mm, units mm and g, the paper's " << order.rules.size() << " rules\n";
  });
}

}  // namespace robopack::cli
