#include "commands.hpp"
#include "planning.hpp"

#include "robopack/arrange/generate.hpp"
#include "robopack/arrange/metrics.hpp"
#include "robopack/arrange/planner.hpp"
#include "robopack/arrange/pso.hpp"
#include "robopack/arrange/sequence.hpp"
#include "robopack/core/error.hpp"
#include "robopack/rules/engine.hpp"
#include "robopack/sim/options.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace robopack::cli {

namespace {

struct BenchArgs {
  std::string sets = "paper,sim,generated,br";
  std::string planners = "robopack,pso,pso-compared";
  int paper_runs = 11;           // Seeds per planner on the paper order (robopack).
  int generated = 100;           // Generated orders.
  int pso_particles = 30;        // PSO budget on sim / generated orders.
  int pso_iterations = 150;
  bool pso_default_on_paper = true;  // The paper order also at PSO's default budget.
  std::string br_dir = "../shared/data/br";
  int br_problems = 100;         // Problems per BR file.
  double br_time = 1.0;          // robopack's budget per BR problem [s].
  double time_limit = -1;        // robopack's budget elsewhere [s]; < 0: its default.
  std::string clearance = "0";   // robopack's gap per side on paper/sim/generated (not BR).
  double clearance_m = 0;        // Parsed.
  double tip_acceleration = 0;   // robopack's tipping check on paper/sim/generated [m/s^2] (not BR).
  bool brace = false;            // robopack: brace against the default transport's last push.
  int polish_moves = 0;          // robopack's polishing budget on paper/sim/generated (not BR).
};

/// Figures of one planner over one set of orders.
struct Tally {
  std::vector<double> times, cpu;
  int orders = 0, full = 0, valid = 0, insertable = 0, success = 0;
  long items = 0, packed = 0;
  double violations = 0, unsupported = 0, paper_unsupported = 0, cog_h = 0, cog_off = 0, fill = 0,
         unstable = 0, overlap = 0, util = 0, min_support = 0;

