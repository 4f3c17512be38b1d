#pragma once
/// @file
/// An order: the container, the items and the rules. An immutable problem description.

#include "robopack/core/item.hpp"
#include "robopack/core/rule.hpp"

#include <optional>
#include <string>
#include <vector>

namespace robopack {

struct Order {
  std::string name;          ///< Free text.
  Container container;       ///< The box to pack.
  std::vector<Item> items;   ///< Every physical item (quantities expanded).
  std::vector<Rule> rules;   ///< The know-how; the paper's three if the order lists none.

  double items_volume() const;
  double items_mass() const;
  /// Items with at least one allowed orientation (the cup filter can leave an item none: no
  /// box holds it).
  int orientable_count() const;
  /// Index of the item with `id`, if any.
  std::optional<int> find_item(const std::string& id) const;
};

/// Whether `item` fits in `container` in at least one allowed orientation.
bool fits_somehow(const Item& item, const Container& container);

}  // namespace robopack
