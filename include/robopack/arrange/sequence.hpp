#pragma once
/// @file
/// The packing order.

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <vector>

namespace robopack::arrange {

/// A bottom-up packing sequence of the packed items of `plan`: an item comes after every
/// item lower than it whose footprint overlaps its own, so each item can be lowered
/// straight down into free space. Ties are broken by bottom height, then item index.
std::vector<int> bottom_up_sequence(const Order& order, const Plan& plan);

/// Whether `sequence` lets every packed item be lowered straight down: at each item's turn,
/// no item placed before it overlaps its footprint above its bottom.
bool insertable_from_above(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                           double tolerance = 1e-6);

}  // namespace robopack::arrange
