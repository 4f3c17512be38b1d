#include "robopack/sim/held_retiming.hpp"

#include "robopack/core/error.hpp"

#include <string>

namespace robopack::sim {

ItemTrajectory stretch_segment(const ItemTrajectory& tr, double from, double to, double scale) {
  if (!(scale >= 1.0)) throw Error("stretch_segment: scale must be >= 1, got " + std::to_string(scale));
  if (!(from <= to)) throw Error("stretch_segment: from must be <= to");
  ItemTrajectory out = tr;
  if (scale == 1.0) return out;
  const double shift = (scale - 1.0) * (to - from);
  const auto moved = [&](double t) {
    if (t <= from) return t;
    if (t <= to) return from + scale * (t - from);
    return t + shift;
  };
  for (std::size_t i = 0; i < out.t.size(); ++i) {
    const double t = tr.t[i];
    out.t[i] = moved(t);
    if (t > from && t < to) out.qd[i] = tr.qd[i] / scale;
  }
  out.t_grasp = moved(tr.t_grasp);
  out.t_release = moved(tr.t_release);
  for (auto& [name, end] : out.phases) end = moved(end);
  return out;
}

ItemTrajectory retime_held_segments(const ItemTrajectory& trajectory, const motion::ToolPoseFn& X_world_tool,
                                    const Pose3& X_tool_com, double mass, const motion::SuctionModel& suction,
                                    double max_load, double max_time_scale, double min_spacing,
                                    std::vector<HeldSegmentTiming>& report) {
  if (!(max_load > 0)) throw Error("retime_held_segments: max_load must be > 0, got " + std::to_string(max_load));
  if (!(max_time_scale >= 1))
    throw Error("retime_held_segments: max_time_scale must be >= 1, got " + std::to_string(max_time_scale));
  if (!(mass > 0)) throw Error("retime_held_segments: mass must be > 0, got " + std::to_string(mass));
  if (!(min_spacing >= 0))
    throw Error("retime_held_segments: min_spacing must be >= 0, got " + std::to_string(min_spacing));
  if (trajectory.t.size() != trajectory.q.size() || trajectory.t.size() != trajectory.qd.size())
    throw Error("retime_held_segments: t, q and qd of the trajectory differ in length");
  const motion::HeldPayload payload{X_tool_com, mass};
  ItemTrajectory tr = trajectory;
  // The phases one after another, each from the previous one's end; those inside the grasp
  // and the release are held (at rest at both ends: the planner's segments).
  for (std::size_t p = 0; p < tr.phases.size(); ++p) {
    const double from = p == 0 ? tr.t.front() : tr.phases[p - 1].second;
    const double to = tr.phases[p].second;
    if (from < tr.t_grasp - 1e-9 || to > tr.t_release + 1e-9 || !(to > from)) continue;
    // A sample closer than `min_spacing` to the one before (a profile's last vertex just after
    // its last period) is left out, the segment's end kept: the executor's reference passes
    // such an interval within one step, but there the correction's residuals (1e-9) over
    // (2e-5 s)² read as a spike of acceleration.
    std::vector<motion::TrajectoryPoint> seg;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      if (tr.t[i] < from - 1e-9 || tr.t[i] > to + 1e-9) continue;
      if (!seg.empty() && tr.t[i] - seg.back().t < min_spacing) {
        if (tr.t[i] >= to - 1e-9 && seg.size() > 1) seg.back() = {tr.t[i], tr.q[i], tr.qd[i]};
        continue;
      }
      seg.push_back({tr.t[i], tr.q[i], tr.qd[i]});
    }
    if (seg.size() < 2) continue;
    const motion::HeldLoadTrack track = motion::held_load_track(X_world_tool, seg, payload);
    HeldSegmentTiming h;
    h.phase = tr.phases[p].first;
    h.load = motion::peak_load_ratio(track, suction);
    h.time_scale = motion::time_scale_for_load(track, suction, max_load, max_time_scale);
    h.retimed_load = motion::peak_load_ratio(track, suction, h.time_scale);
    if (h.time_scale > 1.0) tr = stretch_segment(tr, from, to, h.time_scale);
    report.push_back(h);
  }
  return tr;
}

}  // namespace robopack::sim
