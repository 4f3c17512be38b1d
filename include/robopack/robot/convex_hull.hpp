#pragma once
/// @file
/// Convex hulls of meshes (Debian's qhull, C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The
/// Quickhull algorithm for convex hulls", ACM TOMS 22(4), 1996) and a conservative growth of
/// a hull by a margin, for the collision world's mesh links.

#include "robopack/robot/mesh.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace robopack::robot {

/// A convex polytope: its vertices and outward-oriented triangles, and the facet planes
/// (n, d) with n · x + d <= 0 inside.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector4d> planes;
};

/// The convex hull of `points` (at least 4, not coplanar); throws robopack::Error otherwise.
ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points);

/// A hull that contains every point within `margin` of `hull` (the Minkowski sum with a ball):
/// the hull of the vertices each offset by the 12 vertices of an icosahedron whose inscribed
/// sphere has radius `margin`, so no point lies more than 1.26 margin outside `hull`.
/// margin 0: `hull` itself.
ConvexHull grow_hull(const ConvexHull& hull, double margin);

}  // namespace robopack::robot
