#include "robopack/arrange/grasp_access.hpp"

#include "robopack/core/error.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>

namespace robopack::arrange {
namespace {

// Overlap with positive volume (touching boxes do not overlap).
bool overlaps(const Aabb& a, const Aabb& b, double eps = 1e-9) {
  for (int k = 0; k < 3; ++k)
    if (a.min(k) >= b.max(k) - eps || b.min(k) >= a.max(k) - eps) return false;
  return true;
}

bool empty(const Aabb& a) { return !(a.max.z() > a.min.z()); }

}  // namespace

void GraspAccessOptions::validate() const {
  const auto nonneg = [](double v, const char* field) {
    if (!(v >= 0 && v < 1)) throw Error(std::string("grasp access: ") + field + ": must be in [0, 1) m, got " + std::to_string(v));
  };
  nonneg(depth, "depth");
  nonneg(half_width, "half_width");
  nonneg(below, "below");
  nonneg(head_above, "head_above");
  nonneg(head_depth, "head_depth");
  nonneg(head_camera_side, "head_camera_side");
  nonneg(head_other_side, "head_other_side");
  nonneg(cup_radius, "cup_radius");
  nonneg(cup_margin, "cup_margin");
}

std::array<Aabb, 2> access_column(const Aabb& box, int face, double height, const GraspAccessOptions& o) {
  if (face < 0 || face > 3) throw Error("access_column: face must be 0..3, got " + std::to_string(face));
  const int a = face / 2;                      // the normal's axis: 0 x, 1 y
  const int l = 1 - a;                         // along the face
  const double sign = face % 2 == 0 ? 1 : -1;  // outward
  const Vec3 c = box.centre();
  // The camera's side along the face: −n × z; for n = ±x that is ±y, for n = ±y it is ∓x.
  const double camera = a == 0 ? sign : -sign;
  const auto column = [&](double depth, double lo_side, double hi_side, double z0) {
    Aabb b;
    const double f = sign > 0 ? box.max(a) : box.min(a);
    b.min(a) = sign > 0 ? f : f - depth;
    b.max(a) = sign > 0 ? f + depth : f;
    b.min(l) = c(l) - lo_side;
    b.max(l) = c(l) + hi_side;
    b.min.z() = z0;
    b.max.z() = std::max(z0, height);
    return b;
  };
  const double cam_hi = camera > 0 ? o.head_camera_side : o.head_other_side;
  const double cam_lo = camera > 0 ? o.head_other_side : o.head_camera_side;
  return {column(o.depth, o.half_width, o.half_width, c.z() - o.below),
          column(o.head_depth, cam_lo, cam_hi, c.z() + o.head_above)};
}

bool side_access_free(const Aabb& box, int face, const Vec3& container, const std::vector<Aabb>& placed,
                      const GraspAccessOptions& o) {
  const Vec3 half = 0.5 * box.size();
  if (half(face < 2 ? 1 : 0) < o.cup_radius - 1e-9 || half.z() < o.cup_radius + o.cup_margin - 1e-9) return false;
  for (const Aabb& col : access_column(box, face, container.z(), o)) {
    if (empty(col)) continue;
    for (int k = 0; k < 2; ++k)
      if (col.min(k) < -1e-9 || col.max(k) > container(k) + 1e-9) return false;  // through a wall
    for (const Aabb& p : placed)
      if (overlaps(col, p)) return false;
  }
  return true;
}

std::vector<int> free_side_faces(const Aabb& box, const Vec3& container, const std::vector<Aabb>& placed,
                                 const GraspAccessOptions& o) {
  std::vector<int> out;
  for (int f = 0; f < 4; ++f)
    if (side_access_free(box, f, container, placed, o)) out.push_back(f);
  return out;
}

PlannerOptions with_side_grasp_access(const PlannerOptions& options, const Order& order) {
  PlannerOptions o = options;
  o.side_grasp_access = false;
  add_side_grasp_access(o, order, {}, options.cups);
  return o;
}

GraspAccessOptions access_for_cup(double diameter, GraspAccessOptions options) {
  if (!(diameter > 0)) throw Error("access_for_cup: the cup's diameter must be > 0, got " + std::to_string(diameter));
  options.cup_radius = diameter / 2;
  options.half_width = std::max(diameter / 2, 0.010) + 0.010;
  options.below = options.half_width;
  return options;
}

void add_side_grasp_access(PlannerOptions& options, const Order& order, const GraspAccessOptions& access,
                           const std::vector<CupOptions>& cups) {
  access.validate();
  auto side = std::make_shared<std::vector<char>>();
  for (const Item& it : order.items) side->push_back(it.graspable_from_top ? 0 : 1);
  const Vec3 container = order.container.size;
  const auto needs = [side](int item) {
    return item >= 0 && item < static_cast<int>(side->size()) && (*side)[static_cast<std::size_t>(item)];
  };
  // The column of item `item` placed as `box`: for the cup it gets, with the cell's cups (found
  // once per side-grasp item and allowed orientation: its oriented size and its column).
  using Sized = std::pair<Vec3, GraspAccessOptions>;
  auto columns = std::make_shared<std::vector<std::vector<Sized>>>(order.items.size());
  for (std::size_t i = 0; i < order.items.size() && !cups.empty(); ++i) {
    const Item& it = order.items[i];
    if (it.graspable_from_top) continue;
    for (Orientation o : kAllOrientations) {
      if (!it.orientations.contains(o)) continue;
      const double d = cup_for(it, o, cups);
      (*columns)[i].emplace_back(oriented_size(it.size, o), d > 0 ? access_for_cup(d, access) : access);
    }
  }
  const auto column = [columns, access](int item, const Aabb& box) {
    for (const auto& [size, a] : (*columns)[static_cast<std::size_t>(item)])
      if ((size - box.size()).cwiseAbs().maxCoeff() < 1e-9) return a;
    return access;
  };
  PlacementFilter walls = [needs, container, column](int item, const Aabb& box) {
    if (!needs(item)) return true;
    const GraspAccessOptions a = column(item, box);
    for (int f = 0; f < 4; ++f)
      if (side_access_free(box, f, container, {}, a)) return true;
    return false;
  };
  PlacedFilter among = [needs, container, column](int item, const Aabb& box, const std::vector<int>& placed,
                                                   const std::vector<Aabb>& boxes) {
    if (!needs(item)) return true;
    std::vector<Aabb> others;
    others.reserve(placed.size() + 1);
    for (const int j : placed) others.push_back(boxes[static_cast<std::size_t>(j)]);
    if (free_side_faces(box, container, others, column(item, box)).empty()) return false;
    // The robot's packing sequence may place this item before another side-grasp item placed
    // before it here (both are sequenced early): it must not close that one's last free column.
    for (std::size_t a = 0; a < placed.size(); ++a) {
      const int j = placed[a];
      if (!needs(j)) continue;
      const GraspAccessOptions aj = column(j, others[a]);
      std::vector<Aabb> around;
      around.reserve(placed.size());
      for (std::size_t c = 0; c < placed.size(); ++c)
        if (c != a) around.push_back(others[c]);
      if (free_side_faces(others[a], container, around, aj).empty()) continue;  // already closed
      around.push_back(box);
      if (free_side_faces(others[a], container, around, aj).empty()) return false;
    }
    return true;
  };
  if (options.accept) {
    walls = [first = std::move(options.accept), second = std::move(walls)](int item, const Aabb& box) {
      return first(item, box) && second(item, box);
    };
  }
  if (options.accept_placed) {
    among = [first = std::move(options.accept_placed), second = std::move(among)](
                int item, const Aabb& box, const std::vector<int>& placed, const std::vector<Aabb>& boxes) {
      return first(item, box, placed, boxes) && second(item, box, placed, boxes);
    };
  }
  options.accept = std::move(walls);
  options.accept_placed = std::move(among);
}

}  // namespace robopack::arrange
