#include "renderer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <GL/osmesa.h>

namespace domo::sim::detail {

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // the OSMesa window buffer (RGBA)
  mjvScene scn;
  mjrContext con;
  mjvOption opt;
  mjvCamera cam;
  bool scene_made = false, context_made = false;
};

Renderer::Renderer(const mjModel* m, bool shadows) : gl_(std::make_unique<Gl>()) {
  width_ = m->vis.global.offwidth;
  height_ = m->vis.global.offheight;
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!gl_->ctx) throw std::runtime_error("domo::sim: OSMesaCreateContextExt failed (no offscreen OpenGL)");
  // The window buffer only needs to exist; MuJoCo renders into its own offscreen framebuffer.
  gl_->buffer.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4u, 0);
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    OSMesaDestroyContext(gl_->ctx);
    gl_->ctx = nullptr;
    throw std::runtime_error("domo::sim: OSMesaMakeCurrent failed");
  }
  mjv_defaultScene(&gl_->scn);
  mjv_defaultOption(&gl_->opt);
  mjv_defaultCamera(&gl_->cam);
  mjr_defaultContext(&gl_->con);
  mjv_makeScene(m, &gl_->scn, 4000);
  gl_->scene_made = true;
  mjr_makeContext(m, &gl_->con, mjFONTSCALE_100);
  gl_->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->con);
  if (gl_->con.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("domo::sim: the MuJoCo offscreen framebuffer is not available");
  }
  gl_->scn.flags[mjRND_SHADOW] = shadows ? 1 : 0;
  gl_->scn.flags[mjRND_SKYBOX] = 0;
  gl_->scn.flags[mjRND_REFLECTION] = 0;
  // Visual geoms (group 1) are drawn; sites, joints and frames are not.
  gl_->cam.type = mjCAMERA_FIXED;
  row_.resize(static_cast<std::size_t>(width_) * 3u);
}

Renderer::~Renderer() {
  if (!gl_) return;
  if (gl_->ctx) makeCurrent();
  if (gl_->context_made) mjr_freeContext(&gl_->con);
  if (gl_->scene_made) mjv_freeScene(&gl_->scn);
  if (gl_->ctx) OSMesaDestroyContext(gl_->ctx);
}

void Renderer::makeCurrent() noexcept {
  // Several renderers may live in one thread (e.g. tests): make this one current before each use.
  if (OSMesaGetCurrentContext() != gl_->ctx) {
    OSMesaMakeCurrent(gl_->ctx, gl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_);
    mjr_setBuffer(mjFB_OFFSCREEN, &gl_->con);
  }
}

bool Renderer::render(const mjModel* m, mjData* d, int camera, int width, int height, std::uint8_t* rgb) noexcept {
  if (width > width_ || height > height_ || width <= 0 || height <= 0) return false;
  makeCurrent();
  gl_->cam.type = mjCAMERA_FIXED;
  gl_->cam.fixedcamid = camera;
  mjv_updateScene(m, d, &gl_->opt, nullptr, &gl_->cam, mjCAT_ALL, &gl_->scn);
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &gl_->scn, &gl_->con);
  mjr_readPixels(rgb, nullptr, viewport, &gl_->con);
  // OpenGL rows are bottom-up: flip.
  const std::size_t stride = static_cast<std::size_t>(width) * 3u;
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = rgb + static_cast<std::size_t>(y) * stride;
    std::uint8_t* b = rgb + static_cast<std::size_t>(height - 1 - y) * stride;
    std::memcpy(row_.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row_.data(), stride);
  }
  return true;
}

}  // namespace domo::sim::detail
