// The options' checks (PlanOptions::validate, PackOptions::validate) and the planner names:
// plain code over the option values, which the fuzzed request reader links alone.
#include "robopack/core/error.hpp"
#include "robopack/io/limits.hpp"
#include "robopack/pack/options.hpp"

#include <cmath>
#include <string>

namespace robopack::pack {

std::string_view to_string(Planner p) {
  switch (p) {
    case Planner::robopack: return "robopack";
    case Planner::pso: return "pso";
    case Planner::pso_compared: return "pso-compared";
  }
  return "robopack";
}

Planner parse_planner(std::string_view name) {
  for (const Planner p : {Planner::robopack, Planner::pso, Planner::pso_compared})
    if (to_string(p) == name) return p;
  throw Error("planner: unknown planner '" + std::string(name) + "' (use robopack, pso or pso-compared)");
}

namespace {
[[noreturn]] void bad(const std::string& field, double value, const std::string& want) {
  throw Error("plan options: " + field + ": " + std::to_string(value) + " " + want);
}
[[noreturn]] void bad_job(const std::string& field, const std::string& value, const std::string& want) {
  throw Error("pack options: " + field + ": " + value + " " + want);
}
}  // namespace

void PlanOptions::validate() const {
  if (time_limit_s && !(std::isfinite(*time_limit_s) && *time_limit_s >= 0)) bad("time_limit_s", *time_limit_s, "must be a finite number >= 0");
  if (particles && *particles < 2) bad("particles", *particles, "must be >= 2");
  if (iterations && *iterations < 1) bad("iterations", *iterations, "must be >= 1");
  if (!(min_support >= 0 && min_support <= 1)) bad("min_support", min_support, "must be in [0, 1]");
  if (!(deformable_min_support >= 0 && deformable_min_support <= 1))
    bad("deformable_min_support", deformable_min_support, "must be in [0, 1]");
  if (!(clearance >= 0 && clearance < 0.1)) bad("clearance", clearance, "must be in [0, 0.1) m");
  if (!(tip_acceleration >= 0 && tip_acceleration <= 50)) bad("tip_acceleration", tip_acceleration, "must be in [0, 50] m/s^2");
  if (cup_diameter && !(*cup_diameter >= 0 && *cup_diameter <= 1)) bad("cup_diameter", *cup_diameter, "must be in [0, 1] m");
  if (!(max_suction_load > 0 && max_suction_load <= 1)) bad("max_suction_load", max_suction_load, "must be in (0, 1]");
}

void PackOptions::validate() const {
  plan.validate();
  if (replan_rounds < 1) bad_job("replan_rounds", std::to_string(replan_rounds), "must be >= 1");
  if (candidates < 1 || candidates > 64) bad_job("candidates", std::to_string(candidates), "must be in [1, 64]");
  if (feedback_rounds < 0 || feedback_rounds > 16)
    bad_job("feedback_rounds", std::to_string(feedback_rounds), "must be in [0, 16]");
  if (execute && !motion) bad_job("execute", "true", "needs the motion stage (motion is false)");
  if (fallback_clearance) {
    const double f = *fallback_clearance;
    if (!(f >= 0 && f < 0.1)) bad_job("fallback_clearance", std::to_string(f), "must be in [0, 0.1) m");
    if (f == plan.clearance) bad_job("fallback_clearance", std::to_string(f), "is the clearance itself; give another length");
  }
  if (!boxes.empty() && plan.planner != Planner::robopack)
    bad_job("boxes", std::to_string(boxes.size()) + " offered", "work with the robopack planner only");
  if (boxes.size() > io::limits::kMaxListEntries)
    bad_job("boxes", std::to_string(boxes.size()) + " offered", "must be at most " + std::to_string(io::limits::kMaxListEntries));
  if (max_boxes < 1 || max_boxes > 64) bad_job("max_boxes", std::to_string(max_boxes), "must be in [1, 64]");
  if (max_boxes > 1 && plan.planner != Planner::robopack)
    bad_job("max_boxes", std::to_string(max_boxes), "works with the robopack planner only");
  for (std::size_t k = 0; k < boxes.size(); ++k)
    for (int a = 0; a < 3; ++a)
      if (!(boxes[k][a] >= io::limits::kMinContainerSide && boxes[k][a] <= io::limits::kMaxContainerSide))
        bad_job("boxes[" + std::to_string(k) + "]", std::to_string(boxes[k][a]) + " m", "must be between 1 cm and 20 m");
  for (const double g : experiments.rating_release_gaps)
    if (!(std::isfinite(g) && g >= 0)) bad_job("experiments.rating_release_gaps", std::to_string(g), "must be finite and >= 0");
}

}  // namespace robopack::pack
