#include "robopack/core/orientation.hpp"
#include "robopack/core/order.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace robopack;

TEST(Orientation, SixDistinctPermutations) {
  const Vec3 s(1, 2, 3);
  std::set<std::tuple<double, double, double>> seen;
  for (Orientation o : kAllOrientations) {
    const Vec3 r = oriented_size(s, o);
    seen.insert({r.x(), r.y(), r.z()});
    EXPECT_DOUBLE_EQ(r.prod(), 6.0);
    EXPECT_DOUBLE_EQ(r.z(), s[vertical_dimension(o)]);
    EXPECT_EQ(parse_orientation(to_string(o)), o);
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(oriented_size(s, Orientation::WDH), Vec3(1, 2, 3));
  EXPECT_EQ(oriented_size(s, Orientation::DWH), Vec3(2, 1, 3));
  EXPECT_EQ(oriented_size(s, Orientation::HDW), Vec3(3, 2, 1));
  EXPECT_FALSE(parse_orientation("XYZ").has_value());
}

TEST(Orientation, SetsKeepingAVerticalDimension) {
  for (int d = 0; d < 3; ++d) {
    const OrientationSet s = OrientationSet::keeping_vertical(d);
    EXPECT_EQ(s.size(), 2);
    for (Orientation o : kAllOrientations) EXPECT_EQ(s.contains(o), vertical_dimension(o) == d);
  }
  EXPECT_EQ(OrientationSet::all().size(), 6);
}

TEST(Order, FitsSomehowHonoursAllowedOrientations) {
  Container c;
  c.size = Vec3(0.3, 0.2, 0.1);
  Item it;
  it.size = Vec3(0.05, 0.25, 0.05);  // too deep as listed; fits turned
  EXPECT_TRUE(fits_somehow(it, c));
  it.orientations = OrientationSet::keeping_vertical(2);
  EXPECT_TRUE(fits_somehow(it, c));  // DWH: 0.25 along x
  it.orientations = OrientationSet::none();
  it.orientations.insert(Orientation::WDH);
  EXPECT_FALSE(fits_somehow(it, c));
}

TEST(Types, OtherExactlyWhenNoOtherType) {
  EXPECT_EQ(normalized_types({}), TypeSet::of(HandlingType::Other));
  TypeSet t = TypeSet::of(HandlingType::Rigid);
  t.insert(HandlingType::Other);
  EXPECT_EQ(normalized_types(t), TypeSet::of(HandlingType::Rigid));
  EXPECT_TRUE(TypeSet::any().intersects(TypeSet::of(HandlingType::Other)));
}
