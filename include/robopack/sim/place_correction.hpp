#pragma once
/// @file
/// Placing at a target corrected by the measured item size (docs/execute.md, "Size
/// measurement and the place correction"). The camera at the pick station also measures each
/// item's size (a depth camera does; with its own error). The cell then knows, for every item
/// it has put into the box, where it put it and how large it is, and for the item in the cup
/// how large it is and where it sits in the cup. An item larger than planned would land on a
/// neighbour or a wall whose gap (the planner's clearance) its growth used up; the target is
/// moved horizontally so that the item keeps the planned gap to both sides where the room
/// allows, and is centred in the room where it does not (so that the shortfall is shared by
/// both sides instead of falling on one). Pure geometry, container frame, axis-aligned boxes
/// (the plan's items are: robopack/sim/scene.hpp).

#include <Eigen/Core>

#include <vector>

namespace robopack::sim {

/// An item as the cell knows it: its planned box (centre and full sizes, container frame)
/// and where it believes the real item is (centre) and how large it measured it (full sizes).
struct BelievedBox {
  Eigen::Vector3d planned_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d planned_size = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// How the target is corrected.
struct PlaceShiftOptions {
  /// The gap kept to each side [m], >= 0: min(this, the plan's gap on that side). Half the
  /// planner's 1 mm: keeping the whole planned gap moves an item that grew away from one side
  /// into the next one's room, and the shortage piles up at the end of a row.
  double margin = 0.0005;
  /// Bound of the shift along each horizontal axis [m], >= 0.
  double max_shift = 0.003;
  /// Boxes whose height ranges overlap by less than this are not beside each other (a
  /// support below grown by the size noise) [m], >= 0.
  double z_overlap = 0.003;
};

/// The horizontal shift (x, y) [m] of `item`'s target so that its believed box keeps the gaps
/// to the container's walls (inner size `container`, floor corner at the origin) and to the
/// `placed` boxes beside it (by the plan: height ranges overlapping by `z_overlap`, footprints
/// overlapping along the other horizontal axis, apart along this one). Along each axis: the
/// smallest move that keeps min(margin, planned gap) on both sides; if the room is too small
/// for that, the middle of the room; bounded by max_shift. Zero when every box is as planned.
Eigen::Vector2d place_shift(const BelievedBox& item, const std::vector<BelievedBox>& placed,
                            const Eigen::Vector3d& container, const PlaceShiftOptions& options);

/// Where a grasped item sits in the cup when its size differs from the plan's, grasped at its
/// measured face. `cup_axis` is the cup's axis (pointing into the item) in the item's frame at
/// the pick station (the item stands on its bottom face there, z up), `half` and
/// `measured_half` the planned and measured half sizes. The face the cup holds is the one
/// whose outward normal is most opposed to the axis.
struct GraspOnMeasuredFace {
  /// Move of the cup from its planned grasp point (item frame, from the nominal centre) so that
  /// it meets the measured face at the same place on it: the item stands on the pick station,
  /// so its centre is higher by the growth of its half height, and the face is further from
  /// the centre by the growth of the half size along its normal [m] (a top grasp: twice the
  /// growth of the half height, up).
  Eigen::Vector3d grasp_shift = Eigen::Vector3d::Zero();
  /// The item's centre relative to the cup against the plan's (item frame) [m]: away from the
  /// cup along the held face's normal by the growth of that half size.
  Eigen::Vector3d centre_offset = Eigen::Vector3d::Zero();
};
GraspOnMeasuredFace grasp_on_measured_face(const Eigen::Vector3d& cup_axis, const Eigen::Vector3d& half,
                                           const Eigen::Vector3d& measured_half);

}  // namespace robopack::sim
