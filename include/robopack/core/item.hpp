#pragma once
/// @file
/// Items to pack, their handling types, and the container.

#include "robopack/core/geometry.hpp"
#include "robopack/core/orientation.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace robopack {

/// A handling type. An item may have several of rigid, deformable and breakable; an item
/// with none of them is of type `other` (and only then).
enum class HandlingType : std::uint8_t { Rigid = 0, Deformable = 1, Breakable = 2, Other = 3 };

std::string_view to_string(HandlingType t);
std::optional<HandlingType> parse_handling_type(std::string_view name);

/// A set of handling types, one bit per type.
struct TypeSet {
  std::uint8_t bits = 0;

  static TypeSet of(HandlingType t) { return {static_cast<std::uint8_t>(1U << static_cast<int>(t))}; }
  /// Every type, including `other`: the selector "any".
  static TypeSet any() { return {0x0F}; }
  bool contains(HandlingType t) const { return (bits >> static_cast<int>(t)) & 1U; }
  void insert(HandlingType t) { bits = static_cast<std::uint8_t>(bits | (1U << static_cast<int>(t))); }
  bool intersects(TypeSet o) const { return (bits & o.bits) != 0; }
  bool empty() const { return bits == 0; }
  bool operator==(const TypeSet&) const = default;
};

/// The type set of an item given its listed types: `other` exactly when none of rigid,
/// deformable, breakable is listed.
TypeSet normalized_types(TypeSet listed);

/// One physical item of an order (an order's `quantity` is expanded into several items).
struct Item {
  std::string id;                         ///< Unique within the order.
  std::string name;                       ///< Human-readable name.
  Vec3 size = Vec3::Zero();               ///< Own dimensions (W, D, H) [m], each > 0.
  double mass = 0.0;                      ///< [kg], > 0.
  TypeSet types = TypeSet::of(HandlingType::Other);  ///< Normalised handling types.
  OrientationSet orientations = OrientationSet::all();  ///< Allowed orientations.
  bool graspable_from_top = true;         ///< Whether suction from above can hold it.

  double volume() const { return size.prod(); }
};

/// The shipping box: open at the top.
struct Container {
  Vec3 size = Vec3::Zero();     ///< Inner size (W, D, H) [m].
  double wall_thickness = 0.005;  ///< [m], for simulation and motion; not part of the inner size.
  double max_payload = 0.0;     ///< [kg]; 0 means no limit.

  double volume() const { return size.prod(); }
  /// The centre of the inner floor, the paper's C.
  Vec3 floor_centre() const { return {0.5 * size.x(), 0.5 * size.y(), 0.0}; }
};

}  // namespace robopack
