#pragma once
/// @file
/// The fixed description of the physics check: a MuJoCo model (MJCF text) of the open
/// container and the packed items, built from an order, a plan and the options. Kept apart
/// from the run (robopack/sim/verify.hpp), like MuJoCo's mjModel and mjData.
///
/// Frames: the model's world frame coincides with the container frame of the plan at the
/// start (origin at the inner floor's corner, z up). The container body moves on two slide
/// joints (`container_x`, `container_y`) driven by the transport profile.
///
/// Each packed item is a free body `item_<k>` (k = its position in the packing sequence)
/// with one box geom of its *oriented* size and identity orientation at its planned pose: a
/// uniform cuboid turned by one of the six axis permutations is the same physical body as a
/// cuboid of the permuted size, so the plan's orientation is the identity of the body.
/// Items start parked far below the container with collisions off, and are released one
/// by one (see verify()).

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/sim/options.hpp"

#include <array>
#include <string>
#include <vector>

namespace robopack::sim {

/// One item of the scene.
struct SceneItem {
  int order_index = 0;          ///< Index of the item in Order::items.
  std::string body;             ///< MJCF body name ("item_<k>").
  Vec3 planned_position = Vec3::Zero();  ///< Planned centre, container frame [m].
  Vec3 size = Vec3::Zero();     ///< Oriented size (along container x, y, z) [m].
  Vec3 park_position = Vec3::Zero();     ///< Where it waits before release, world frame [m].
  std::array<float, 4> rgba{};  ///< Colour (by handling type).
};

/// The model of the physics check: the MJCF text and what it contains.
struct Scene {
  std::string mjcf;              ///< The MuJoCo model, MJCF (XML) text.
  std::vector<SceneItem> items;  ///< The packed items, in packing sequence order.
  Vec3 container_size = Vec3::Zero();  ///< Inner size [m].
  double wall_thickness = 0.0;   ///< [m].
};

/// Colour of an item by its handling types (first that applies: breakable red,
/// deformable green, rigid blue, other yellow), RGBA in [0, 1].
std::array<float, 4> handling_colour(TypeSet types);

/// Build the scene for `plan` of `order`. Items are taken in plan.sequence order (packed
/// items missing from the sequence are appended in index order). Throws robopack::Error on
/// a plan that does not match the order or invalid options.
Scene build_scene(const Order& order, const Plan& plan, const VerifyOptions& options);

}  // namespace robopack::sim
