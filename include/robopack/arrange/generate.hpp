#pragma once
/// @file
/// Orders to plan: a generator of realistic e-commerce orders, the paper's experiment order
/// and its simulation conditions (shared/reference/method.md), and the Bischoff & Ratcliff
/// container-loading instances (Bischoff & Ratcliff 1995, "Issues in the development of
/// approaches to container loading", Omega 23(4); OR-Library "thpack" files).

#include "robopack/core/order.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace robopack::arrange {

/// Options of the order generator.
struct GeneratorOptions {
  int items = 10;               ///< Number of items, in [1, 200] (the CLI asks for 5–25).
  std::uint64_t seed = 1;       ///< Random seed; same seed, same order.
  double min_fill = 0.40;       ///< The box is chosen so items fill at least about this share [0, 1].
  double max_fill = 0.60;       ///< ... and at most this share of its volume (0, 1].
  double not_graspable_share = 0.1;  ///< Share of items marked not graspable from above [0, 1].
  bool paper_box = false;       ///< Use the paper's 320 x 270 x 360 mm box instead of a chosen one.

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// A random order of typical retail products (cans, bottles, boxes of cereal, books, snack
/// bags, pouches, cosmetics, electronics, ...): sizes rounded to millimetres, masses from
/// each product's density, mixed handling types, "this side up" for liquids, the paper's
/// three rules. The box is the smallest of a list of common shipping-box sizes in which the
/// items fill between min_fill and max_fill (by volume) and every item fits, or the largest.
Order generate_order(const GeneratorOptions& options);

/// The paper's experiment: its 11 items, its 320 x 270 x 360 mm box and its three rules.
Order paper_order();

/// The paper's three simulation conditions ([choice]s of method.md: 8 items of
/// 100 x 100 x 150 mm and 1 kg in the paper's box): condition 1, all items alike, one order
/// per type (rigid, deformable, breakable, other); condition 2, different sizes (drawn with
/// `seed`, 60–160 mm per side), one order per type; condition 3, same size, mixed types
/// (2 rigid, 2 deformable, 1 deformable + breakable, 3 other). Each order's name starts with
/// "sim-1-", "sim-2-" or "sim-3".
std::vector<Order> simulation_orders(std::uint64_t seed = 1);

/// Parse a Bischoff & Ratcliff "thpack" file (format in shared/data/br/README.md) into one
/// order per problem: lengths taken as centimetres, every box of mass 1 kg and type other,
/// allowed orientations from the vertical flags, no rules. Throws robopack::Error naming the
/// file and the problem on malformed input.
std::vector<Order> read_br_file(const std::filesystem::path& path);

/// The same, from the file's text; `source` names it in error messages.
std::vector<Order> parse_br_text(const std::string& text, const std::string& source);

}  // namespace robopack::arrange
