#include "robopack/core/rule.hpp"

#include <array>

namespace robopack {

namespace {
constexpr std::array<std::string_view, 5> kRelationNames = {"on_top_of", "under", "above", "below",
                                                            "around"};
}

std::string_view to_string(Relation r) { return kRelationNames[static_cast<int>(r)]; }

std::optional<Relation> parse_relation(std::string_view name) {
  for (int i = 0; i < static_cast<int>(kRelationNames.size()); ++i)
    if (kRelationNames[i] == name) return static_cast<Relation>(i);
  return std::nullopt;
}

std::vector<Rule> paper_rules() {
  return {
      Rule{"nothing-under-rigid", "Nothing under a rigid item", TypeSet::of(HandlingType::Rigid),
           Relation::Below, TypeSet::any(), 3.0, false, 0.01},
      Rule{"nothing-on-deformable", "Nothing on top of a deformable item",
           TypeSet::of(HandlingType::Deformable), Relation::Above, TypeSet::any(), 1.0, false, 0.01},
      Rule{"no-rigid-around-breakable", "No rigid item around a breakable item",
           TypeSet::of(HandlingType::Breakable), Relation::Around, TypeSet::of(HandlingType::Rigid),
           3.0, false, 0.01},
  };
}

}  // namespace robopack
