#include "commands.hpp"
#include "physics_options.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/sim/result_json.hpp"
#include "robopack/sim/verify.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

namespace robopack::cli {


// robopack verify ORDER PLAN [--json] [--render DIR]: the physics check in MuJoCo
// (docs/physics.md).
void add_verify_command(CLI::App& app, Io& io) {
  struct Args {
    std::string order, plan, mjcf;
    bool render_steps = false;
    int width = 800, height = 600;
    PhysicsArgs shared;
    sim::VerifyOptions options;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("verify", "Check a plan in physics simulation (MuJoCo): place, settle, transport");
  cmd->add_option("ORDER", args->order, "Order file (JSON)")->required();
  cmd->add_option("PLAN", args->plan, "Plan file (JSON)")->required();
  add_physics_options(cmd, args->shared, args->options, args->width, args->height,
                      "Write PNG pictures of the final state to this folder");
  cmd->add_flag("--render-steps", args->render_steps, "With --render: also one picture per packing step");
  cmd->add_option("--mjcf", args->mjcf, "Also write the MuJoCo model (MJCF) to this file");
  cmd->add_option("--release-gap", args->options.release_gap, "Release height above the planned pose [m]")
      ->capture_default_str();
  cmd->callback([args, &io] {
    const Order order = io::read_order_file(args->order);
    const Plan plan = io::read_plan_file(args->plan, order);
    sim::VerifyOptions options = args->options;
    apply_transport(args->shared, options);
    if (!args->shared.render_dir.empty()) {
      options.render.final_views = true;
      options.render.per_step = args->render_steps;
    } else if (args->render_steps) {
      throw Error("--render-steps needs --render DIR");
    }
    options.render.width = args->width;
    options.render.height = args->height;
    options.validate();
    sim::verify_steps(plan.placements.size(), options);  // refuses unbounded work before anything is written
    if (!args->mjcf.empty()) io::refuse_overwriting_inputs(args->mjcf, {args->order, args->plan}, "--mjcf");
    if (!args->mjcf.empty()) io::write_text_file(args->mjcf, sim::build_scene(order, plan, options).mjcf);

    std::vector<sim::Image> images;
    const auto progress = [&io, quiet = args->shared.quiet](std::string_view stage, int done, int total) {
      if (!quiet) io.err << "verify: " << stage << " " << done << "/" << total << "\n";
    };
    const sim::VerifyResult r = sim::verify(order, plan, options, &images, progress);

    const std::vector<std::string> pictures = args->shared.render_dir.empty()
                                                  ? std::vector<std::string>{}
                                                  : sim::write_pictures(args->shared.render_dir, images);
    io.report(sim::status_of(r));
    if (args->shared.json) {
      io.out << sim::verify_to_json(r, options, pictures).dump(2) << "\n";
      return;
    }
    io.out << "item                     pos.err[mm] angle[deg] tilt[deg] rest  ok\n";
    for (const sim::ItemCheck& c : r.items) {
      std::string id = c.id.substr(0, 24);
      id.resize(24, ' ');
      io.out << id << " " << fixed(1000.0 * c.position_error, 1) << "\t" << fixed(c.orientation_error * 57.29578, 2)
             << "\t" << fixed(c.tilt * 57.29578, 2) << "\t" << (c.at_rest ? "yes" : "NO") << "\t"
             << (c.toppled ? "TOPPLED" : c.within_tolerance ? "yes" : "no") << "\n";
    }
    io.out << r.message << " (simulated " << fixed(r.simulated_time, 2) << " s in " << r.steps << " steps, "
           << fixed(r.wall_time, 2) << " s wall)\n";
    for (const std::string& p : pictures) io.out << "wrote " << p << "\n";
  });
}

}  // namespace robopack::cli
