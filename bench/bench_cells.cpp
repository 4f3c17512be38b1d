// Robot-cell study (issue 27): generated orders 1..N (as `robopack bench --sets generated`:
// seed k, 5 + k % 21 items) packed on each cell given, in one run, the way `robopack pack
// ORDER --cell CELL --no-verify --no-execute` packs them (no physics, so no screening)
// (pack::prepare; pack::arrange: the arrangement planned with the robot's motions, items whose
// motion fails re-planned, motion::plan_with_robot; pack::check_motions: the kept motions
// re-validated densely). One candidate: the physics screening (pack's default) picks among
// candidates that each went through the same motion planning.
// Prints per cell: the packed items with valid motions, and the motion planner's CPU per
// item on the kept plans (this thread's CPU clock, so the figure does not depend on the
// machine's load): median, p90, max. Not a test: it prints figures.
//
//   bench_cells [N] [CELL ...]      (default: 30 orders; data/cells/default.json and ur10.json)
#include "bench_common.hpp"
#include "robopack/arrange/generate.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/cell_json.hpp"
#include "robopack/io/data_dir.hpp"
#include "robopack/motion/planner.hpp"
#include "robopack/pack/run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace robopack;
using bench::quantile;
using bench::thread_cpu_s;

struct CellFigures {
  int items = 0, packed = 0, valid = 0, orders_all_valid = 0, revalidation_failures = 0;
  std::vector<double> item_cpu_ms;
  double wall_s = 0;
  std::vector<std::string> failures;
};

CellFigures study(const std::filesystem::path& cell, int orders) {
  CellFigures f;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k <= orders; ++k) {
    arrange::GeneratorOptions g;
    g.seed = static_cast<std::uint64_t>(k);
    g.items = 5 + k % 21;
    const Order order = arrange::generate_order(g);
    pack::PackOptions o;
    o.cell = cell;
    o.verify = o.execute = o.report = false;
    o.candidates = 1;
    o.feedback_rounds = 0;
    const pack::Setup s = pack::prepare(order, o);
    pack::PackResult r;
    pack::arrange(s, r);
    try {
      pack::check_motions(s, r);
    } catch (const Error& e) {
      ++f.revalidation_failures;
      f.failures.push_back("order " + std::to_string(k) + ": " + e.what());
    }
    int packed = 0, valid = 0;
    for (const motion::ItemMotion& m : r.motions->items) {
      if (m.status == motion::MotionStatus::NotPacked) continue;
      ++packed;
      if (m.status == motion::MotionStatus::Success) {
        ++valid;
      } else {
        f.failures.push_back("order " + std::to_string(k) + ", " + m.item_id + ": " +
                             std::string(motion::to_string(m.status)) + ": " + m.message);
      }
    }
    f.items += static_cast<int>(order.items.size());
    f.packed += packed;
    f.valid += valid;
    f.orders_all_valid += valid == packed ? 1 : 0;
    // The motion planner's CPU per item on the kept plan, with the kept candidate's options
    // (as check_motions rebuilds them); the same motions as the arrange stage found.
    const motion::MotionOptions mo = pack::motion_options(s, r.screening.candidates[r.screening.chosen].seed);
    double last = thread_cpu_s();
    const motion::MotionResult again =
        motion::plan_motions(*s.robot_cell, s.order, r.plan, mo, s.reach ? &*s.reach : nullptr,
                             [&](const motion::ItemMotion& m) {
                               const double now = thread_cpu_s();
                               if (m.status != motion::MotionStatus::NotPacked) f.item_cpu_ms.push_back(1000 * (now - last));
                               last = now;
                             });
    if (again.succeeded != r.motions->succeeded) {
      f.failures.push_back("order " + std::to_string(k) + ": re-planning the kept plan gave " +
                           std::to_string(again.succeeded) + " valid motions, the arrange stage " +
                           std::to_string(r.motions->succeeded));
    }
    std::fprintf(stderr, "  %s order %d: %d items, %d packed, %d with valid motions\n", cell.stem().c_str(), k,
                 static_cast<int>(order.items.size()), packed, valid);
  }
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  int orders = 30;
  std::vector<std::filesystem::path> cells;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i == 1 && !a.empty() && std::all_of(a.begin(), a.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      orders = std::max(1, std::atoi(a.c_str()));
    } else {
      cells.emplace_back(a);
    }
  }
  if (cells.empty()) cells = {io::default_cell_path(), io::data_dir() / "cells" / "ur10.json"};
  std::printf("generated orders 1-%d (seed k, 5 + k %% 21 items), packed as `robopack pack --cell CELL --no-verify "
              "--no-execute` packs them (one candidate, no physics screening)\n\n",
              orders);
  std::printf("| cell | items | packed | with valid motions | orders all valid | re-validation failures | "
              "motion CPU per item: median | p90 | max | wall |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> notes;
  for (const auto& cell : cells) {
    try {
      const CellFigures f = study(cell, orders);
      std::printf("| %s | %d | %d | %d (%.1f %%) | %d of %d | %d | %.1f ms | %.1f ms | %.1f ms | %.0f s |\n",
                  cell.stem().c_str(), f.items, f.packed, f.valid, f.packed ? 100.0 * f.valid / f.packed : 0.0,
                  f.orders_all_valid, orders, f.revalidation_failures, quantile(f.item_cpu_ms, 0.5),
                  quantile(f.item_cpu_ms, 0.9), quantile(f.item_cpu_ms, 1.0), f.wall_s);
      std::fflush(stdout);
      for (const auto& s : f.failures) notes.push_back(cell.stem().string() + ": " + s);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_cells: %s: %s\n", cell.string().c_str(), e.what());
      return 1;
    }
  }
  std::printf("\nitems without a valid motion (%zu):\n", notes.size());
  for (const auto& n : notes) std::printf("  %s\n", n.c_str());
  return 0;
}
