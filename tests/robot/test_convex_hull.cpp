// The convex hulls of the collision world's mesh links (issue 27): they contain every vertex
// of their mesh, and the grown hull every point within the margin.
#include "robopack/core/error.hpp"
#include "robopack/robot/convex_hull.hpp"
#include "robopack/robot/model.hpp"

#include <gtest/gtest.h>

namespace robopack::robot {
namespace {

// Largest signed distance of p outside the hull's facet planes (<= 0: inside).
double outside(const ConvexHull& h, const Eigen::Vector3d& p) {
  double worst = -1e300;
  for (const auto& pl : h.planes) worst = std::max(worst, pl.head<3>().dot(p) + pl.w());
  return worst;
}

TEST(ConvexHull, EveryUr10MeshVertexIsInsideItsHullAndTheGrownHullKeepsTheMargin) {
  UrdfOptions o;
  o.base_link = "base_link";
  o.tip_link = "tool0";
  o.packages["example-robot-data/robots/ur_description"] = ROBOPACK_SOURCE_DIR "/data/robots/ur10";
  const Model m = load_urdf(ROBOPACK_SOURCE_DIR "/data/robots/ur10/urdf/ur10_robot.urdf", o);
  int meshes = 0;
  const double margin = 0.01;
  for (const Link& l : m.links) {
    for (const Shape& s : l.shapes) {
      if (s.kind != Shape::Kind::Mesh) continue;
      ++meshes;
      const ConvexHull h = convex_hull(s.mesh->vertices);
      EXPECT_LE(h.vertices.size(), s.mesh->vertices.size());
      EXPECT_EQ(h.planes.size(), h.triangles.size());
      const ConvexHull g = grow_hull(h, margin);
      for (const auto& v : s.mesh->vertices) {
        EXPECT_LE(outside(h, v), 1e-9) << l.name;
        // Every point within the margin of a vertex is inside the grown hull.
        EXPECT_LE(outside(g, v), -margin + 1e-9) << l.name;
      }
      // ... and the growth is bounded: no grown vertex is more than 1.26 margin out of the hull.
      for (const auto& v : g.vertices) EXPECT_LE(outside(h, v), 1.26 * margin) << l.name;
      // Triangles are oriented outward.
      for (std::size_t t = 0; t < h.triangles.size(); ++t) {
        const auto& tri = h.triangles[t];
        const Eigen::Vector3d n = (h.vertices[static_cast<std::size_t>(tri.y())] - h.vertices[static_cast<std::size_t>(tri.x())])
                                      .cross(h.vertices[static_cast<std::size_t>(tri.z())] - h.vertices[static_cast<std::size_t>(tri.x())]);
        EXPECT_GE(n.dot(h.planes[t].head<3>()), 0.0);
      }
    }
  }
  EXPECT_EQ(meshes, 7);
}

TEST(ConvexHull, DegenerateInputIsAnError) {
  EXPECT_THROW(convex_hull({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}), Error);
  EXPECT_THROW(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), Error);  // coplanar
}

}  // namespace
}  // namespace robopack::robot
