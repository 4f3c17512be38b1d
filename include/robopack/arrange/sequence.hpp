#pragma once
/// @file
/// The packing order (the paper's stated future work: choosing it automatically).

#include "robopack/core/order.hpp"
#include "robopack/core/plan.hpp"

#include <vector>

namespace robopack::arrange {

/// A bottom-up packing sequence of the packed items of `plan`: a topological order of the
/// relation "j must come before i when j lies lower than i and their footprints overlap"
/// (so every supporter comes before what it supports and each item is lowered straight down
/// into free space, its top face free for the suction cup at its turn). Among the items whose
/// predecessors are all placed, items not graspable from above come first (the paper packs
/// them early), then the lowest bottom face, then the lowest index. For disjoint boxes the
/// relation is acyclic; if overlapping input makes it cyclic, the rest follows by bottom height.
std::vector<int> bottom_up_sequence(const Order& order, const Plan& plan);

/// Whether `sequence` lets every packed item be lowered straight down: at each item's turn,
/// no item placed before it overlaps its footprint above its bottom.
bool insertable_from_above(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                           double tolerance = 1e-6);

/// Whether `sequence` places every item after all packed items that support it (whose top
/// face is within `contact_tolerance` [m] of its bottom, footprints overlapping).
bool supporters_first(const Order& order, const Plan& plan, const std::vector<int>& sequence,
                      double contact_tolerance = 0.001, double tolerance = 1e-6);

}  // namespace robopack::arrange
