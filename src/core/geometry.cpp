#include "robopack/core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace robopack {

double Aabb::volume() const {
  const Vec3 s = (max - min).cwiseMax(0.0);
  return s.prod();
}

Aabb Aabb::inflated(double margin) const {
  return {min.array() - margin, max.array() + margin};
}

double Rect::area() const { return empty() ? 0.0 : (max - min).prod(); }

double interval_overlap(double a_lo, double a_hi, double b_lo, double b_hi) {
  return std::max(0.0, std::min(a_hi, b_hi) - std::max(a_lo, b_lo));
}

double paper_overlap_length(double ci, double li, double cj, double lj) {
  const double d = std::abs(ci - cj);
  if (d >= 0.5 * (li + lj)) return 0.0;
  if (d < 0.5 * std::abs(li - lj)) return std::min(li, lj);
  return 0.5 * (li + lj) - d;
}

double intersection_volume(const Aabb& a, const Aabb& b) {
  double v = 1.0;
  for (int k = 0; k < 3; ++k) {
    v *= interval_overlap(a.min[k], a.max[k], b.min[k], b.max[k]);
    if (v == 0.0) return 0.0;
  }
  return v;
}

Rect footprint(const Aabb& a) { return {a.min.head<2>(), a.max.head<2>()}; }

Rect footprint_intersection(const Aabb& a, const Aabb& b) {
  Rect r{a.min.head<2>().cwiseMax(b.min.head<2>()), a.max.head<2>().cwiseMin(b.max.head<2>())};
  return r;
}

double union_area(std::span<const Rect> rects) {
  std::vector<double> xs;
  std::vector<const Rect*> live;
  for (const Rect& r : rects) {
    if (r.empty()) continue;
    live.push_back(&r);
    xs.push_back(r.min.x());
    xs.push_back(r.max.x());
  }
  if (live.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  double area = 0.0;
  std::vector<std::pair<double, double>> spans;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double x0 = xs[k], x1 = xs[k + 1];
    const double xm = 0.5 * (x0 + x1);
    spans.clear();
    for (const Rect* r : live)
      if (r->min.x() <= xm && xm <= r->max.x()) spans.emplace_back(r->min.y(), r->max.y());
    if (spans.empty()) continue;
    std::sort(spans.begin(), spans.end());
    double covered = 0.0, lo = spans[0].first, hi = spans[0].second;
    for (std::size_t s = 1; s < spans.size(); ++s) {
      if (spans[s].first > hi) {
        covered += hi - lo;
        lo = spans[s].first;
        hi = spans[s].second;
      } else {
        hi = std::max(hi, spans[s].second);
      }
    }
    covered += hi - lo;
    area += covered * (x1 - x0);
  }
  return area;
}

namespace {
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

bool inside_convex_hull(std::span<const Rect> rects, const Vec2& p, double tolerance) {
  std::vector<Vec2> pts;
  for (const Rect& r : rects) {
    if (r.max.x() < r.min.x() || r.max.y() < r.min.y()) continue;
    pts.emplace_back(r.min.x(), r.min.y());
    pts.emplace_back(r.max.x(), r.min.y());
    pts.emplace_back(r.max.x(), r.max.y());
    pts.emplace_back(r.min.x(), r.max.y());
  }
  if (pts.empty()) return false;
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  // Andrew's monotone chain.
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k > 1 ? k - 1 : k);
  if (hull.size() < 3) {
    // Degenerate hull (a point or a segment): inside only if within tolerance of it.
    Vec2 lo = hull[0], hi = hull[0];
    for (const Vec2& h : hull) { lo = lo.cwiseMin(h); hi = hi.cwiseMax(h); }
    return (p.array() >= lo.array() - tolerance).all() && (p.array() <= hi.array() + tolerance).all() &&
           ((hi - lo).norm() <= tolerance ||
            std::abs(cross(lo, hi, p)) / (hi - lo).norm() <= tolerance);
  }
  // Counter-clockwise hull: p is inside if it is left of (or within tolerance of) every edge.
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % hull.size()];
    const double len = (b - a).norm();
    if (len == 0.0) continue;
    if (cross(a, b, p) / len < -tolerance) return false;
  }
  return true;
}

double volume_outside(const Aabb& box, const Vec3& container_size) {
  const Aabb c{Vec3::Zero(), container_size};
  return box.volume() - intersection_volume(box, c);
}

}  // namespace robopack
