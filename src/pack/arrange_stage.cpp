// Stage 1, arrange: candidates planned (arrangement and motions together) and screened in physics.
#include "robopack/arrange/metrics.hpp"
#include "robopack/core/error.hpp"
#include "robopack/io/plan_json.hpp"
#include "robopack/io/trajectory_json.hpp"
#include "robopack/motion/replan.hpp"
#include "event.hpp"
#include "robopack/pack/run.hpp"

#include <iomanip>
#include <sstream>
#include <string>

namespace robopack::pack {

namespace {

/// Thrown by the screening's callbacks when the job is cancelled; caught by arrange().
struct Cancelled {};

/// A length [m] as pack prints it, e.g. "1.5 mm".
std::string mm(double metres) {
  std::ostringstream t;
  t << 1000.0 * metres << " mm";
  return t.str();
}

/// The progress of one stage: its start and its lines.
struct Say {
  const Setup& setup;
  const Callbacks& callbacks;
  Stage stage;
  void start(const std::string& text) const { detail::emit(setup, callbacks, stage, true, text); }
  void line(const std::string& text) const { detail::emit(setup, callbacks, stage, false, text); }
};

std::string item_ids(const Order& order, const std::vector<int>& items) {
  std::string s;
  for (int i : items) s += (s.empty() ? "" : ", ") + order.items[static_cast<std::size_t>(i)].id;
  return s;
}

/// What a candidate's variant changes, e.g. ", fallback clearance 1.5 mm" ("" for the first).
std::string variant_text(const Setup& s, int variant) {
  if (variant <= 0) return "";
  const Variant& v = s.variants[static_cast<std::size_t>(variant)];
  if (v.fallback_clearance) return ", fallback clearance " + mm(v.clearance);
  return ", braced (the brace fallback)";
}

std::string candidate_name(const Setup& s, const sim::ScreenedCandidate& c, int index) {
  std::string name = "candidate " + std::to_string(index + 1);
  const std::string fallback = variant_text(s, c.variant);
  if (c.feedback_round == 0 && c.variant == 0)
    name += " of " + std::to_string(s.screen.seeds) + " (seed " + std::to_string(c.seed) + ")";
  else if (c.feedback_round == 0)
    name += " (seed " + std::to_string(c.seed) + fallback + ")";
  else
    name += " (feedback " + std::to_string(c.feedback_round) + " from candidate " + std::to_string(c.parent + 1) +
            ", seed " + std::to_string(c.seed) + fallback +
            (c.restricted.empty() ? std::string(", nothing restricted")
                                  : ", stable orientations for " + item_ids(s.order, c.restricted)) +
            ")";
  return name;
}

/// The re-planning rounds' progress lines.
void show_round(const Order& order, const motion::ReplanRound& r, const Say& say) {
  std::ostringstream line;
  line << "  round " << r.round << ": " << r.packed << " packed, " << r.succeeded << " of " << r.attempted
       << " motions valid, out-of-reach placements rejected: " << r.filtered;
  if (r.side_filtered > 0) line << ", side grasps out of reach: " << r.side_filtered;
  line << " (arrangement " << std::fixed << std::setprecision(2) << r.arrange_time_s << " s, motions "
       << r.motion_time_s << " s)";
  say.line(line.str());
  if (!r.left_out.empty()) {
    std::string t = "    left unpacked, their motion failed in the best round:";
    for (const int i : r.left_out) t += " " + order.items[static_cast<std::size_t>(i)].id;
    say.line(t);
  }
  for (const motion::Veto& v : r.new_vetoes)
    say.line("    " + order.items[static_cast<std::size_t>(v.item)].id + ": " + v.reason +
             "; kept away from there in the next round");
}

/// Plans one candidate of `o` (the order, some orientation sets restricted) with `seed` and
/// `variant`. `say` gets the progress lines, `tag` empty: the plan is announced as the stage.
sim::PlannedCandidate plan_candidate(const Setup& s, const Order& o, std::uint64_t seed, int variant,
                                     const std::string& tag, const Say& say) {
  const auto announce = [&](const std::string& what) {
    if (tag.empty()) say.start(what);
    else say.line("  " + tag + ": " + what);
  };
  sim::PlannedCandidate c;
  PlanOptions po = s.options.plan;
  po.seed = seed;
  const bool robopack = po.planner == Planner::robopack;
  const std::string planner(to_string(po.planner));
  if (robopack) {  // the variant's clearance and bracing
    const Variant& v = s.variants[static_cast<std::size_t>(variant)];
    po.brace = v.brace;
    po.clearance = v.clearance;
  }
  if (!s.options.motion) {
    announce("planning the arrangement (" + planner + ")");
    // `o` is cup-filtered already for robopack's planner (see below).
    c.plan = robopack ? arrange::plan_robopack(o, planner_options(po, s.cup_filtered->cups)) : plan(o, po, s.cell_cups);
  } else if (robopack) {
    announce("planning the arrangement and the robot's motions (robopack, up to " +
             std::to_string(s.options.replan_rounds) + " rounds)");
    motion::ReplanOptions ro;
    ro.max_rounds = s.options.replan_rounds;
    motion::RobotPlan rp = motion::plan_with_robot(o, planner_options(po, s.cup_filtered->cups), *s.robot_cell, motion_options(s, seed),
                                                   &*s.reach, ro,
                                                   [&](const motion::ReplanRound& r) { show_round(s.order, r, say); });
    c.plan = std::move(rp.plan);
    c.motions = std::move(rp.motion);
    std::ostringstream line;
    line << "re-planning: " << rp.rounds.size() << " round" << (rp.rounds.size() == 1 ? "" : "s") << ", kept round "
         << rp.chosen_round << ", " << rp.vetoes.size() << " placements vetoed\n";
    c.note = line.str();
  } else {
    announce("planning the arrangement (" + planner + ") and the robot's motions");
    c.plan = plan(o, po, s.cell_cups);
    c.motions = motion::plan_motions(*s.robot_cell, s.order, c.plan, motion_options(s, seed), &*s.reach);
  }
  // Robopack plans an order that is already cup-filtered: plan() found nothing to exclude,
  // so the items the filter left without an orientation get their reason here.
  if (s.cup_filtered) arrange::apply_cup_filter(*s.cup_filtered, s.order, c.plan);
  return c;
}

/// The fallbacks the screening may try, as its first progress line says.
std::string fallback_plan_text(const Setup& s) {
  std::string t;
  for (std::size_t v = 1; v < s.variants.size(); ++v)
    t += (t.empty() ? "" : ", then ") +
         (s.variants[v].fallback_clearance ? "at a fallback clearance of " + mm(s.variants[v].clearance)
                                           : std::string("braced"));
  return t.empty() ? t : ", the same " + t + " if items stay off target";
}

/// A checked candidate's progress line.
std::string checked_line(const Setup& s, const sim::ScreenedCandidate& c, int index) {
  std::ostringstream l;
  l << "  " << candidate_name(s, c, index) << ": " << c.items_packed << " packed, "
    << (c.planned.motions ? std::to_string(c.planned.motions->succeeded) + " motions valid, " : std::string())
    << (c.items_without_motion > 0 ? std::to_string(c.items_without_motion) + " without a motion left out of the check, "
                                   : std::string())
    << "physics check " << c.items_within_tolerance << " of " << c.items_checked << " within tolerance, "
    << c.toppled_items << " toppled, largest displacement " << std::fixed << std::setprecision(1)
    << 1000.0 * c.max_displacement << " mm (plan " << std::setprecision(2) << c.plan_wall_time_s << " s, check "
    << c.verify_wall_time_s << " s)";
  return l.str();
}

sim::ScreenResult screen(const Setup& s, const Callbacks& cb, const Say& say) {
  const Order& base = s.cup_filtered ? s.cup_filtered->order : s.order;
  say.start("planning " + std::to_string(s.screen.seeds) + " candidate" + (s.screen.seeds == 1 ? "" : "s") +
            " (seeds " + std::to_string(s.screen.first_seed) + " to " +
            std::to_string(s.screen.first_seed + static_cast<std::uint64_t>(s.screen.seeds - 1)) + ") and up to " +
            std::to_string(s.screen.feedback_rounds) + " with the physics feedback" + fallback_plan_text(s) +
            ", checking each in physics (MuJoCo)");
  std::string tag;
  sim::ScreenProgress progress;
  progress.started = [&](const sim::ScreenedCandidate& c, int index) {
    if (cb.cancelled && cb.cancelled()) throw Cancelled{};
    tag = candidate_name(s, c, index);
  };
  progress.checked = [&](const sim::ScreenedCandidate& c, int index) { say.line(checked_line(s, c, index)); };
  const sim::VariantPlanner planner = [&](const Order& o, std::uint64_t seed, int variant) {
    return plan_candidate(s, o, seed, variant, tag, say);
  };
  return sim::screen_candidates(base, planner, s.screen, progress);
}

}  // namespace

motion::MotionOptions motion_options(const Setup& s, std::uint64_t seed) {
  motion::MotionOptions mo;
  mo.seed = seed;
  if (s.options.plan.cup_diameter) mo.suction.cup_diameter = *s.options.plan.cup_diameter;
  mo.suction.max_load = s.options.plan.max_suction_load;
  return mo;
}

void arrange(const Setup& s, PackResult& r, const Callbacks& cb) {
  const Say say{s, cb, Stage::arrange};
  r.variants = s.variants;
  r.screened = s.options.screening();
  r.cups.clear();  // the cup filter's (none: no filter)
  if (s.cup_filtered)
    for (const arrange::CupOptions& c : s.cup_filtered->cups) r.cups.push_back(c.diameter);
  if (!r.screened) {
    const Order& base = s.cup_filtered ? s.cup_filtered->order : s.order;
    sim::ScreenedCandidate c;
    c.seed = s.options.plan.seed;
    c.planned = plan_candidate(s, base, c.seed, 0, "", say);
    const arrange::Metrics m = arrange::evaluate(s.order, c.planned.plan);
    c.items_packed = m.items_packed;
    c.objective = m.paper.f;
    r.screening.candidates.push_back(std::move(c));
  } else {
    try {
      r.screening = screen(s, cb, say);
    } catch (const Cancelled&) {
      r.interrupted = true;
      return;
    }
  }
  for (std::size_t k = 0; k < r.screening.candidates.size(); ++k)
    r.candidate_names.push_back(candidate_name(s, r.screening.candidates[k], static_cast<int>(k)));
  sim::ScreenedCandidate& best = r.screening.candidates[r.screening.chosen];
  r.plan = std::move(best.planned.plan);
  r.motions = std::move(best.planned.motions);
  r.note = best.planned.note;
  r.metrics = arrange::evaluate(s.order, r.plan);
  if (r.motions) {
    r.trajectories = io::motion_to_json(s.order, *s.robot_cell, *r.motions);
    (*r.trajectories)["plan_digest"] = io::plan_digest(s.order, r.plan);  // execute checks it runs this plan
  }
  r.stage_status.emplace_back(Stage::arrange, arrange::status_of(r.metrics));
}

}  // namespace robopack::pack
