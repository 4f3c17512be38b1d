#pragma once
/// @file
/// The rule engine: which items of a plan break which rules of the order.
///
/// Relation semantics (see `robopack/core/rule.hpp`), for subject box S and other box O:
/// - on_top_of: O's bottom is within `contact_tolerance` of S's top and their footprints
///   overlap with positive area;
/// - under: the same with the roles swapped (S rests on O);
/// - above: footprints overlap with positive area and O's bottom >= S's top - tolerance;
///   or O is above some item that is above S (transitive closure: "through a stack");
/// - below: S is above O;
/// - around: S and O, each grown by the rule's margin, intersect with positive volume
///   (so two items are "around" each other when the gap between them is below twice the
///   margin).
///
/// "Positive" area or volume means every overlap length exceeds RuleOptions::min_overlap,
/// so that side-by-side items touching along a face (up to floating-point noise) do not
/// count as stacked. Only packed items take part; a rule never relates an item to itself.
/// Items match a selector when their (normalised) type set intersects it: Snack B
/// (breakable + deformable) matches both "breakable" and "deformable" rules.
/// The paper's rules (Sec. 3.4) and the [choice]s made here are in
/// shared/reference/method.md.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <vector>

namespace robopack::rules {

/// Options of the rule engine.
struct RuleOptions {
  double contact_tolerance = 0.001;  ///< Gap still counted as touching [m].
  double min_overlap = 1e-6;         ///< Overlap lengths up to this count as mere touching [m].
};

/// One broken rule: item `other` stands in the rule's relation to subject item `item`.
struct Violation {
  int rule = -1;   ///< Index into Order::rules.
  int item = -1;   ///< Subject item index (the one the rule protects).
  int other = -1;  ///< The offending item index.

  bool operator==(const Violation&) const = default;
};

/// Whether box `other` stands in relation `relation` to box `subject`, directly (no
/// transitive closure for above/below). `margin` is used by `around` only.
bool relation_holds_directly(Relation relation, const Aabb& subject, const Aabb& other,
                             double margin, const RuleOptions& options = {});

/// Every (rule, subject, other) triple broken by the packed items of `plan`, sorted by
/// rule, then item, then other. Unpacked items take part in nothing. Throws
/// robopack::Error if the plan does not have one placement per order item.
/// O(R·n²) plus, when a rule uses above/below, a reachability search per subject.
std::vector<Violation> find_violations(const Order& order, const Plan& plan,
                                       const RuleOptions& options = {});

/// The paper's C: sum over rules k and items i of a_k if item i breaks rule k (once per
/// (rule, item) pair, however many others offend). `violations` need not be sorted; a rule
/// index outside Order::rules throws robopack::Error.
double penalty_sum(const Order& order, const std::vector<Violation>& violations);

/// Number of distinct (rule, item) pairs in `violations`.
int violated_pairs(const std::vector<Violation>& violations);

}  // namespace robopack::rules
