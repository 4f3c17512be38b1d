#pragma once
/// @file
/// An animated PNG (APNG) of an execution's frames (ExecuteRenderOptions::frame_period),
/// encoded with zlib: the first frame whole, each next one as the rectangle that changed
/// since the previous one (dispose none, blend source), looping forever. Browsers and most
/// viewers play APNG; others show the first frame.

#include "robopack/sim/verify.hpp"

#include <cstdint>
#include <vector>

namespace robopack::sim {

/// The APNG file bytes of `frames` (all of one size, RGB), each shown `frame_delay_ms`
/// milliseconds (1..65535). Throws robopack::Error on no frames or inconsistent sizes.
std::vector<std::uint8_t> encode_apng(const std::vector<const Image*>& frames, int frame_delay_ms);

}  // namespace robopack::sim
