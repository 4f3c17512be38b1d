#pragma once
/// @file
/// The 6 axis-aligned orientations of a cuboid item.
///
/// An orientation is named by the item's own dimensions (W, D, H: its size as listed in
/// the order) that end up along the container's x, y and z axes, in that order:
///
/// | index | name | along x, y, z | vertical dimension |
/// |---|---|---|---|
/// | 0 | `WDH` | W, D, H (as listed) | H |
/// | 1 | `DWH` | D, W, H (turned 90° about z) | H |
/// | 2 | `WHD` | W, H, D | D |
/// | 3 | `HWD` | H, W, D | D |
/// | 4 | `DHW` | D, H, W | W |
/// | 5 | `HDW` | H, D, W | W |

#include "robopack/core/geometry.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace robopack {

enum class Orientation : std::uint8_t { WDH = 0, DWH = 1, WHD = 2, HWD = 3, DHW = 4, HDW = 5 };

inline constexpr int kOrientationCount = 6;

/// All six orientations, in index order.
inline constexpr std::array<Orientation, 6> kAllOrientations = {
    Orientation::WDH, Orientation::DWH, Orientation::WHD,
    Orientation::HWD, Orientation::DHW, Orientation::HDW};

/// For each orientation, which of the item's own dimensions (0 = W, 1 = D, 2 = H) lies
/// along the container's x, y and z.
inline constexpr std::array<std::array<int, 3>, 6> kOrientationAxes = {{
    {0, 1, 2}, {1, 0, 2}, {0, 2, 1}, {2, 0, 1}, {1, 2, 0}, {2, 1, 0}}};

/// The item's size `size` = (W, D, H) as placed in orientation `o`, in container axes.
inline Vec3 oriented_size(const Vec3& size, Orientation o) {
  const auto& a = kOrientationAxes[static_cast<int>(o)];
  return {size[a[0]], size[a[1]], size[a[2]]};
}

/// Which of the item's own dimensions (0 = W, 1 = D, 2 = H) stands vertical in `o`.
inline int vertical_dimension(Orientation o) { return kOrientationAxes[static_cast<int>(o)][2]; }

/// The name of `o` ("WDH", ...).
std::string_view to_string(Orientation o);

/// The orientation named `name`, or nothing if it names none.
std::optional<Orientation> parse_orientation(std::string_view name);

/// A set of allowed orientations, one bit per orientation index.
struct OrientationSet {
  std::uint8_t bits = 0x3F;  ///< Bit i set: orientation i allowed. Default: all six.

  static OrientationSet all() { return {0x3F}; }
  static OrientationSet none() { return {0}; }
  /// The two orientations that keep the item's dimension `dim` (0 = W, 1 = D, 2 = H) vertical.
  static OrientationSet keeping_vertical(int dim);
  bool contains(Orientation o) const { return (bits >> static_cast<int>(o)) & 1U; }
  void insert(Orientation o) { bits = static_cast<std::uint8_t>(bits | (1U << static_cast<int>(o))); }
  bool empty() const { return bits == 0; }
  int size() const;
  bool operator==(const OrientationSet&) const = default;
};

}  // namespace robopack
