#include "robopack/core/orientation.hpp"

#include <bit>

namespace robopack {

namespace {
constexpr std::array<std::string_view, 6> kNames = {"WDH", "DWH", "WHD", "HWD", "DHW", "HDW"};
}

std::string_view to_string(Orientation o) { return kNames[static_cast<int>(o)]; }

std::optional<Orientation> parse_orientation(std::string_view name) {
  for (int i = 0; i < kOrientationCount; ++i)
    if (kNames[i] == name) return static_cast<Orientation>(i);
  return std::nullopt;
}

OrientationSet OrientationSet::keeping_vertical(int dim) {
  OrientationSet s = none();
  for (Orientation o : kAllOrientations)
    if (vertical_dimension(o) == dim) s.insert(o);
  return s;
}

int OrientationSet::size() const { return std::popcount(bits); }

}  // namespace robopack
