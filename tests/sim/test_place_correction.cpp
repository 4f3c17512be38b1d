// The place target corrected by the measured item size (docs/execute.md, "Size measurement
// and the place correction"): the geometry alone, no simulation.
#include "robopack/sim/place_correction.hpp"

#include <gtest/gtest.h>

namespace robopack::sim {
namespace {

using Eigen::Vector3d;

const Vector3d kBox(0.30, 0.20, 0.20);  // container inner size

PlaceShiftOptions keep_planned() {
  PlaceShiftOptions o;
  o.margin = 0.001;  // the whole planned 1 mm gap where the room allows
  return o;
}
const PlaceShiftOptions kKeepPlanned = keep_planned();

BelievedBox box(const Vector3d& c, const Vector3d& s) {
  BelievedBox b;
  b.planned_centre = b.centre = c;
  b.planned_size = b.size = s;
  return b;
}

// An item 100 mm wide along x, 3 mm from the wall at x = 0 and 1 mm from a neighbour at +x
// (the planner's clearance), both 100 mm tall on the floor.
struct Row {
  BelievedBox item = box(Vector3d(0.053, 0.06, 0.05), Vector3d(0.1, 0.1, 0.1));
  BelievedBox right = box(Vector3d(0.154, 0.06, 0.05), Vector3d(0.1, 0.1, 0.1));
};

TEST(PlaceShift, NothingMovesWhenEverythingIsAsPlanned) {
  const Row r;
  const Eigen::Vector2d s = place_shift(r.item, {r.right}, kBox, kKeepPlanned);
  EXPECT_EQ(s.x(), 0.0);
  EXPECT_EQ(s.y(), 0.0);
}

TEST(PlaceShift, AGrownItemKeepsThePlannedGapWhereThereIsRoom) {
  Row r;
  r.item.size.x() += 0.001;  // 0.5 mm more on each side: 0.5 mm left to the neighbour
  const Eigen::Vector2d s = place_shift(r.item, {r.right}, kBox, kKeepPlanned);
  EXPECT_NEAR(s.x(), -0.0005, 1e-12);  // back to 1 mm from the neighbour, 2 mm from the wall
  EXPECT_EQ(s.y(), 0.0);
  // A neighbour placed 0.4 mm further away than planned (where the cell put it) needs less.
  r.right.centre.x() += 0.0004;
  EXPECT_NEAR(place_shift(r.item, {r.right}, kBox, kKeepPlanned).x(), -0.0001, 1e-12);
}

TEST(PlaceShift, TheDefaultKeepsHalfTheGapSoThatAGrowthIsNotPassedOn) {
  Row r;
  r.item.size.x() += 0.001;  // 0.5 mm left to the neighbour: enough by default, not moved
  EXPECT_EQ(place_shift(r.item, {r.right}, kBox, PlaceShiftOptions{}).x(), 0.0);
  r.item.size.x() += 0.001;  // 0 mm left: moved by 0.5 mm
  EXPECT_NEAR(place_shift(r.item, {r.right}, kBox, PlaceShiftOptions{}).x(), -0.0005, 1e-12);
}

TEST(PlaceShift, TooSmallARoomIsSharedByBothSides) {
  Row r;
  r.item.centre.x() = 0.051;  // 1 mm from the wall as planned
  r.item.planned_centre.x() = 0.051;
  r.right.planned_centre.x() = r.right.centre.x() = 0.152;
  r.right.size.x() += 0.002;  // the neighbour 1 mm wider on each side: it touches the item's plan
  r.item.size.x() += 0.001;
  // Room [0, 0.101]: the item (0.101) fits exactly, its planned gaps (1 mm each) do not: the middle.
  const Eigen::Vector2d s = place_shift(r.item, {r.right}, kBox, kKeepPlanned);
  EXPECT_NEAR(s.x(), 0.0505 - 0.051, 1e-12);
}

TEST(PlaceShift, ShiftIsBoundedAndMarginIsAtMostThePlannedGap) {
  BelievedBox item = box(Vector3d(0.060, 0.06, 0.05), Vector3d(0.1, 0.1, 0.1));  // 10 mm from the wall
  const BelievedBox right = box(Vector3d(0.161, 0.06, 0.05), Vector3d(0.1, 0.1, 0.1));
  item.size.x() += 0.006;  // 3 mm on each side: 2 mm into the neighbour on its plan
  PlaceShiftOptions o = kKeepPlanned;
  EXPECT_NEAR(place_shift(item, {right}, kBox, o).x(), -0.003, 1e-12);
  o.max_shift = 0.002;
  EXPECT_NEAR(place_shift(item, {right}, kBox, o).x(), -0.002, 1e-12);
  // Flush with the wall in the plan (gap 0): the margin there is 0, not 1 mm.
  BelievedBox flush = box(Vector3d(0.05, 0.05, 0.05), Vector3d(0.1, 0.1, 0.1));
  flush.size.x() += 0.001;  // 0.5 mm into the wall
  EXPECT_NEAR(place_shift(flush, {}, kBox, kKeepPlanned).x(), 0.0005, 1e-12);
}

TEST(PlaceShift, OnlyBoxesBesideTheItemBoundTheRoom) {
  Row r;
  r.item.size.x() += 0.001;
  // The neighbour is under the item's height range (a support grown by 2 mm: 2 mm overlap in
  // z, below z_overlap) or beside it along y only: neither bounds the room along x.
  BelievedBox below = r.right;
  below.planned_centre.z() = below.centre.z() = -0.048;
  EXPECT_EQ(place_shift(r.item, {below}, kBox, kKeepPlanned).x(), 0.0);
  BelievedBox diagonal = r.right;
  diagonal.planned_centre.y() = diagonal.centre.y() = 0.161;
  EXPECT_EQ(place_shift(r.item, {diagonal}, kBox, kKeepPlanned).x(), 0.0);
  // ... while along y the same box is the one beside it.
  BelievedBox above_y = box(Vector3d(0.053, 0.161, 0.05), Vector3d(0.1, 0.1, 0.1));
  above_y.size.y() += 0.002;  // 1 mm into the item's 1 mm gap
  EXPECT_NEAR(place_shift(r.item, {above_y}, kBox, kKeepPlanned).y(), -0.001, 1e-12);
}

TEST(GraspOnMeasuredFace, TopGraspMeetsTheMeasuredTopAndHoldsTheCentreLower) {
  const Vector3d half(0.05, 0.04, 0.03), measured(0.0505, 0.0395, 0.031);
  const GraspOnMeasuredFace g = grasp_on_measured_face(Vector3d(0, 0, -1), half, measured);
  EXPECT_NEAR(g.grasp_shift.z(), 0.002, 1e-12);  // the top is 2 mm higher
  EXPECT_NEAR(g.grasp_shift.x(), 0.0, 1e-15);
  EXPECT_NEAR(g.grasp_shift.y(), 0.0, 1e-15);
  EXPECT_NEAR(g.centre_offset.z(), -0.001, 1e-12);  // the centre 1 mm further below the cup
  EXPECT_NEAR(g.centre_offset.head<2>().norm(), 0.0, 1e-15);
}

TEST(GraspOnMeasuredFace, SideGraspMeetsTheMeasuredFaceAndTheItemExtendsAway) {
  const Vector3d half(0.04, 0.04, 0.075), measured(0.0415, 0.04, 0.076);
  // The cup on the +x face, its axis pointing into the item (-x).
  const GraspOnMeasuredFace g = grasp_on_measured_face(Vector3d(-1, 0, 0), half, measured);
  EXPECT_NEAR(g.grasp_shift.x(), 0.0015, 1e-12);  // the face is 1.5 mm further out
  EXPECT_NEAR(g.grasp_shift.z(), 0.001, 1e-12);   // the face's centre 1 mm higher (on the table)
  EXPECT_NEAR(g.centre_offset.x(), -0.0015, 1e-12);  // the item extends 1.5 mm more away from the cup
  EXPECT_NEAR(g.centre_offset.z(), 0.0, 1e-15);
  // The cup on the -y face (axis +y): the face further out along -y.
  const GraspOnMeasuredFace h = grasp_on_measured_face(Vector3d(0, 1, 0), half, Vector3d(0.04, 0.041, 0.075));
  EXPECT_NEAR(h.grasp_shift.y(), -0.001, 1e-12);
  EXPECT_NEAR(h.centre_offset.y(), 0.001, 1e-12);
}

}  // namespace
}  // namespace robopack::sim
