// Tests of the order generator, the paper and simulation orders, and the BR parser.
#include "robopack/arrange/generate.hpp"
#include "robopack/core/error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace robopack::arrange {
namespace {

TEST(Generate, OrdersAreRealisticAndReproducible) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    GeneratorOptions g;
    g.seed = seed;
    g.items = 5 + static_cast<int>(seed % 21);
    const Order o = generate_order(g);
    ASSERT_EQ(static_cast<int>(o.items.size()), g.items);
    EXPECT_EQ(o.rules.size(), 3U);
    for (const Item& it : o.items) {
      EXPECT_TRUE((it.size.array() >= 0.015).all() && (it.size.array() <= 0.34).all()) << it.name;
      EXPECT_GT(it.mass, 0.0);
      EXPECT_LT(it.mass, 6.0) << it.name;
      EXPECT_FALSE(it.orientations.empty());
      EXPECT_TRUE(fits_somehow(it, o.container)) << it.name;
    }
    EXPECT_LE(o.items_volume(), o.container.volume());
  }
  GeneratorOptions g;
  g.seed = 9;
  g.items = 20;
  const Order a = generate_order(g), b = generate_order(g);
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    EXPECT_EQ(a.items[i].size, b.items[i].size);
    EXPECT_EQ(a.items[i].name, b.items[i].name);
  }
  g.items = 0;
  EXPECT_THROW(generate_order(g), Error);
}

TEST(Generate, PaperAndSimulationOrders) {
  const Order p = paper_order();
  ASSERT_EQ(p.items.size(), 11U);
  EXPECT_NEAR(p.items_volume() / p.container.volume(), 0.537, 0.001);  // method.md: 53.7 %.
  const auto sim = simulation_orders(1);
  ASSERT_EQ(sim.size(), 9U);
  for (const Order& o : sim) {
    EXPECT_EQ(o.items.size(), 8U);
    for (const Item& it : o.items) EXPECT_DOUBLE_EQ(it.mass, 1.0);
  }
  EXPECT_EQ(sim.back().name, "sim-3-mixed");
  EXPECT_TRUE(sim.back().items[4].types.contains(HandlingType::Breakable));
  EXPECT_TRUE(sim.back().items[4].types.contains(HandlingType::Deformable));
}

TEST(Generate, ParsesBrFormat) {
  const std::string text = "1\n 1 2502505\n 587 233 220\n 2\n 1 108 0 76 0 30 1 40\n 2 110 0 43 1 25 1 33\n";
  const auto orders = parse_br_text(text, "t.txt");
  ASSERT_EQ(orders.size(), 1U);
  const Order& o = orders[0];
  EXPECT_NEAR(o.container.size.x(), 5.87, 1e-12);
  ASSERT_EQ(o.items.size(), 73U);
  // Type 1: only its height (third dimension) may stand vertical.
  EXPECT_EQ(o.items[0].orientations, OrientationSet::keeping_vertical(2));
  // Type 2: depth or height vertical, four orientations.
  EXPECT_EQ(o.items[40].orientations.size(), 4);
  EXPECT_THROW(parse_br_text("1\n 1 5\n 587 233\n", "bad.txt"), Error);
  EXPECT_THROW(parse_br_text("1\n 1 5\n 587 233 220\n 1\n 1 10 0 10 0 10 0 3\n", "flags.txt"), Error);
}

}  // namespace
}  // namespace robopack::arrange
