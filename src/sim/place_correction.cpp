#include "robopack/sim/place_correction.hpp"

#include <algorithm>
#include <cmath>

namespace robopack::sim {

Eigen::Vector2d place_shift(const BelievedBox& item, const std::vector<BelievedBox>& placed,
                            const Eigen::Vector3d& container, const PlaceShiftOptions& options) {
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  const Eigen::Vector3d ph = 0.5 * item.planned_size;
  for (int a = 0; a < 2; ++a) {
    const int b = 1 - a;
    // The room along a: walls, then every placed box beside the item (by the plan).
    double lo = 0.0, hi = container(a);
    double gap_lo = item.planned_centre(a) - ph(a), gap_hi = container(a) - (item.planned_centre(a) + ph(a));
    for (const BelievedBox& p : placed) {
      const Eigen::Vector3d qh = 0.5 * p.planned_size;
      const double z_overlap = std::min(item.planned_centre.z() + ph.z(), p.planned_centre.z() + qh.z()) -
                               std::max(item.planned_centre.z() - ph.z(), p.planned_centre.z() - qh.z());
      const double b_overlap = ph(b) + qh(b) - std::abs(item.planned_centre(b) - p.planned_centre(b));
      const double gap = std::abs(item.planned_centre(a) - p.planned_centre(a)) - ph(a) - qh(a);
      if (!(z_overlap > options.z_overlap) || !(b_overlap > 0.0) || gap < -1e-6) continue;
      if (p.planned_centre(a) < item.planned_centre(a)) {
        lo = std::max(lo, p.centre(a) + 0.5 * p.size(a));
        gap_lo = std::min(gap_lo, gap);
      } else {
        hi = std::min(hi, p.centre(a) - 0.5 * p.size(a));
        gap_hi = std::min(gap_hi, gap);
      }
    }
    const double m_lo = std::clamp(gap_lo, 0.0, options.margin), m_hi = std::clamp(gap_hi, 0.0, options.margin);
    const double h = 0.5 * item.size(a);
    const double need_lo = lo + m_lo - (item.centre(a) - h);  // the shift must be at least this
    const double need_hi = hi - m_hi - (item.centre(a) + h);  // ... and at most this
    double s = need_lo <= need_hi ? std::clamp(0.0, need_lo, need_hi) : 0.5 * (need_lo + need_hi);
    if (std::abs(s) < 1e-9) s = 0.0;  // rounding of gaps that are exactly kept
    shift(a) = std::clamp(s, -options.max_shift, options.max_shift);
  }
  return shift;
}

GraspOnMeasuredFace grasp_on_measured_face(const Eigen::Vector3d& cup_axis, const Eigen::Vector3d& half,
                                           const Eigen::Vector3d& measured_half) {
  int a = 0;
  cup_axis.cwiseAbs().maxCoeff(&a);
  const double outward = cup_axis(a) < 0 ? 1.0 : -1.0;  // the held face's outward normal along a
  // The item stands on the pick station: its centre is higher by the growth of its half height;
  // the held face is further from it by the growth of the half size along its normal.
  const Eigen::Vector3d rise(0, 0, measured_half.z() - half.z());
  Eigen::Vector3d face = Eigen::Vector3d::Zero();
  face(a) = outward * (measured_half(a) - half(a));
  GraspOnMeasuredFace g;
  g.grasp_shift = rise + face;
  g.centre_offset = -face;
  return g;
}

}  // namespace robopack::sim
