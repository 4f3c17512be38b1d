#pragma once
/// @file
/// Re-timing the held segments of the trajectory the robot really plays (docs/execute.md,
/// "Re-timing the held segments"). The motion planner timed every held segment so that its
/// own load model (robopack/motion/suction.hpp) keeps the cup under its limit for the grasp it
/// planned; the executor plays a corrected trajectory instead (the grasp at the measured pose,
/// the place target corrected by the measured size: pick_correction.hpp), so it measures that
/// trajectory again with the same model, the item held where it believes it is held, and slows
/// down a segment that would exceed the limit. The slow-down is a uniform stretch of the
/// segment's time: the same path, every velocity divided by s and every acceleration by s², so
/// the model's load at scale s is found from the one measurement (motion::time_scale_for_load).

#include "robopack/motion/suction.hpp"
#include "robopack/sim/execute.hpp"

#include <string>
#include <vector>

namespace robopack::sim {

/// `trajectory` with the samples in [from, to] (a segment that starts and ends at rest)
/// played `scale` (≥ 1) times slower: their times from + scale (t − from), the velocities of the
/// samples inside divided by scale (those at its ends are shared with the neighbouring
/// segments and kept); every later sample, the grasp and release times and the phase ends
/// after `from` moved by (scale − 1)(to − from). The Hermite reference the executor
/// interpolates is then exactly the old one at from + (t − from) / scale. Throws
/// robopack::Error when scale < 1 or from > to.
ItemTrajectory stretch_segment(const ItemTrajectory& trajectory, double from, double to, double scale);

/// The model's peak load (as a share of F_hold: `suction` with its own safety factor) of every
/// phase of `trajectory` between its grasp and its release, the item's centre of mass at
/// `X_tool_com` in the tool frame (its mass `mass` [kg]), with the tool poses of
/// `X_world_tool`; each phase over `max_load` is stretched by the smallest scale (at most
/// `max_time_scale`) that brings it within. Samples closer than `min_spacing` [s] (the
/// executor's time step) to the one before are left out of the measurement (the segment's last
/// one kept in place of the one before it): the reference passes such an interval within one
/// step, and over it a residual of the correction (1e-9 rad) reads as an acceleration spike.
/// Appends one entry per held phase to `report`.
ItemTrajectory retime_held_segments(const ItemTrajectory& trajectory, const motion::ToolPoseFn& X_world_tool,
                                    const Pose3& X_tool_com, double mass, const motion::SuctionModel& suction,
                                    double max_load, double max_time_scale, double min_spacing,
                                    std::vector<HeldSegmentTiming>& report);

}  // namespace robopack::sim
