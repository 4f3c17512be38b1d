#pragma once
/// @file
/// The placed items' footprints and tops, kept sorted by top (highest first), for the drop and
/// support queries of robopack's planner (src/arrange/planner.cpp, docs/planner.md "Speed").
///
/// An item dropped at a footprint rests on the highest top under it. With the tops sorted
/// highest first, that is the top of the *first* entry the footprint overlaps, so a drop scans
/// only the entries above its rest height instead of every placed item; and the items it rests
/// on (tops within a tolerance below the rest height, overlapping its footprint) follow that
/// entry contiguously. Insertion is O(n); queries give exactly the maximum and the set of a
/// scan over all entries (tests/arrange/test_drop_index.cpp checks both against such a scan).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace robopack::arrange {

class DropIndex {
 public:
  /// A footprint [x0, x1] x [y0, y1] [m] with its top `top` [m]; `ordinal` counts insertions
  /// (0 for the first), `id` is the caller's (e.g. the item index).
  struct Entry {
    double x0, y0, x1, y1, top;
    int ordinal;
    int id;
  };

  void clear() { entries_.clear(); }
  void reserve(std::size_t n) { entries_.reserve(n); }
  std::size_t size() const { return entries_.size(); }
  const Entry& operator[](std::size_t i) const { return entries_[i]; }

  /// Adds a footprint with its top; after every entry at least as high (equal tops stay in
  /// insertion order).
  void insert(double x0, double y0, double x1, double y1, double top, int id) {
    const Entry e{x0, y0, x1, y1, top, static_cast<int>(entries_.size()), id};
    const auto at = std::upper_bound(entries_.begin(), entries_.end(), top,
                                     [](double t, const Entry& a) { return t > a.top; });
    entries_.insert(at, e);
  }

  /// Index of the highest entry whose footprint overlaps [x0, x1] x [y0, y1] by more than `eps`
  /// in both x and y (the one a footprint dropped there rests on); size() if none.
  std::size_t first_overlap(double x0, double y0, double x1, double y1, double eps) const {
    const std::size_t n = entries_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Entry& a = entries_[i];
      if (std::min(a.x1, x1) - std::max(a.x0, x0) > eps && std::min(a.y1, y1) - std::max(a.y0, y0) > eps) return i;
    }
    return n;
  }

  /// The rest height of a footprint: the highest top it overlaps (as first_overlap), 0 if none.
  double rest_height(double x0, double y0, double x1, double y1, double eps) const {
    const std::size_t i = first_overlap(x0, y0, x1, y1, eps);
    return i < entries_.size() ? entries_[i].top : 0.0;
  }

  /// Calls f(entry) for the entries from index `from` on whose top is at least `z_lo` and whose
  /// footprint overlaps [x0, x1] x [y0, y1] by more than `eps` in x and y, highest first. With
  /// `from` = first_overlap() of a footprint containing this one (or 0), these are all entries
  /// with top in [z_lo, rest height] under it: nothing higher overlaps it.
  template <class F>
  void for_each_from(std::size_t from, double z_lo, double x0, double y0, double x1, double y1, double eps,
                     F&& f) const {
    for (std::size_t i = from; i < entries_.size() && entries_[i].top >= z_lo; ++i) {
      const Entry& a = entries_[i];
      if (std::min(a.x1, x1) - std::max(a.x0, x0) > eps && std::min(a.y1, y1) - std::max(a.y0, y0) > eps) f(a);
    }
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace robopack::arrange
