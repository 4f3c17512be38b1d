#pragma once
/// @file
/// A reachability map for top-down suction: a regular grid over a box of the world, each
/// cell holding one bit per sampled cup rotation θz (the tool's yaw about the vertical)
/// telling whether the tool centre point at the cell's centre, cup axis pointing down, has an
/// inverse kinematics solution within the joint limits (analytical S-R-S solver, with a small
/// limit margin). Queries are O(1) (one index computation). Collisions are not considered:
/// the map only rejects targets the arm cannot reach, before planning.
///
/// After: N. Vahrenkamp, T. Asfour, R. Dillmann, "Robot placement based on reachability
/// inversion", ICRA 2013 (voxelised reachability); the paper's system uses such a map to reject
/// unreachable targets.

#include "robopack/motion/cell.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace robopack::motion {

/// The grid of a reachability map.
struct ReachabilityGrid {
  Vec3 min = Vec3::Zero();  ///< Lower corner of the covered world box [m].
  Vec3 max = Vec3::Zero();  ///< Upper corner [m].
  double resolution = 0.02; ///< Cell edge [m].
  int theta_steps = 8;      ///< Cup rotations θz = k 2π / theta_steps, k < theta_steps (≤ 32).
  double limit_margin = 0.02;  ///< Joint-limit margin of the IK used to fill it [rad].

  /// Throws robopack::Error naming the bad field.
  void validate() const;
};

/// The default grid for a cell and container: the container's inside up to 0.4 m above its
/// rim, grown by 2 cm (the place and pre-place poses; the pick is checked by IK).
ReachabilityGrid default_reachability_grid(const Cell& cell, const Vec3& container_size);

/// The map.
class ReachabilityMap {
 public:
  /// Fill the map for `cell` over `grid` (cost: cells × θ steps IK solves).
  static ReachabilityMap compute(const RobotCell& cell, const ReachabilityGrid& grid);

  /// Read a cached map from `path` if its key matches (same robot, base, grid); otherwise
  /// compute it and write it there (best effort: the file is only a cache, a failed write is
  /// ignored; written under a name of this process's own, then renamed, so parallel runs with
  /// different cells do not break each other's write). `cached` tells which happened. A file
  /// that is not a robopack map (it does not start with the map's magic "robopack.reachability/1";
  /// an empty file aside) is not overwritten: robopack::Error. A map of this key that is
  /// corrupted (its size or grid not the key's) is computed anew and `warning` (if given) says so.
  static ReachabilityMap load_or_compute(const RobotCell& cell, const ReachabilityGrid& grid,
                                         const std::filesystem::path& path, bool* cached = nullptr,
                                         std::string* warning = nullptr);

  /// Bitmask of the reachable θz steps at world point p; 0 outside the grid.
  std::uint32_t query(const Vec3& p_world) const;
  /// Whether p lies inside the grid.
  bool covers(const Vec3& p_world) const;
  /// Whether the step nearest θz [rad] is reachable at p.
  bool reachable(const Vec3& p_world, double theta_z) const;
  /// The grid.
  const ReachabilityGrid& grid() const { return grid_; }
  /// Fraction of cells with at least one reachable θz.
  double reachable_fraction() const;
  /// Write the map to `path` (binary, with its key).
  void save(const std::filesystem::path& path) const;

 private:
  ReachabilityGrid grid_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::string key_;
  std::vector<std::uint32_t> bits_;
};

}  // namespace robopack::motion
