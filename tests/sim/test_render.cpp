// Headless pictures: EGL surfaceless context, MuJoCo off-screen buffer, PNG files.
#include "robopack/core/error.hpp"
#include "robopack/sim/verify.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace robopack::sim {
namespace {

Order one_item_order() {
  Order o;
  o.container.size = Vec3(0.3, 0.3, 0.2);
  Item it;
  it.id = "red";
  it.size = Vec3(0.12, 0.12, 0.08);
  it.mass = 0.5;
  it.types = TypeSet::of(HandlingType::Breakable);  // rendered red
  o.items = {it};
  return o;
}

VerifyOptions render_options() {
  VerifyOptions o;
  o.settle_max_time = 0.2;
  o.transport.clear();
  o.final_settle_time = 0.0;
  o.render.final_views = true;
  o.render.width = 160;
  o.render.height = 120;
  return o;
}

std::array<int, 3> pixel(const Image& im, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x)) * 3;
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

TEST(Render, PixelsDifferWhereItemsAre) {
  const Order order = one_item_order();
  Plan with;
  with.placements = {Placement{true, Vec3(0.15, 0.15, 0.04), Orientation::WDH, ""}};
  with.sequence = {0};
  Plan without;
  without.placements = {Placement{}};

  std::vector<Image> a, b;
  const VerifyResult ra = verify(order, with, render_options(), &a);
  verify(order, without, render_options(), &b);
  ASSERT_EQ(a.size(), 5U);  // iso, top, front, side, iso-back
  ASSERT_EQ(b.size(), 5U);
  EXPECT_EQ(a[1].name, "final-top");
  EXPECT_TRUE(ra.stable);
  for (std::size_t v = 0; v < a.size(); ++v) {
    ASSERT_EQ(a[v].rgb.size(), 160U * 120U * 3U);
    // Not blank: the picture has more than one colour.
    bool varied = false;
    for (std::size_t i = 3; i < a[v].rgb.size() && !varied; ++i) varied = a[v].rgb[i] != a[v].rgb[i % 3];
    EXPECT_TRUE(varied) << a[v].name;
    // The item changes the picture, and only part of it.
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a[v].rgb.size(); i += 3)
      differ += (std::abs(a[v].rgb[i] - b[v].rgb[i]) + std::abs(a[v].rgb[i + 1] - b[v].rgb[i + 1]) > 30) ? 1 : 0;
    EXPECT_GT(differ, 200U) << a[v].name;
    EXPECT_LT(differ, 160U * 120U / 2) << a[v].name;
  }
  // Seen from the top, the centre of the picture is the red item's top face; without the
  // item it is the brown floor.
  const auto c = pixel(a[1], 80, 60);
  EXPECT_GT(c[0], c[1] + 60) << c[0] << " " << c[1] << " " << c[2];
  EXPECT_GT(c[0], c[2] + 60);
  const auto f = pixel(b[1], 80, 60);
  EXPECT_LT(std::abs(f[0] - c[0]) + std::abs(f[1] - c[1]), 400);
  EXPECT_GT(f[1], c[1] + 30);
}

TEST(Render, PerStepPicturesAndPng) {
  const Order order = one_item_order();
  Plan plan;
  plan.placements = {Placement{true, Vec3(0.15, 0.15, 0.04), Orientation::WDH, ""}};
  plan.sequence = {0};
  VerifyOptions o = render_options();
  o.render.final_views = false;
  o.render.per_step = true;
  std::vector<Image> images;
  verify(order, plan, o, &images);
  ASSERT_EQ(images.size(), 1U);
  EXPECT_EQ(images[0].name, "step-01");

  const auto path = std::filesystem::temp_directory_path() / "robopack_test_render.png";
  write_png(path.string(), images[0]);
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(path), 100U);
  std::filesystem::remove(path);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", images[0]), Error);
  EXPECT_THROW(verify(order, plan, o, nullptr), Error);  // pictures asked, nowhere to put them
}

}  // namespace
}  // namespace robopack::sim
