#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"

#include <atomic>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace robopack::cli {

// robopack batch IN.jsonl -o OUT.jsonl: one order per input line, one plan (with its
// metrics) per output line in the same order, planned on all cores. A line that cannot be
// read or planned gives {"line": k, "error": "..."} and the rest goes on.
void add_batch_command(CLI::App& app, Io& io) {
  struct Args {
    std::string input, output;
    int threads = 0;
    PlanningArgs planning;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("batch", "Plan many orders (JSON Lines in, JSON Lines out), on all cores");
  cmd->add_option("INPUT", args->input, "Orders, one JSON object a line")->required();
  cmd->add_option("-o,--output", args->output, "Plans to write, one JSON object a line")->required();
  cmd->add_option("--threads,-j", args->threads, "Worker threads (default: all cores)")->check(CLI::Range(0, 1024));
  add_planning_options(*cmd, args->planning);
  cmd->callback([args, &io] {
    io::refuse_overwriting_inputs(args->output, {args->input}, "-o");
    // The non-blank lines and their numbers in the file (blank lines are skipped but counted).
    const std::vector<io::NumberedLine> lines = io::jsonl_lines(io::read_text_file(args->input), args->input);
    const unsigned hw = std::max(1U, std::thread::hardware_concurrency());
    const unsigned workers = args->threads > 0 ? static_cast<unsigned>(args->threads) : hw;
    PlanningArgs planning = args->planning;
    planning.quiet = true;  // No progress lines from several threads at once.
    std::vector<std::string> out(lines.size());
    std::vector<char> failed(lines.size(), 0);
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      std::ostringstream sink;
      for (std::size_t k = next++; k < lines.size(); k = next++) {
        const std::string source = args->input + ":" + std::to_string(lines[k].number);
        try {
          const Order order = io::parse_order(io::parse_json_text(lines[k].text, source), source);
          const Plan plan = run_planner(order, planning, sink);
          const arrange::Metrics metrics = arrange::evaluate(order, plan);
          out[k] = io::plan_to_json(order, plan, &metrics).dump();
        } catch (const std::exception& e) {
          out[k] = nlohmann::json{{"line", lines[k].number}, {"error", e.what()}}.dump();
          failed[k] = 1;
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < std::min<std::size_t>(workers, std::max<std::size_t>(1, lines.size())); ++t)
      pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    std::string text;
    int errors = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      text += out[k] + "\n";
      errors += failed[k];
    }
    io::write_text_file(args->output, text);
    io.out << "planned " << lines.size() - static_cast<std::size_t>(errors) << " of " << lines.size()
           << " orders on " << workers << " threads; wrote " << args->output << "\n";
    if (errors > 0) io.err << errors << " line(s) failed; see their \"error\" entries\n";
    // Lines that failed make the batch partial (all of them: failed); a line's own plan says
    // in its "status" whether every item of that order was packed.
    io.report(status_of_count(static_cast<long>(lines.size()) - errors, static_cast<long>(lines.size())));
  });
}

}  // namespace robopack::cli
