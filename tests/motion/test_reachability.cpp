#include "fixtures.hpp"

#include "robopack/core/error.hpp"
#include "robopack/motion/reachability.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <unistd.h>

#include <filesystem>

namespace robopack::motion {
namespace {

using testing::default_cell;

ReachabilityGrid small_grid() {
  ReachabilityGrid g;
  g.min = Vec3(0.3, -0.2, -0.2);
  g.max = Vec3(1.5, 0.2, 0.2);
  g.resolution = 0.1;
  g.theta_steps = 4;
  return g;
}

TEST(Reachability, NearIsReachableFarIsNot) {
  const ReachabilityMap m = ReachabilityMap::compute(default_cell(), small_grid());
  // Above the container's middle: every rotation reachable; 1.4 m away: none (reach ~1.2 m with the tool).
  EXPECT_EQ(m.query({0.55, 0.0, 0.0}), 0xFU);
  EXPECT_TRUE(m.reachable({0.55, 0.0, 0.0}, 0.0));
  EXPECT_EQ(m.query({1.45, 0.0, 0.0}), 0U);
  EXPECT_EQ(m.query({5.0, 0.0, 0.0}), 0U);  // outside the grid
  EXPECT_GT(m.reachable_fraction(), 0.2);
  EXPECT_LT(m.reachable_fraction(), 0.9);
}

TEST(Reachability, CachedOnDisk) {
  const auto path = std::filesystem::temp_directory_path() / "robopack-test-reach.bin";
  std::filesystem::remove(path);
  bool cached = true;
  const ReachabilityMap a = ReachabilityMap::load_or_compute(default_cell(), small_grid(), path, &cached);
  EXPECT_FALSE(cached);
  const ReachabilityMap b = ReachabilityMap::load_or_compute(default_cell(), small_grid(), path, &cached);
  EXPECT_TRUE(cached);
  for (double x = 0.3; x < 1.5; x += 0.05) EXPECT_EQ(a.query({x, 0.01, 0.01}), b.query({x, 0.01, 0.01}));
  // A different grid does not reuse the file.
  ReachabilityGrid g = small_grid();
  g.theta_steps = 2;
  ReachabilityMap::load_or_compute(default_cell(), g, path, &cached);
  EXPECT_FALSE(cached);
  std::filesystem::remove(path);
  g.resolution = 0;
  EXPECT_THROW(ReachabilityMap::compute(default_cell(), g), Error);
}

TEST(Reachability, AnUnwritableCacheStillGivesTheMap) {
  // The cache's folder cannot be made (its parent is a regular file): the map is computed
  // and returned all the same, and nothing is left behind.
  const auto file = std::filesystem::temp_directory_path() / ("robopack-test-reach-file-" + std::to_string(::getpid()));
  { std::ofstream(file) << "not a folder"; }
  const auto path = file / "reach.bin";
  bool cached = true;
  const ReachabilityMap a = ReachabilityMap::load_or_compute(default_cell(), small_grid(), path, &cached);
  EXPECT_FALSE(cached);
  EXPECT_EQ(a.query({0.6, 0.01, 0.01}), ReachabilityMap::compute(default_cell(), small_grid()).query({0.6, 0.01, 0.01}));
  EXPECT_GT(a.reachable_fraction(), 0.0);
  std::filesystem::remove(file);
}

TEST(Reachability, AFileThatIsNotACacheIsNotOverwritten) {
  const auto path = std::filesystem::temp_directory_path() / ("robopack-test-not-a-cache-" + std::to_string(::getpid()));
  { std::ofstream(path) << "the user's notes, not a reachability map\n"; }
  try {
    ReachabilityMap::load_or_compute(default_cell(), small_grid(), path);
    ADD_FAILURE() << "a foreign file was taken for a cache";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a robopack reachability map"), std::string::npos) << e.what();
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "the user's notes, not a reachability map");
  std::filesystem::remove(path);
}

TEST(Reachability, ACorruptedCacheIsComputedAnewWithAWarning) {
  const auto path = std::filesystem::temp_directory_path() / ("robopack-test-corrupt-" + std::to_string(::getpid()));
  std::filesystem::remove(path);
  const ReachabilityMap a = ReachabilityMap::load_or_compute(default_cell(), small_grid(), path);
  // Cut the map short (a crash while writing, a full disk): same magic and key, missing cells.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);
  bool cached = true;
  std::string warning;
  const ReachabilityMap b = ReachabilityMap::load_or_compute(default_cell(), small_grid(), path, &cached, &warning);
  EXPECT_FALSE(cached);
  EXPECT_NE(warning.find("corrupted"), std::string::npos) << warning;
  EXPECT_EQ(a.query({0.6, 0.01, 0.01}), b.query({0.6, 0.01, 0.01}));
  // Now whole again: read from the cache, no warning.
  warning.clear();
  ReachabilityMap::load_or_compute(default_cell(), small_grid(), path, &cached, &warning);
  EXPECT_TRUE(cached);
  EXPECT_TRUE(warning.empty()) << warning;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace robopack::motion
