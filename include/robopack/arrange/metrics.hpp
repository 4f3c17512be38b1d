#pragma once
/// @file
/// Evaluation of an arrangement: every term of the paper's objective exactly as it defines
/// them (Eq. 1–2 and Sec. 3.3–3.4, restated in shared/reference/method.md), and robopack's
/// own precise measures (union-based support, static stability, volume outside).
///
/// Conventions (only packed items count, everywhere):
/// - The paper's overlap: V_overlap = Σ_{i<j} ol_x·ol_y·ol_z with ol from its Eq. 2
///   (geometry.hpp paper_overlap_length()); F_overlap = 1 / (V_overlap + ε_overlap).
///   [choice] An overlap length up to MetricsOptions::min_overlap (1 µm) counts as 0, here
///   and in overlap_volume, so that items stacked exactly (whose computed faces interpenetrate
///   by rounding, ~1e-17 m) are not reported as overlapping; likewise protrusions through
///   the container's walls up to min_overlap count as inside.
/// - The paper's COG: G = Σ m_i p_i / Σ m_i, C the centre of the container's floor,
///   d_COG = ‖G − C‖ (3-D); F_COG = 1 / (d_COG + ε_COG). With no item packed, G = C.
/// - The paper's support, "single supporting item" as the paper writes it: s_i = 0 when
///   i is on the floor (bottom within the contact tolerance of z = 0); W·D − max_j ol_x·ol_y
///   over the items j it rests on (bottom of i within the tolerance of the top of j,
///   footprints overlapping); W·D when it touches nothing below. S_contact = Σ s_i;
///   F_contact = 1 / (S_contact + ε_contact).
/// - Rules: C = rules::penalty_sum(); F_type = 1 / (C + ε_type).
/// - F = ω1·F_overlap + ω2·F_COG + ω3·F_contact + ω4·F_type.
/// - robopack's support: the contact patches of i are its whole base when on the floor,
///   otherwise its footprint's intersections with the top faces it rests on; supported
///   fraction = union area of the patches / base area; i is stable when the horizontal
///   projection of its centre (its centre of mass: uniform density) lies inside the convex
///   hull of its patches.
/// Cost: O(n²) for n packed items (plus the rule engine, see rules/engine.hpp).

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/core/status.hpp"
#include "robopack/rules/engine.hpp"

#include <vector>

namespace robopack::arrange {

/// The paper's constants and weights (method.md, "Arrangement objective").
struct PaperConstants {
  double eps_overlap = 1e-6;        ///< ε_overlap [m^3].
  double eps_cog = 1e-3;            ///< ε_COG [m].
  double eps_contact = 1e-3;        ///< ε_contact [m^2].
  double eps_type = 1.0;            ///< ε_type.
  double w_overlap = 10'000'000.0;  ///< ω1.
  double w_cog = 800'000.0;         ///< ω2.
  double w_contact = 500'000.0;     ///< ω3.
  double w_type = 300'000.0;        ///< ω4.
};

/// Options of the evaluation.
struct MetricsOptions {
  double contact_tolerance = 0.001;   ///< Gap still counted as touching [m].
  double stability_tolerance = 1e-6;  ///< Slack when testing the COM against the support hull [m].
  double min_overlap = 1e-6;          ///< Overlap lengths up to this count as mere touching [m].
  PaperConstants paper;               ///< The paper's constants and weights.

  /// The rule engine's options implied by these.
  rules::RuleOptions rule_options() const { return {contact_tolerance, min_overlap}; }
};

/// The paper's terms.
struct PaperTerms {
  double v_overlap = 0;  ///< Σ_{i<j} v_ij [m^3].
  double d_cog = 0;      ///< ‖G − C‖ [m].
  double s_contact = 0;  ///< Σ s_i with a single supporting item per i [m^2].
  double c = 0;          ///< Σ rule penalties (the paper's C).
  double f_overlap = 0;  ///< 1 / (V_overlap + ε_overlap).
  double f_cog = 0;      ///< 1 / (d_COG + ε_COG).
  double f_contact = 0;  ///< 1 / (S_contact + ε_contact).
  double f_type = 0;     ///< 1 / (C + ε_type).
  /// ω1·F_overlap + ω2·F_COG + ω3·F_contact + ω4·F_type; for the compared method only
  /// ω1·F_overlap + ω2·F_COG (the other terms are still filled in, but not summed).
  double f = 0;
};

/// Per packed item.
struct ItemMetrics {
  int item = -1;                      ///< Item index.
  bool on_floor = false;              ///< Bottom within tolerance of the floor.
  std::vector<int> supporters;        ///< Items whose top faces touch its bottom face, ascending.
  double support_ratio = 0;           ///< Supported fraction of its base (union of patches).
  double unsupported_area = 0;        ///< Base area minus union of contact patches [m^2].
  double paper_unsupported_area = 0;  ///< The paper's s_i (single best supporter) [m^2].
  bool stable = false;                ///< Its centre of mass is inside its support's convex hull.
};

/// Everything measured about one plan.
struct Metrics {
  int items_total = 0;                       ///< Items in the order.
  int items_packed = 0;                      ///< Items the plan packs.
  PaperTerms paper;                          ///< The paper's terms, all four summed.
  double overlap_volume = 0;                 ///< Σ pairwise intersection volumes [m^3].
  double outside_volume = 0;                 ///< Item volume outside the container [m^3].
  double unsupported_area = 0;               ///< Σ union-based unsupported base area [m^2].
  double paper_unsupported_area = 0;         ///< = paper.s_contact [m^2].
  std::vector<rules::Violation> violations;  ///< Every broken (rule, item, other), sorted.
  int rule_violations = 0;                   ///< Distinct (rule, item) pairs.
  Vec3 cog = Vec3::Zero();                   ///< Centre of gravity of packed items [m] (C if none).
  double cog_height = 0;                     ///< G.z [m].
  double cog_offset = 0;              ///< Horizontal distance of G from the floor centre [m].
  double min_support_ratio = 1;       ///< Over packed items (1 if none).
  int unstable_items = 0;             ///< Packed items whose COM is outside their support hull.
  double utilization = 0;             ///< Packed volume / container volume.
  double fill_height = 0;             ///< Highest top face [m] (0 if none).
  std::vector<ItemMetrics> per_item;  ///< Packed items, in item index order.

  /// Whether the plan is physically valid: overlap and outside volume at most `tol`
  /// [m^3], every packed item stable and supported at least `min_support` − `tol` of its
  /// base, no hard rule of `order` broken. Unpacked items do not make a plan invalid.
  bool valid(const Order& order, double min_support = 0.0, double tol = 1e-9) const;
};

/// Evaluate `plan` for `order`. Throws robopack::Error if the plan does not have one
/// placement per order item.
Metrics evaluate(const Order& order, const Plan& plan, const MetricsOptions& options = {});

/// A plan's status (core/status.hpp): failed when no item is packed, or when items overlap or
/// stick out of the container (more than 1 mm^3 in all: below that it is the numerics of
/// touching faces); partial when some items are left out; ok when every item is packed.
/// Rule violations, support and the centre of gravity are measures, not part of the status.
Status status_of(const Metrics& metrics);

/// The paper's terms only (faster; used by optimisers). If `contact_and_type` is false,
/// F is the "compared method": ω1·F_overlap + ω2·F_COG (S_contact, C and their F terms are
/// still computed and reported, but not summed into F).
PaperTerms paper_terms(const Order& order, const Plan& plan, const MetricsOptions& options = {},
                       bool contact_and_type = true);

}  // namespace robopack::arrange
