#pragma once
/// @file
/// Axis-aligned geometry in the container frame: origin at the inner floor's corner,
/// x along the container width W, y along its depth D, z up. All lengths in [m].

#include <Eigen/Core>

#include <span>

namespace robopack {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

/// An axis-aligned box given by its lower and upper corners [m].
struct Aabb {
  Vec3 min = Vec3::Zero();  ///< Lower corner [m].
  Vec3 max = Vec3::Zero();  ///< Upper corner [m].

  /// The box of size `size` centred at `centre`.
  static Aabb from_centre(const Vec3& centre, const Vec3& size) {
    return {centre - 0.5 * size, centre + 0.5 * size};
  }
  Vec3 size() const { return max - min; }
  Vec3 centre() const { return 0.5 * (min + max); }
  double volume() const;
  /// This box grown by `margin` [m] on every side.
  Aabb inflated(double margin) const;
};

/// An axis-aligned rectangle in the xy plane [m].
struct Rect {
  Vec2 min = Vec2::Zero();  ///< Lower corner [m].
  Vec2 max = Vec2::Zero();  ///< Upper corner [m].

  double area() const;
  bool empty() const { return !(max.x() > min.x() && max.y() > min.y()); }
};

/// Length of the intersection of the intervals [a_lo, a_hi] and [b_lo, b_hi] (0 if disjoint).
double interval_overlap(double a_lo, double a_hi, double b_lo, double b_hi);

/// The paper's overlap length (its Eq. 2) of two centred intervals: centres `ci`, `cj`,
/// lengths `li`, `lj`. Equal to interval_overlap() of the same intervals.
double paper_overlap_length(double ci, double li, double cj, double lj);

/// Volume of the intersection of two boxes [m^3].
double intersection_volume(const Aabb& a, const Aabb& b);

/// Intersection of two boxes' footprints (their projections on the xy plane).
Rect footprint_intersection(const Aabb& a, const Aabb& b);

/// The footprint of a box.
Rect footprint(const Aabb& a);

/// Area of the union of rectangles [m^2], exact (coordinate compression), O(n^3) for n rects.
double union_area(std::span<const Rect> rects);

/// Whether point `p` lies inside the convex hull of the rectangles' corners, allowing
/// `tolerance` [m] outside it. False if there are no rectangles.
bool inside_convex_hull(std::span<const Rect> rects, const Vec2& p, double tolerance = 1e-9);

/// Volume of `box` outside the container box [0, size] [m^3].
double volume_outside(const Aabb& box, const Vec3& container_size);

}  // namespace robopack
