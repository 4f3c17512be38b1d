#pragma once
/// @file
/// The model of packing know-how: if-then rules, as data. The engine that evaluates them
/// lives in `robopack/rules/`.
///
/// A rule reads "no item of type *object* may be in *relation* to an item of type
/// *subject*". For example the paper's rule 1, "nothing under a rigid item", is
/// subject = {rigid}, relation = below, object = any.

#include "robopack/core/item.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robopack {

/// Where the other (object) item lies relative to the subject item.
enum class Relation : std::uint8_t {
  OnTopOf,   ///< Rests directly on the subject: bottom face within the contact tolerance of
             ///< the subject's top face, footprints overlapping.
  Under,     ///< Directly supports the subject (the subject rests on it).
  Above,     ///< Higher than the subject with overlapping footprints, directly or through a stack.
  Below,     ///< Lower than the subject with overlapping footprints, directly or through a stack.
  Around,    ///< The two boxes, each grown by the rule's margin, intersect.
};

std::string_view to_string(Relation r);
std::optional<Relation> parse_relation(std::string_view name);

/// One rule of packing know-how.
struct Rule {
  std::string id;           ///< Unique name, used in violation reports.
  std::string description;  ///< Free text.
  TypeSet subject;          ///< The item the rule protects (matches if it has any of these types).
  Relation relation = Relation::Above;  ///< Where the forbidden other item lies.
  TypeSet object;           ///< The forbidden other item (matches if it has any of these types).
  double penalty = 1.0;     ///< The paper's a_k, counted once per violating subject item.
  bool hard = false;        ///< Hard: robopack's planner never violates it. Soft: minimised.
  double margin = 0.01;     ///< For `around`: growth of each box [m].
};

/// The paper's three rules: nothing below a rigid item (a = 3), nothing above a deformable
/// item (a = 1), no rigid item around a breakable item (a = 3, margin 10 mm). All soft.
std::vector<Rule> paper_rules();

}  // namespace robopack
