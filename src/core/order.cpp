#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <algorithm>

namespace robopack {

double Order::items_volume() const {
  double v = 0.0;
  for (const Item& it : items) v += it.volume();
  return v;
}

double Order::items_mass() const {
  double m = 0.0;
  for (const Item& it : items) m += it.mass;
  return m;
}

int Order::orientable_count() const {
  return static_cast<int>(std::count_if(items.begin(), items.end(),
                                        [](const Item& it) { return !(it.orientations == OrientationSet::none()); }));
}

std::optional<int> Order::find_item(const std::string& id) const {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].id == id) return static_cast<int>(i);
  return std::nullopt;
}

bool fits_somehow(const Item& item, const Container& container) {
  for (Orientation o : kAllOrientations) {
    if (!item.orientations.contains(o)) continue;
    if ((oriented_size(item.size, o).array() <= container.size.array() + 1e-12).all()) return true;
  }
  return false;
}

Vec3 Plan::placed_size(const Order& order, int i) const {
  return oriented_size(order.items[i].size, placements[i].orientation);
}

Aabb Plan::box(const Order& order, int i) const {
  return Aabb::from_centre(placements[i].position, placed_size(order, i));
}

int Plan::packed_count() const {
  int n = 0;
  for (const Placement& p : placements) n += p.packed ? 1 : 0;
  return n;
}

}  // namespace robopack
