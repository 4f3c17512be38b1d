#include "robopack/motion/reachability.hpp"

#include "robopack/core/error.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>

#include <unistd.h>

namespace robopack::motion {
namespace {

constexpr char kMagic[] = "robopack.reachability/1";

// Top-down tool pose at p with yaw θ: tool z along −world z.
Pose top_down(const Vec3& p, double theta) {
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(theta, Vec3::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = p;
  return X;
}

// Identifies what the map was computed for.
std::string make_key(const RobotCell& cell, const ReachabilityGrid& g) {
  std::ostringstream s;
  s.precision(9);
  if (cell.ik.solver == robot::IkSolver::Srs) {
    const auto& k = cell.kin;
    s << k.d_bs << ' ' << k.d_se << ' ' << k.d_ew << ' ' << k.d_w7 << ' ';
    for (int i = 0; i < 7; ++i) s << k.sign[i] << ' ' << k.lower[i] << ' ' << k.upper[i] << ' ';
    s << k.X_7_tip.matrix().reshaped().transpose() << ' ';
  } else {
    // Other arms: the solver and the chain (joint frames, axes, limits, tip).
    s << robot::to_string(cell.ik.solver) << ' ';
    for (const robot::Joint& j : cell.model.joints) {
      s << j.X_parent_joint.matrix().reshaped().transpose() << ' ' << j.axis.transpose() << ' ' << j.lower << ' '
        << j.upper << ' ';
    }
    s << cell.model.X_last_tip.matrix().reshaped().transpose() << ' ';
  }
  s << cell.cell.X_world_base.matrix().reshaped().transpose()
    << ' ' << g.min.transpose() << ' ' << g.max.transpose() << ' ' << g.resolution << ' ' << g.theta_steps << ' '
    << g.limit_margin;
  return s.str();
}

}  // namespace

void ReachabilityGrid::validate() const {
  if (!(resolution > 0.001)) throw Error("reachability.resolution: must be > 0.001 m, got " + std::to_string(resolution));
  if (theta_steps < 1 || theta_steps > 32) {
    throw Error("reachability.theta_steps: must be in [1, 32], got " + std::to_string(theta_steps));
  }
  if (!((max - min).minCoeff() > 0)) throw Error("reachability.max: must be above reachability.min on every axis");
  if (((max - min) / resolution).maxCoeff() > 2000) throw Error("reachability: grid too large");
}

ReachabilityGrid default_reachability_grid(const Cell& cell, const Vec3& s) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  auto grow = [&](const Pose& X, const Vec3& a, const Vec3& b) {
    for (int c = 0; c < 8; ++c) {
      const Vec3 p = X * Vec3((c & 1) ? a.x() : b.x(), (c & 2) ? a.y() : b.y(), (c & 4) ? a.z() : b.z());
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  grow(cell.X_world_container, Vec3::Zero(), Vec3(s.x(), s.y(), s.z() + 0.4));
  ReachabilityGrid g;
  g.min = lo - Vec3::Constant(0.02);
  g.max = hi + Vec3::Constant(0.02);
  return g;
}

ReachabilityMap ReachabilityMap::compute(const RobotCell& cell, const ReachabilityGrid& grid) {
  grid.validate();
  ReachabilityMap m;
  m.grid_ = grid;
  const Vec3 n = ((grid.max - grid.min) / grid.resolution).array().ceil();
  m.nx_ = static_cast<int>(n.x());
  m.ny_ = static_cast<int>(n.y());
  m.nz_ = static_cast<int>(n.z());
  m.key_ = make_key(cell, grid);
  m.bits_.assign(static_cast<std::size_t>(m.nx_) * m.ny_ * m.nz_, 0U);
  const Pose X_base_world = cell.cell.X_world_base.inverse();
  robot::ArmIkOptions ik;
  ik.coarse_samples = 36;
  ik.fine_samples = 180;
  ik.limit_margin = grid.limit_margin;
  VecX q(cell.ik.nq());
  const VecX seed = VecX::Zero(cell.ik.nq());
  for (int iz = 0; iz < m.nz_; ++iz) {
    for (int iy = 0; iy < m.ny_; ++iy) {
      for (int ix = 0; ix < m.nx_; ++ix) {
        const Vec3 p = grid.min + grid.resolution * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        std::uint32_t b = 0;
        for (int t = 0; t < grid.theta_steps; ++t) {
          const double theta = 2 * std::numbers::pi * t / grid.theta_steps;
          if (cell.ik.solve(X_base_world * top_down(p, theta), seed, q, ik)) b |= 1U << t;
        }
        m.bits_[(static_cast<std::size_t>(iz) * m.ny_ + iy) * m.nx_ + ix] = b;
      }
    }
  }
  return m;
}

std::uint32_t ReachabilityMap::query(const Vec3& p) const {
  const Vec3 f = (p - grid_.min) / grid_.resolution;
  if (!(f.minCoeff() >= 0)) return 0;
  const int ix = static_cast<int>(f.x()), iy = static_cast<int>(f.y()), iz = static_cast<int>(f.z());
  if (ix >= nx_ || iy >= ny_ || iz >= nz_) return 0;
  return bits_[(static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix];
}

bool ReachabilityMap::covers(const Vec3& p) const {
  const Vec3 f = (p - grid_.min) / grid_.resolution;
  return f.minCoeff() >= 0 && f.x() < nx_ && f.y() < ny_ && f.z() < nz_;
}

bool ReachabilityMap::reachable(const Vec3& p, double theta) const {
  const double step = 2 * std::numbers::pi / grid_.theta_steps;
  double t = std::fmod(theta, 2 * std::numbers::pi);
  if (t < 0) t += 2 * std::numbers::pi;
  const int k = static_cast<int>(std::lround(t / step)) % grid_.theta_steps;
  return (query(p) >> k) & 1U;
}

double ReachabilityMap::reachable_fraction() const {
  if (bits_.empty()) return 0.0;
  std::size_t c = 0;
  for (auto b : bits_) c += b != 0 ? 1 : 0;
  return static_cast<double>(c) / static_cast<double>(bits_.size());
}

void ReachabilityMap::save(const std::filesystem::path& path) const {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  // A name of this process's own: two runs saving maps of different cells at once (a study's
  // parallel orders) must not rename each other's half-written file.
  const auto tmp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Error("cannot write reachability map '" + path.string() + "'");
    const std::uint64_t key_len = key_.size();
    const std::int32_t dims[3] = {nx_, ny_, nz_};
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&key_len), sizeof key_len);
    out.write(key_.data(), static_cast<std::streamsize>(key_.size()));
    out.write(reinterpret_cast<const char*>(dims), sizeof dims);
    out.write(reinterpret_cast<const char*>(bits_.data()),
              static_cast<std::streamsize>(bits_.size() * sizeof(std::uint32_t)));
    if (!out) throw Error("cannot write reachability map '" + path.string() + "'");
  }
  std::filesystem::rename(tmp, path);
}

namespace {

/// What a cache file holds: nothing, a map of `key` (read into `m`), a robopack map of
/// another key, a corrupted map of `key`, or something that is not a robopack map.
enum class CacheFile { Absent, Loaded, OtherKey, Corrupted, Foreign };

}  // namespace

ReachabilityMap ReachabilityMap::load_or_compute(const RobotCell& cell, const ReachabilityGrid& grid,
                                                 const std::filesystem::path& path, bool* cached,
                                                 std::string* warning) {
  grid.validate();
  const std::string key = make_key(cell, grid);
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error(path.string() + ": the reachability cache is a folder, not a file");
  const Vec3 n = ((grid.max - grid.min) / grid.resolution).array().ceil();
  const std::int32_t want[3] = {static_cast<std::int32_t>(n.x()), static_cast<std::int32_t>(n.y()),
                                static_cast<std::int32_t>(n.z())};
  const std::uintmax_t cells = static_cast<std::uintmax_t>(want[0]) * want[1] * want[2];
  CacheFile state = CacheFile::Absent;
  ReachabilityMap m;
  std::ifstream in(path, std::ios::binary);
  const std::uintmax_t size = in ? fs::file_size(path, ec) : 0;
  if (in && !ec && size > 0) {
    char magic[sizeof kMagic] = {};
    std::uint64_t key_len = 0;
    in.read(magic, sizeof magic);
    if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
      state = CacheFile::Foreign;
    } else {
      in.read(reinterpret_cast<char*>(&key_len), sizeof key_len);
      std::string file_key(key_len == key.size() ? key_len : 0, '\0');
      if (in && key_len == key.size()) in.read(file_key.data(), static_cast<std::streamsize>(key_len));
      if (!in || key_len != key.size() || file_key != key) {
        state = CacheFile::OtherKey;
      } else {
        std::int32_t dims[3] = {};
        in.read(reinterpret_cast<char*>(dims), sizeof dims);
        const std::uintmax_t expected = sizeof kMagic + sizeof key_len + key_len + sizeof dims + cells * sizeof(std::uint32_t);
        state = CacheFile::Corrupted;
        if (in && dims[0] == want[0] && dims[1] == want[1] && dims[2] == want[2] && size == expected) {
          m.bits_.resize(static_cast<std::size_t>(cells));
          in.read(reinterpret_cast<char*>(m.bits_.data()), static_cast<std::streamsize>(cells * sizeof(std::uint32_t)));
          if (in) state = CacheFile::Loaded;
        }
      }
    }
  }
  if (state == CacheFile::Foreign)
    throw Error(path.string() + ": exists and is not a robopack reachability map (it does not start with \"" +
                std::string(kMagic) + "\"): not overwritten; choose another cache file");
  if (state == CacheFile::Loaded) {
    m.grid_ = grid;
    m.key_ = key;
    m.nx_ = want[0], m.ny_ = want[1], m.nz_ = want[2];
    if (cached) *cached = true;
    return m;
  }
  if (state == CacheFile::Corrupted && warning)
    *warning = path.string() + ": the reachability map there is corrupted (truncated or of another grid): computed anew";
  m = compute(cell, grid);
  try {
    m.save(path);
  } catch (const std::exception&) {
    // The file is only a cache: a run that cannot write it still has its map.
  }
  if (cached) *cached = false;
  return m;
}

}  // namespace robopack::motion
