#pragma once
/// @file
/// Internal: headless off-screen rendering of a MuJoCo scene. Creates its own OpenGL
/// context with EGL on Mesa's surfaceless platform (a pbuffer, software llvmpipe on these
/// machines) and makes it current before mjr_makeContext, which would otherwise print,
/// wait for Enter and exit.

#include "robopack/sim/verify.hpp"

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace robopack::sim::detail {

/// A viewpoint: MuJoCo free camera around `lookat`.
struct View {
  std::string name;         ///< Picture name.
  double azimuth = 0.0;     ///< [deg], MuJoCo convention.
  double elevation = 0.0;   ///< [deg], negative: looking down.
  double distance = 1.0;    ///< [m]
  Vec3 lookat = Vec3::Zero();  ///< World point looked at [m].
};

/// Renders pictures of one model. Not copyable; one per thread.
class Renderer {
 public:
  /// Throws robopack::Error if no EGL display or GL context can be made.
  Renderer(const mjModel* model, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The current state of `data` seen from `view`.
  Image render(const mjModel* model, mjData* data, const View& view);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robopack::sim::detail
