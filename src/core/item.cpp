#include "robopack/core/item.hpp"

#include <array>

namespace robopack {

namespace {
constexpr std::array<std::string_view, 4> kTypeNames = {"rigid", "deformable", "breakable", "other"};
}

std::string_view to_string(HandlingType t) { return kTypeNames[static_cast<int>(t)]; }

std::optional<HandlingType> parse_handling_type(std::string_view name) {
  for (int i = 0; i < 4; ++i)
    if (kTypeNames[i] == name) return static_cast<HandlingType>(i);
  return std::nullopt;
}

TypeSet normalized_types(TypeSet listed) {
  TypeSet t{static_cast<std::uint8_t>(listed.bits & 0x07)};
  if (t.empty()) t.insert(HandlingType::Other);
  return t;
}

}  // namespace robopack
