#include "robopack/robot/convex_hull.hpp"

#include "robopack/core/error.hpp"

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

#include <cmath>
#include <cstdio>

namespace robopack::robot {

ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) throw Error("convex hull: needs at least 4 points, got " + std::to_string(points.size()));
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  // qhull reports to a stream (library code prints nothing): the null device.
  std::FILE* quiet = std::fopen("/dev/null", "w");
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options, quiet, quiet);
  ConvexHull hull;
  if (code == 0) {
    std::vector<int> index(points.size(), -1);
    vertexT* vertex = nullptr;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      index[static_cast<std::size_t>(id)] = static_cast<int>(hull.vertices.size());
      hull.vertices.push_back(points[static_cast<std::size_t>(id)]);
    }
    facetT* facet = nullptr;
    FORALLfacets {
      const Eigen::Vector3d n(facet->normal[0], facet->normal[1], facet->normal[2]);
      hull.planes.emplace_back(n.x(), n.y(), n.z(), facet->offset);
      int v[3], k = 0;
      vertexT** vertexp = nullptr;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) v[k] = index[static_cast<std::size_t>(qh_pointid(qh, vertex->point))];
        ++k;
      }
      if (k != 3) continue;
      const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(v[0])];
      const Eigen::Vector3d& b = hull.vertices[static_cast<std::size_t>(v[1])];
      const Eigen::Vector3d& c = hull.vertices[static_cast<std::size_t>(v[2])];
      if ((b - a).cross(c - a).dot(n) < 0) std::swap(v[1], v[2]);
      hull.triangles.emplace_back(v[0], v[1], v[2]);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (quiet) std::fclose(quiet);
  if (code != 0 || hull.triangles.empty()) {
    throw Error("convex hull: qhull failed (the points are coplanar or degenerate), code " + std::to_string(code));
  }
  return hull;
}

ConvexHull grow_hull(const ConvexHull& hull, double margin) {
  if (!(margin > 0)) return hull;
  // A regular icosahedron (edge 2) has inradius φ² / √3.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double s = margin / (phi * phi / std::sqrt(3.0));
  std::vector<Eigen::Vector3d> ico;
  for (const double a : {-1.0, 1.0}) {
    for (const double b : {-phi, phi}) {
      ico.emplace_back(0, a, b);
      ico.emplace_back(a, b, 0);
      ico.emplace_back(b, 0, a);
    }
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(hull.vertices.size() * ico.size());
  for (const auto& v : hull.vertices)
    for (const auto& d : ico) points.push_back(v + s * d);
  return convex_hull(points);
}

}  // namespace robopack::robot
