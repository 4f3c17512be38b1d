#pragma once
/// @file
/// The reference method: particle-swarm optimisation of the paper's objective F
/// (Kennedy & Eberhart 1995; the paper's Sec. 3, restated in shared/reference/method.md).
/// `compared = true` gives the paper's "compared method" (Li et al.): F_overlap + F_COG only.
///
/// The optimiser is the standard global-best PSO with the constriction coefficients of
/// Clerc & Kennedy (2002), "The particle swarm — explosion, stability, and convergence in a
/// multidimensional complex space", IEEE Trans. Evol. Comput. 6(1): w = χ = 0.7298,
/// c1 = c2 = χ·2.05 = 1.49618 (also the values recommended by Eberhart & Shi 2000, and by
/// the SPSO reference implementations), velocity clamping to a fraction of each dimension's
/// range (Eberhart & Shi 2000, "Comparing inertia weights and constriction factors in
/// particle swarm optimization", CEC), and absorbing walls (a coordinate leaving its range
/// is put back on the bound and its velocity zeroed; Robinson & Rahmat-Samii 2004).
///
/// Encoding (docs/pso.md): 4 dimensions per item, each in [0, 1]. Three place the item's
/// centre so that the item lies inside the container for its orientation:
/// x = W'/2 + u_x·(L_x − W'), likewise y, z (W', D', H' the oriented size). The fourth
/// selects the orientation among the item's allowed orientations that fit the container:
/// index ⌊u_o·k⌋ of the k allowed ones (the paper enumerates all 6^N combinations instead,
/// which is infeasible for 11 items). All items are packed (the paper places all).

#include "robopack/arrange/metrics.hpp"
#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace robopack::arrange {

/// Called now and then during long work with the fraction done in [0, 1].
using ProgressFn = std::function<void(double fraction)>;

/// Options of plan_pso(). Defaults: the budget measured in docs/pso.md (quality vs budget).
struct PsoOptions {
  std::uint64_t seed = 1;      ///< Random seed; same seed, same plan (unless time_limit_s cuts it).
  int particles = 100;         ///< Swarm size, >= 2.
  int iterations = 2000;       ///< Iterations per run, >= 1 (all restarts together).
  bool compared = false;       ///< The paper's compared method: F_overlap + F_COG only.
  double time_limit_s = 0.0;   ///< Stop early after this wall time [s]; 0: no limit.
  MetricsOptions metrics;      ///< Constants, weights and tolerances of the objective.
  ProgressFn progress;         ///< Optional progress callback.

  double inertia = 0.7298;        ///< w (Clerc–Kennedy constriction χ), in [0, 1).
  double cognitive = 1.49618;     ///< c1, attraction to the particle's own best, >= 0.
  double social = 1.49618;        ///< c2, attraction to the swarm's best, >= 0.
  /// Velocity clamp per iteration, as a fraction of a dimension's range, in (0, 1]; 1 is
  /// Eberhart & Shi's v_max = x_max recommended with constriction.
  double max_velocity = 1.0;
  /// Restart the swarm (keeping the best plan found) after this many iterations without
  /// improvement of the swarm's best F; 0: never restart (plain PSO).
  int stall_iterations = 200;
  double overlap_tolerance = 1e-9;  ///< V_overlap above this [m^3] makes the plan a failure.

  /// Throws robopack::Error naming the bad field and its value.
  void validate() const;
};

/// Run PSO on `order`. A plan whose V_overlap > options.overlap_tolerance is returned with
/// summary.success = false and the reason in summary.message (the paper rejects such
/// results); its positions are still filled in. Every item is packed; the sequence is
/// bottom_up_sequence(). Throws robopack::Error on invalid options or when an item fits
/// the container in none of its allowed orientations.
Plan plan_pso(const Order& order, const PsoOptions& options);

/// The paper's terms of an order's arrangements, evaluated fast and without allocation
/// (the hot loop of PSO). Equal to paper_terms() (metrics.hpp) of the same arrangement
/// with every item packed; see there for the definitions. Follows the model / workspace
/// split: this object is the immutable description, Workspace holds the scratch memory.
class PaperObjective {
 public:
  /// Scratch memory of evaluate(), made by make_workspace(); reuse it between calls.
  struct Workspace {
    std::vector<double> lo, hi;        ///< Box corners, 3 per item [m].
    std::vector<std::uint64_t> up;     ///< Bitsets: items above item i (closure), `words` each.
    int words = 0;                     ///< 64-bit words per bitset.
  };

  /// Precompute what evaluate() needs for `order` (sizes, masses, rule selectors).
  /// `contact_and_type` false: F is the compared method's ω1·F_overlap + ω2·F_COG.
  PaperObjective(const Order& order, const MetricsOptions& options, bool contact_and_type = true);

  /// A workspace sized for this order.
  Workspace make_workspace() const;

  /// The terms for item centres `centres` [m] and orientations `orientations` (one each per
  /// order item, all packed). With `all_terms` false and the compared method, S_contact
  /// and C are skipped (left 0, and F_contact, F_type too) for speed. No allocation.
  PaperTerms evaluate(std::span<const Vec3> centres, std::span<const Orientation> orientations,
                      Workspace& ws, bool all_terms = true) const;

  /// Number of items.
  int size() const { return n_; }

 private:
  /// One rule as bit masks over items.
  struct RuleData {
    Relation relation;
    double penalty, margin;
    std::vector<std::uint64_t> subject, object;  ///< Items matching the selectors.
  };
  int n_ = 0;
  int words_ = 1;
  std::vector<Vec3> size_;     ///< Own sizes (W, D, H) [m].
  std::vector<double> mass_;   ///< [kg].
  double total_mass_ = 0;
  Vec3 floor_centre_ = Vec3::Zero();
  MetricsOptions options_;
  bool contact_and_type_ = true;
  bool need_stack_ = false;
  std::vector<RuleData> rules_;
};

}  // namespace robopack::arrange
