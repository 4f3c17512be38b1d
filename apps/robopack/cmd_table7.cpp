#include "commands.hpp"

#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/pso.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace robopack::cli {

namespace {

/// One PSO run's figures (arrange::evaluate() of its plan).
struct RunFigures {
  std::uint64_t seed = 0;
  bool zero_overlap = false;
  double overlap = 0, paper_unsupported = 0, unsupported = 0, cog_height = 0, time_s = 0;
  int violations = 0;
  double penalty = 0;
};

/// The paper's Table 7 row of a method.
struct PaperRow {
  double unsupported, violations, cog_height;
};

struct Stat {
  double mean = NAN, sd = NAN;
  int n = 0;
};

template <class F>
Stat stat_of(const std::vector<RunFigures>& runs, bool zero_overlap_only, F field) {
  Stat s;
  double sum = 0, sq = 0;
  for (const RunFigures& r : runs) {
    if (zero_overlap_only && !r.zero_overlap) continue;
    const double v = field(r);
    sum += v;
    sq += v * v;
    ++s.n;
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  s.sd = s.n > 1 ? std::sqrt(std::max(0.0, (sq - sum * sum / s.n) / (s.n - 1))) : 0.0;
  return s;
}

std::string fmt(const char* f, double v) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string cell(const Stat& s, const char* f) {
  if (s.n == 0) return "-";
  return fmt(f, s.mean) + " ± " + fmt(f, s.sd);
}

nlohmann::json stat_json(const Stat& s) {
  nlohmann::json j;
  j["n"] = s.n;
  j["mean"] = s.n ? nlohmann::json(s.mean) : nlohmann::json(nullptr);
  j["sd"] = s.n ? nlohmann::json(s.sd) : nlohmann::json(nullptr);
  return j;
}

std::string pad(std::string s, std::size_t width) {
  // Width in characters, counting UTF-8 continuation bytes out.
  std::size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80 ? 1 : 0;
  if (chars < width) s.append(width - chars, ' ');
  return s;
}

}  // namespace

// robopack table7 [ORDER] --runs K --seed S: the paper's Table 7 (compared vs proposed
// method) reproduced with the PSO baseline over K seeds. See docs/pso.md.
void add_table7_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order = "examples/paper/order.json";
    int runs = 10;
    std::uint64_t seed = 1;
    int particles = -1, iterations = -1, stall = -1;
    double time_limit_s = 0;
    bool json = false, quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "table7", "Reproduce the paper's Table 7: PSO with the full and the compared objective over K seeds");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->capture_default_str();
  cmd->add_option("--runs,-k", args->runs, "Runs (seeds) per method")->capture_default_str();
  cmd->add_option("--seed", args->seed, "First seed; runs use seed, seed+1, ...")->capture_default_str();
  cmd->add_option("--particles", args->particles, "PSO swarm size (default: plan_pso's)");
  cmd->add_option("--iterations", args->iterations, "PSO iterations (default: plan_pso's)");
  cmd->add_option("--stall", args->stall,
                  "Restart the swarm after this many iterations without improvement; 0: never "
                  "(default: plan_pso's)");
  cmd->add_option("--time-limit", args->time_limit_s, "Per-run time limit [s]; 0: none");
  cmd->add_flag("--json", args->json, "Print the results as JSON");
  cmd->add_flag("--quiet,-q", args->quiet, "Do not show progress");
  cmd->callback([args, &io] {
    if (args->runs < 1) throw Error("--runs: must be >= 1, got " + std::to_string(args->runs));
    const Order order = io::read_order_file(args->order);
    arrange::PsoOptions base;
    if (args->particles >= 0) base.particles = args->particles;
    if (args->iterations >= 0) base.iterations = args->iterations;
    if (args->stall >= 0) base.stall_iterations = args->stall;
    base.time_limit_s = args->time_limit_s;
    base.validate();

    struct Method {
      const char* name;
      const char* objective;
      bool compared;
      PaperRow paper;
    };
    const Method methods[2] = {
        {"pso-compared", "F_overlap + F_COG (Li et al.)", true, {0.0646, 2, 0.114}},
        {"pso", "all four terms (proposed)", false, {0.0438, 0, 0.138}}};

    nlohmann::json out;
    out["order"] = args->order;
    out["runs"] = args->runs;
    out["first_seed"] = args->seed;
    out["particles"] = base.particles;
    out["iterations"] = base.iterations;
    out["stall_iterations"] = base.stall_iterations;
    out["methods"] = nlohmann::json::array();
    std::string text;
    text += "Table 7 reproduction: " + (order.name.empty() ? args->order : order.name) + "\n";
    text += std::to_string(args->runs) + " runs per method (seeds " + std::to_string(args->seed) +
            ".." + std::to_string(args->seed + static_cast<std::uint64_t>(args->runs) - 1) + "), " +
            std::to_string(base.particles) + " particles x " + std::to_string(base.iterations) +
            " iterations, restart after " + std::to_string(base.stall_iterations) +
            " stalled iterations (0: never); figures by arrange::evaluate(), mean ± sd\n";

    const int total = 2 * args->runs;
    int done = 0;
    for (const Method& m : methods) {
      std::vector<RunFigures> runs;
      for (int r = 0; r < args->runs; ++r) {
        arrange::PsoOptions o = base;
        o.compared = m.compared;
        o.seed = args->seed + static_cast<std::uint64_t>(r);
        if (!args->quiet) {
          io.err << "\rtable7: " << m.name << " seed " << o.seed << " (" << done + 1 << "/" << total
                 << ")   " << std::flush;
        }
        const Plan plan = arrange::plan_pso(order, o);
        const arrange::Metrics met = arrange::evaluate(order, plan);
        RunFigures f;
        f.seed = o.seed;
        f.zero_overlap = plan.summary.success;
        f.overlap = met.paper.v_overlap;
        f.paper_unsupported = met.paper_unsupported_area;
        f.unsupported = met.unsupported_area;
        f.violations = met.rule_violations;
        f.penalty = met.paper.c;
        f.cog_height = met.cog_height;
        f.time_s = plan.summary.time_s;
        runs.push_back(f);
        ++done;
      }
      int ok = 0;
      for (const RunFigures& f : runs) ok += f.zero_overlap ? 1 : 0;

      auto paper_s = [](const RunFigures& f) { return f.paper_unsupported; };
      auto union_s = [](const RunFigures& f) { return f.unsupported; };
      auto viol = [](const RunFigures& f) { return static_cast<double>(f.violations); };
      auto cog = [](const RunFigures& f) { return f.cog_height; };
      auto time = [](const RunFigures& f) { return f.time_s; };
      auto overlap = [](const RunFigures& f) { return f.overlap; };

      nlohmann::json jm;
      jm["method"] = m.name;
      jm["objective"] = m.objective;
      jm["zero_overlap_runs"] = ok;
      jm["zero_overlap_share"] = static_cast<double>(ok) / args->runs;
      jm["paper"] = {{"unsupported_area_m2", m.paper.unsupported},
                     {"rule_violations", m.paper.violations},
                     {"cog_height_m", m.paper.cog_height}};
      for (bool only_ok : {true, false}) {
        nlohmann::json s;
        s["paper_unsupported_area_m2"] = stat_json(stat_of(runs, only_ok, paper_s));
        s["unsupported_area_m2"] = stat_json(stat_of(runs, only_ok, union_s));
        s["rule_violations"] = stat_json(stat_of(runs, only_ok, viol));
        s["cog_height_m"] = stat_json(stat_of(runs, only_ok, cog));
        s["overlap_volume_m3"] = stat_json(stat_of(runs, only_ok, overlap));
        s["time_s"] = stat_json(stat_of(runs, only_ok, time));
        jm[only_ok ? "zero_overlap_runs_mean" : "all_runs_mean"] = s;
      }
      jm["per_run"] = nlohmann::json::array();
      for (const RunFigures& f : runs)
        jm["per_run"].push_back({{"seed", f.seed},
                                 {"zero_overlap", f.zero_overlap},
                                 {"overlap_volume_m3", f.overlap},
                                 {"paper_unsupported_area_m2", f.paper_unsupported},
                                 {"unsupported_area_m2", f.unsupported},
                                 {"rule_violations", f.violations},
                                 {"penalty_C", f.penalty},
                                 {"cog_height_m", f.cog_height},
                                 {"time_s", f.time_s}});
      out["methods"].push_back(jm);

      // The text block of this method.
      char share[64];
      std::snprintf(share, sizeof share, "%d / %d (%.0f %%)", ok, args->runs,
                    100.0 * ok / args->runs);
      text += "\n" + std::string(m.name) + ": " + m.objective + "\n";
      text += "  runs with zero overlap (V_overlap <= 1e-9 m^3): " + std::string(share) + "\n";
      const std::size_t w0 = 34, w1 = 9, w2 = 24;
      text += "  " + pad("", w0) + pad("paper", w1) + pad("zero-overlap runs", w2) + "all runs\n";
      auto row = [&](const std::string& label, const std::string& paper, auto field,
                     const char* f) {
        text += "  " + pad(label, w0) + pad(paper, w1) + pad(cell(stat_of(runs, true, field), f), w2) +
                cell(stat_of(runs, false, field), f) + "\n";
      };
      row("unsupported area, paper S [m²]", fmt("%.4f", m.paper.unsupported), paper_s, "%.4f");
      row("unsupported area, union [m²]", "", union_s, "%.4f");
      row("rules violated", fmt("%.0f", m.paper.violations), viol, "%.2f");
      row("COG height [m]", fmt("%.3f", m.paper.cog_height), cog, "%.3f");
      row("overlap volume [m³]", "0", overlap, "%.2e");
      row("time per run [s]", "", time, "%.2f");
    }
    if (!args->quiet) io.err << "\rtable7: done (" << total << " runs)          \n" << std::flush;
    if (args->json) io.out << out.dump(2) << "\n";
    else io.out << text;
  });
}

}  // namespace robopack::cli
