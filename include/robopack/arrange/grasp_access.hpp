#pragma once
/// @file
/// Side-grasp access. An item that may not be grasped from above (Item::graspable_from_top
/// false) is held by the suction cup at the centre of one of its vertical faces, the cup
/// pitched sideways at the lower end of the tool's vertical tube (data/robots/suction_tool.urdf,
/// docs/motion.md "Side grasps"). The robot lowers it into the box with the tube in the column
/// beside that face, releases it and backs off, so at the item's turn that column must be free:
/// inside the container's walls and clear of the items already placed. The column runs from
/// just below the face centre up through the container's top; near the top of the tube the
/// tool's housing and camera need a wider head room (they are 0.28 m above the cup). The
/// default sizes are those of the default tool with 5 mm clearance; the motion planner's
/// collision check stays the judge, this is the arrangement's cheap test.

#include "robopack/arrange/planner.hpp"
#include "robopack/core/geometry.hpp"
#include "robopack/core/order.hpp"

#include <array>
#include <vector>

namespace robopack::arrange {

/// Sizes of the column beside a grasped face [m].
struct GraspAccessOptions {
  double depth = 0.055;         ///< Out from the face: cup lip to tube axis 0.03 + tube radius 0.01 + tool margin 0.005 + 0.01.
  double half_width = 0.03;     ///< Along the face, either side of its centre: the cup's radius 0.020 + 0.01.
  double below = 0.03;          ///< Below the face centre (the cup's radius 0.020 + 0.01).
  double head_above = 0.28;     ///< The head room starts this far above the face centre (the housing's bottom, less 0.02).
  double head_depth = 0.09;     ///< Head room out from the face (housing and camera: 0.08 + 0.01).
  double head_camera_side = 0.11;  ///< Head room along the face on the camera's side (camera 0.10 from the tube axis + 0.01);
                                   ///< the camera is to the right looking along the cup (towards −n × z for outward normal n).
  double head_other_side = 0.055;  ///< Head room along the face on the other side (the housing's radius 0.045 + 0.01).
  double cup_radius = 0.020;    ///< The cup's lip radius: a face narrower than the cup does not seal.
  double cup_margin = 0.005;    ///< The face centre must be cup_radius + this above the item's bottom
                                ///< (the cup clears the floor and the pick table).

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// `options` with the parts sized for the cup set for a cup of lip diameter `diameter` [m] > 0:
/// cup_radius d/2, half_width and below max(d/2, the tube's 0.01) + 0.01 (the defaults are
/// those of d = 0.040).
GraspAccessOptions access_for_cup(double diameter, GraspAccessOptions options = {});

/// The vertical faces, in the motion planner's names: "+x", "-x", "+y", "-y" (container axes).
inline constexpr std::array<const char*, 4> kSideFaces{"+x", "-x", "+y", "-y"};
/// The outward normal of side face `face` (index into kSideFaces), container frame.
inline Vec3 side_face_normal(int face) {
  return face < 2 ? Vec3(face == 0 ? 1.0 : -1.0, 0.0, 0.0) : Vec3(0.0, face == 2 ? 1.0 : -1.0, 0.0);
}

/// The column (tube part, then head part) beside face `face` (index into kSideFaces) of the
/// item box `box`, both in the container frame, up to the container's top `height` [m].
/// The head part is empty (min = max) when it starts above the top.
std::array<Aabb, 2> access_column(const Aabb& box, int face, double height, const GraspAccessOptions& options = {});

/// Whether the face `face` of `box` is large enough for the cup (half its width >= cup_radius,
/// half its height >= cup_radius + cup_margin) and the column beside it lies inside a
/// container of inner size `container` (walls) and overlaps none of `placed` (boxes touching
/// it count as free).
bool side_access_free(const Aabb& box, int face, const Vec3& container, const std::vector<Aabb>& placed,
                      const GraspAccessOptions& options = {});

/// The faces of `box` with a free column, in kSideFaces order (empty: none).
std::vector<int> free_side_faces(const Aabb& box, const Vec3& container, const std::vector<Aabb>& placed,
                                 const GraspAccessOptions& options = {});

/// Adds the side-grasp access veto to `options` for `order` (whose item indices the planner
/// passes): `accept_placed` rejects a placement of an item not graspable from above unless one
/// of its vertical faces has a free column (walls and the items placed before it), or if it
/// would close the last free column of a side-grasp item placed before it (the robot's
/// bottom-up sequence puts side-grasp items early and may swap the two), and
/// `accept` gets the walls-only part (the final centring shift keeps relative positions). Any
/// veto already there is kept (both must pass). Items graspable from above always pass.
/// With `cups` (the cell's), each side-grasp item's column is that of access_for_cup() of the
/// cup cup_for() gives it in the orientation it is placed in.
void add_side_grasp_access(PlannerOptions& options, const Order& order, const GraspAccessOptions& access = {},
                           const std::vector<CupOptions>& cups = {});

/// `options` with side_grasp_access carried out: off, and add_side_grasp_access() added for
/// `order` with options.cups (what plan_robopack() and complete_plan() plan with).
PlannerOptions with_side_grasp_access(const PlannerOptions& options, const Order& order);

}  // namespace robopack::arrange
