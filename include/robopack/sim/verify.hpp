#pragma once
/// @file
/// The physics check of a packing plan in MuJoCo (issue 4), in the spirit of the paper's
/// check in Gazebo before the real robot (Tanaka et al., method.md): place the items one at
/// a time in the packing order at their planned pose plus a small release gap, release
/// them and let them settle; then move the container with horizontal accelerations along x
/// and y and back to rest; then compare every item's pose with the plan.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"
#include "robopack/sim/options.hpp"
#include "robopack/sim/scene.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace robopack::sim {

/// The outcome for one packed item. Errors are measured in the (moving) container frame.
struct ItemCheck {
  int order_index = 0;                 ///< Index in Order::items.
  std::string id;                      ///< The item's id.
  Vec3 planned_position = Vec3::Zero();  ///< Planned centre [m].
  Vec3 final_position = Vec3::Zero();    ///< Centre at the end [m].
  double settled_position_error = 0.0;   ///< |position - plan| after placing, before transport [m].
  double settled_orientation_error = 0.0;  ///< Rotation angle from plan after placing [rad].
  double position_error = 0.0;         ///< |final position - plan| [m].
  double orientation_error = 0.0;      ///< Rotation angle from the planned orientation at the end [rad].
  double tilt = 0.0;                   ///< Angle between the item's planned-vertical axis and z at the end [rad].
  double final_speed = 0.0;            ///< Linear speed at the end [m/s].
  double final_angular_speed = 0.0;    ///< Angular speed at the end [rad/s].
  bool at_rest = false;                ///< Came to rest (both speeds below the rest thresholds).
  bool toppled = false;                ///< Tilt above VerifyOptions::topple_tilt.
  bool settled_within_tolerance = false;  ///< Within position and orientation tolerance before transport.
  bool within_tolerance = false;       ///< Within position and orientation tolerance at the end.
};

/// The outcome of the physics check.
struct VerifyResult {
  std::vector<ItemCheck> items;        ///< One per packed item, in packing order.
  int items_checked = 0;               ///< Packed items simulated.
  int items_within_tolerance = 0;      ///< Items within tolerance at the end.
  int items_settled_within_tolerance = 0;  ///< Items within tolerance before transport.
  int toppled_items = 0;               ///< Items whose tilt exceeds the threshold.
  int items_not_at_rest = 0;           ///< Items still moving at the end.
  double max_displacement = 0.0;       ///< Largest position error [m].
  double max_tilt = 0.0;               ///< Largest tilt [rad].
  bool stable = false;                 ///< No item toppled, all at rest, none moved more than stable_displacement.
  bool simulation_ok = true;           ///< False if MuJoCo reported numerical instability.
  std::string message;                 ///< Short human-readable verdict.
  double simulated_time = 0.0;         ///< Simulated time [s].
  std::int64_t steps = 0;              ///< Simulation steps.
  int phantom_contacts = 0;            ///< Contacts taken out as MuJoCo 2.2.2's box-box phantoms (sim/mujoco_support.hpp;
                                       ///< google-deepmind/mujoco#3476), summed over the steps.
  double wall_time = 0.0;              ///< Wall time of the check, rendering included [s].
};

/// Set `result`'s per-item totals (items_within_tolerance, items_settled_within_tolerance,
/// toppled_items, items_not_at_rest, max_displacement, max_tilt) from `result.items`. Pure.
void count_item_totals(VerifyResult& result);

/// A rendered picture: RGB, 8 bits a channel, rows top to bottom.
struct Image {
  std::string name;                    ///< File stem, e.g. "final-iso", "step-03".
  int width = 0;                       ///< [px]
  int height = 0;                      ///< [px]
  std::vector<std::uint8_t> rgb;       ///< width * height * 3 bytes.
};

/// Progress report: `stage` is "place", "transport" or "render"; `done` of `total`.
using ProgressFn = std::function<void(std::string_view stage, int done, int total)>;

/// Run the physics check of `plan` for `order`. With options.render enabled, the rendered
/// pictures are appended to `images` (which must then not be null). Throws robopack::Error
/// on invalid options, a plan that does not match the order, MuJoCo errors (model
/// compilation, rendering without a GL context); an unstable packing is a result, not an
/// error.
VerifyResult verify(const Order& order, const Plan& plan, const VerifyOptions& options,
                    std::vector<Image>* images = nullptr, const ProgressFn& progress = {});

/// Write `image` as a PNG file. Throws robopack::Error naming the path on failure.
void write_png(const std::string& path, const Image& image);

}  // namespace robopack::sim
