#include "renderer.hpp"

#include "robopack/core/error.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace robopack::sim::detail {

namespace {

std::string egl_error(const char* what) {
  char code[32];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
  return std::string("EGL: ") + what + " failed (error " + code + ")";
}

}  // namespace

struct Renderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  int width = 0;
  int height = 0;
  mjvScene scene{};
  mjrContext gl{};
  mjvOption option{};
  bool scene_made = false;
  bool gl_made = false;

  ~Impl() {
    if (gl_made) mjr_freeContext(&gl);
    if (scene_made) mjv_freeScene(&scene);
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
      // The display is shared by the process: not terminated here.
    }
  }

  void make_egl() {
    display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) throw Error(egl_error("eglGetPlatformDisplay(surfaceless)"));
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
      display = EGL_NO_DISPLAY;
      throw Error(egl_error("eglInitialize"));
    }
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                     EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (eglChooseConfig(display, config_attribs, &config, 1, &count) != EGL_TRUE || count < 1)
      throw Error(egl_error("eglChooseConfig(pbuffer, OpenGL)"));
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    surface = eglCreatePbufferSurface(display, config, pbuffer_attribs);
    if (surface == EGL_NO_SURFACE) throw Error(egl_error("eglCreatePbufferSurface"));
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw Error(egl_error("eglBindAPI(OpenGL)"));
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) throw Error(egl_error("eglCreateContext"));
    if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) throw Error(egl_error("eglMakeCurrent"));
  }
};

Renderer::Renderer(const mjModel* model, int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width > model->vis.global.offwidth || height > model->vis.global.offheight)
    throw Error("render: " + std::to_string(width) + "x" + std::to_string(height) +
                " px exceeds the model's off-screen buffer");
  impl_->width = width;
  impl_->height = height;
  impl_->make_egl();
  mjv_defaultOption(&impl_->option);
  mjv_defaultScene(&impl_->scene);
  mjv_makeScene(model, &impl_->scene, 2000);
  impl_->scene_made = true;
  mjr_defaultContext(&impl_->gl);
  mjr_makeContext(model, &impl_->gl, mjFONTSCALE_100);  // needs the current context made above
  impl_->gl_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->gl);
  if (impl_->gl.currentBuffer != mjFB_OFFSCREEN) throw Error("MuJoCo: off-screen rendering is not supported");
}

Renderer::~Renderer() = default;

Image Renderer::render(const mjModel* model, mjData* data, const View& view) {
  Impl& r = *impl_;
  if (eglGetCurrentContext() != r.context && eglMakeCurrent(r.display, r.surface, r.surface, r.context) != EGL_TRUE)
    throw Error(egl_error("eglMakeCurrent"));
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.azimuth = view.azimuth;
  camera.elevation = view.elevation;
  camera.distance = view.distance;
  for (int k = 0; k < 3; ++k) camera.lookat[k] = view.lookat[k];
  mjv_updateScene(model, data, &r.option, nullptr, &camera, mjCAT_ALL, &r.scene);
  const mjrRect viewport{0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.gl);

  Image image;
  image.name = view.name;
  image.width = r.width;
  image.height = r.height;
  const std::size_t row = static_cast<std::size_t>(r.width) * 3;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(r.height));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.gl);
  image.rgb.resize(bottom_up.size());
  for (int y = 0; y < r.height; ++y)
    std::memcpy(image.rgb.data() + row * static_cast<std::size_t>(y),
                bottom_up.data() + row * static_cast<std::size_t>(r.height - 1 - y), row);
  return image;
}

}  // namespace robopack::sim::detail
