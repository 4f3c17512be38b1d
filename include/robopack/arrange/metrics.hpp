#pragma once
/// @file
/// Evaluation of an arrangement: every term of the paper's objective exactly as it defines
/// them (Eq. 1–2 and Sec. 3.3–3.4, restated in shared/reference/method.md), and robopack's
/// own precise measures (union-based support, static stability, volume outside).

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/rules/engine.hpp"

#include <vector>

namespace robopack::arrange {

/// The paper's constants and weights.
struct PaperConstants {
  double eps_overlap = 1e-6;  ///< ε_overlap [m^3].
  double eps_cog = 1e-3;      ///< ε_COG [m].
  double eps_contact = 1e-3;  ///< ε_contact [m^2].
  double eps_type = 1.0;      ///< ε_type.
  double w_overlap = 10'000'000.0;  ///< ω1.
  double w_cog = 800'000.0;         ///< ω2.
  double w_contact = 500'000.0;     ///< ω3.
  double w_type = 300'000.0;        ///< ω4.
};

struct MetricsOptions {
  double contact_tolerance = 0.001;  ///< Gap still counted as touching [m].
  double stability_tolerance = 1e-6; ///< Slack when testing the COM against the support hull [m].
  PaperConstants paper;              ///< The paper's constants and weights.
};

/// The paper's terms.
struct PaperTerms {
  double v_overlap = 0;  ///< Σ_{i<j} v_ij [m^3].
  double d_cog = 0;      ///< ‖G − C‖ [m].
  double s_contact = 0;  ///< Σ s_i with a single supporting item per i [m^2].
  double c = 0;          ///< Σ rule penalties.
  double f_overlap = 0, f_cog = 0, f_contact = 0, f_type = 0;
  double f = 0;          ///< ω1·F_overlap + ω2·F_COG + ω3·F_contact + ω4·F_type.
};

/// Per packed item.
struct ItemMetrics {
  int item = -1;                    ///< Item index.
  bool on_floor = false;            ///< Bottom within tolerance of the floor.
  std::vector<int> supporters;      ///< Items whose top faces touch its bottom face.
  double support_ratio = 0;         ///< Supported fraction of its base (union of patches).
  double unsupported_area = 0;      ///< Base area minus union of contact patches [m^2].
  double paper_unsupported_area = 0;  ///< The paper's s_i (single best supporter) [m^2].
  bool stable = false;              ///< Its centre of mass is inside its support's convex hull.
};

struct Metrics {
  int items_total = 0;
  int items_packed = 0;
  PaperTerms paper;
  double overlap_volume = 0;          ///< Σ pairwise intersection volumes [m^3].
  double outside_volume = 0;          ///< Item volume outside the container [m^3].
  double unsupported_area = 0;        ///< Σ union-based unsupported base area [m^2].
  double paper_unsupported_area = 0;  ///< = paper.s_contact [m^2].
  std::vector<rules::Violation> violations;
  int rule_violations = 0;            ///< Distinct (rule, item) pairs.
  Vec3 cog = Vec3::Zero();            ///< Centre of gravity of packed items [m].
  double cog_height = 0;              ///< G.z [m].
  double cog_offset = 0;              ///< Horizontal distance of G from the floor centre [m].
  double min_support_ratio = 1;       ///< Over packed items (1 if none).
  int unstable_items = 0;             ///< Packed items whose COM is outside their support hull.
  double utilization = 0;             ///< Packed volume / container volume.
  double fill_height = 0;             ///< Highest top face [m].
  std::vector<ItemMetrics> per_item;  ///< Packed items, in item index order.

  /// Whether the plan is physically valid: no overlap, nothing outside, every item stable
  /// and supported at least `min_support` of its base, no hard rule broken.
  bool valid(const Order& order, double min_support = 0.0, double tol = 1e-9) const;
};

/// Evaluate `plan` for `order`.
Metrics evaluate(const Order& order, const Plan& plan, const MetricsOptions& options = {});

/// The paper's terms only (faster; used by optimisers). If `contact_and_type` is false,
/// F is the "compared method": ω1·F_overlap + ω2·F_COG.
PaperTerms paper_terms(const Order& order, const Plan& plan, const MetricsOptions& options = {},
                       bool contact_and_type = true);

}  // namespace robopack::arrange