  void add(const Order& order, const Plan& plan, double seconds, double cpu_seconds) {
    const arrange::Metrics m = arrange::evaluate(order, plan);
    times.push_back(seconds);
    cpu.push_back(cpu_seconds);
    ++orders;
    items += m.items_total;
    packed += m.items_packed;
    full += m.items_packed == m.items_total ? 1 : 0;
    valid += m.valid(order, 0.0) ? 1 : 0;
    insertable += arrange::insertable_from_above(order, plan, plan.sequence) ? 1 : 0;
    success += plan.summary.success ? 1 : 0;
    violations += m.rule_violations;
    unsupported += m.unsupported_area;
    paper_unsupported += m.paper_unsupported_area;
    cog_h += m.cog_height;
    cog_off += m.cog_offset;
    fill += m.fill_height;
    unstable += m.unstable_items;
    overlap += m.overlap_volume;
    util += m.utilization;
    min_support += m.min_support_ratio;
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::string row(const std::string& set, const std::string& planner, const Tally& t) {
  const double n = std::max(1, t.orders);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-14s %-13s %4d %9.1f %9.1f %9.2f %6.1f%% %6.1f%% %6.1f%% %6.1f%% %5.2f %8.5f %8.5f %7.3f %7.4f %6.3f "
                "%5.2f %9.2e %6.1f%% %5.2f",
                set.c_str(), planner.c_str(), t.orders, 1e3 * median(t.times),
                1e3 * (t.times.empty() ? 0.0 : *std::max_element(t.times.begin(), t.times.end())),
                1e3 * median(t.cpu),
                100.0 * static_cast<double>(t.packed) / static_cast<double>(std::max(1L, t.items)), 100.0 * t.full / n,
                100.0 * t.valid / n, 100.0 * t.insertable / n, t.violations / n, t.unsupported / n,
                t.paper_unsupported / n, t.cog_h / n, t.cog_off / n, t.fill / n, t.unstable / n, t.overlap / n,
                100.0 * t.util / n, t.min_support / n);
  return buf;
}

const char* kHeader =
    "set            planner        runs  med[ms]   max[ms]   cpu[ms] packed   full  valid  insert  viol unsup[m2] "
    "paperS[m2] cogH[m] cogOff[m] fill[m] unst  ovl[m3]   util  minSup";

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

using Clock = std::chrono::steady_clock;

/// CPU time of this process [s] (the bench runs one planner at a time on one thread).
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

Plan run_one(const Order& order, const std::string& planner, std::uint64_t seed, const BenchArgs& a,
             bool pso_default, double& seconds, double& cpu_seconds) {
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  Plan plan;
  if (planner == "robopack") {
    arrange::PlannerOptions o;
    o.seed = seed;
    if (a.time_limit >= 0) o.time_limit_s = a.time_limit;
    o.clearance = a.clearance_m;
    o.tip_acceleration = a.tip_acceleration;
    if (a.brace) o.tip_last_push = sim::last_push(sim::default_transport());
    o.polish_moves = a.polish_moves;
    plan = arrange::plan_robopack(order, o);
  } else {
    arrange::PsoOptions o;
    o.seed = seed;
    o.compared = planner == "pso-compared";
    if (!pso_default) {
      o.particles = a.pso_particles;
      o.iterations = a.pso_iterations;
    }
    plan = arrange::plan_pso(order, o);
  }
  seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  cpu_seconds = cpu_now() - c0;
  return plan;
}

}  // namespace

// robopack bench: run time and every quality figure of the planners on the paper order,
// the paper's simulation conditions, seeded generated orders and BR1-BR3.
void add_bench_command(CLI::App& app, Io& io) {
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Compare the planners on the paper order, simulation conditions, "
                                          "generated orders and BR1-BR3");
  cmd->add_option("--sets", a->sets, "Comma-separated sets: paper, sim, generated, br");
  cmd->add_option("--planners", a->planners, "Comma-separated planners: robopack, pso, pso-compared");
  cmd->add_option("--paper-runs", a->paper_runs, "robopack seeds on the paper order")->check(CLI::Range(1, 1000));
  cmd->add_option("--generated", a->generated, "Number of generated orders")->check(CLI::Range(1, 100000));
  cmd->add_option("--pso-particles", a->pso_particles, "PSO swarm size on sim/generated orders")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--pso-budget,--pso-iterations", a->pso_iterations, "PSO iterations on sim/generated orders")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--pso-default-on-paper", a->pso_default_on_paper,
                  "Also run PSO at its default budget on the paper order (true/false)");
  cmd->add_option("--br-dir", a->br_dir, "Folder of thpack1.txt ... thpack3.txt");
  cmd->add_option("--br-problems", a->br_problems, "Problems per BR set (first N)")->check(CLI::Range(1, 100));
  cmd->add_option("--br-time", a->br_time, "robopack budget per BR problem [s]")->check(CLI::Range(0.001, 600.0));
  cmd->add_option("--time-limit", a->time_limit, "robopack budget on the other sets [s] (default: its own)");
  cmd->add_option("--clearance", a->clearance,
                  "robopack's gap per side on the paper, sim and generated sets, in m or with mm/cm/m "
                  "(default 0: the library's, as PSO has none; BR is always 0)");
  cmd->add_option("--tip-acceleration", a->tip_acceleration,
                  "robopack's tipping check on the paper, sim and generated sets [m/s^2] (default 0: the "
                  "library's; robopack plan uses 3; BR is always 0)")
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_flag("--brace", a->brace,
                "robopack: brace the arrangement against the physics check's transport (as robopack plan --brace; "
                "needs --tip-acceleration > 0)");
  cmd->add_option("--polish-moves", a->polish_moves,
                  "robopack's polishing budget on the paper, sim and generated sets (default 0: the library's)")
      ->check(CLI::Range(0, 100000));
  cmd->callback([a, &io] {
    a->clearance_m = parse_length(a->clearance, "--clearance");
    const auto sets = split(a->sets);
    const auto planners = split(a->planners);
    for (const auto& p : planners)
      if (p != "robopack" && p != "pso" && p != "pso-compared") throw Error("--planners: unknown planner '" + p + "'");
    for (const auto& s : sets)
      if (s != "paper" && s != "sim" && s != "generated" && s != "br") throw Error("--sets: unknown set '" + s + "'");
    io.out << kHeader << "\n" << std::flush;
    std::vector<double> paper_robopack;
    std::vector<std::pair<std::string, double>> paper_pso_default;  // Median times for the speed-up line.
    auto run_set = [&](const std::string& name, const std::vector<Order>& orders, const std::string& planner,
                       int seeds, bool pso_default) -> Tally {
      Tally t;
      for (const Order& order : orders)
        for (int s = 1; s <= seeds; ++s) {
          double sec = 0, cpu = 0;
          const Plan plan = run_one(order, planner, static_cast<std::uint64_t>(s), *a, pso_default, sec, cpu);
          t.add(order, plan, sec, cpu);
        }
      io.out << row(name, planner + (pso_default && planner != "robopack" ? "*" : ""), t) << "\n" << std::flush;
      return t;
    };
    if (has(sets, "paper")) {
      const std::vector<Order> paper{arrange::paper_order()};
      for (const auto& p : planners) {
        if (p == "robopack") {
          paper_robopack.push_back(median(run_set("paper", paper, p, a->paper_runs, false).cpu));
        } else {
          run_set("paper", paper, p, 1, false);
          // At its default budget, as many seeds as robopack: the fair side-by-side.
          if (a->pso_default_on_paper)
            paper_pso_default.emplace_back(p, median(run_set("paper", paper, p, a->paper_runs, true).cpu));
        }
      }
      if (!paper_robopack.empty() && !paper_pso_default.empty() && paper_robopack.front() > 0)
        for (const auto& [name, t] : paper_pso_default) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "paper order, CPU time: %s* median %.1f ms / robopack median %.2f ms = %.0fx\n",
                        name.c_str(), 1e3 * t, 1e3 * paper_robopack.front(), t / paper_robopack.front());
          io.out << buf << std::flush;
        }
    }
    if (has(sets, "sim")) {
      const std::vector<Order> sim = arrange::simulation_orders(1);
      for (const char* cond : {"sim-1", "sim-2", "sim-3"}) {
        std::vector<Order> part;
        for (const Order& o : sim)
          if (o.name.rfind(cond, 0) == 0) part.push_back(o);
        for (const auto& p : planners) run_set(cond, part, p, 1, false);
      }
    }
    if (has(sets, "generated")) {
      std::vector<Order> gen;
      for (int k = 1; k <= a->generated; ++k) {
        arrange::GeneratorOptions g;
        g.seed = static_cast<std::uint64_t>(k);
        g.items = 5 + k % 21;
        gen.push_back(arrange::generate_order(g));
      }
      for (const auto& p : planners) run_set("generated", gen, p, 1, false);
    }
    if (has(sets, "br")) {
      for (int f = 1; f <= 3; ++f) {
        const std::filesystem::path path =
            std::filesystem::path(a->br_dir) / ("thpack" + std::to_string(f) + ".txt");
        std::vector<Order> br = arrange::read_br_file(path);
        if (static_cast<int>(br.size()) > a->br_problems) br.resize(static_cast<std::size_t>(a->br_problems));
        Tally t;
        for (const Order& order : br) {
          arrange::PlannerOptions o;
          o.goal = arrange::PlannerGoal::MaxVolume;
          o.min_support = 1.0;
          o.center_cog = false;
          o.time_limit_s = a->br_time;
          o.max_generations = 100000;
          o.max_local_moves = 0;
          const auto t0 = Clock::now();
          const double c0 = cpu_now();
          const Plan plan = arrange::plan_robopack(order, o);
          t.add(order, plan, std::chrono::duration<double>(Clock::now() - t0).count(), cpu_now() - c0);
        }
        io.out << row("BR" + std::to_string(f), "robopack", t) << "\n" << std::flush;
      }
    }
    io.out << "(* PSO at its default budget; otherwise " << a->pso_particles << " particles x " << a->pso_iterations
           << " iterations. Means per order; valid = no overlap, inside, no hard rule, every item stable.)\n";
  });
}

}  // namespace robopack::cli
