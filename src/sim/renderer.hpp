#pragma once
// Offscreen rendering of MuJoCo cameras with OSMesa (no display; docs/sim.md, "Measured settings"): one OSMesa context,
// one mjvScene and one mjrContext per renderer; cameras are rendered one after the other. Settings
// for speed on llvmpipe: no shadows, no multisampling, low tessellation (set in the MJCF).
#include <cstdint>
#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

namespace domo::sim::detail {

class Renderer {
 public:
  /// Creates the OSMesa context and the MuJoCo render context for model m (textures are uploaded
  /// here, so fill them before). Throws std::runtime_error when OSMesa is unavailable.
  Renderer(const mjModel* m, bool shadows);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders fixed camera `camera` at width×height into rgb (width*height*3 bytes, rows top first).
  /// No allocation. Returns false if the size exceeds the offscreen buffer.
  bool render(const mjModel* m, mjData* d, int camera, int width, int height, std::uint8_t* rgb) noexcept;

  int maxWidth() const noexcept { return width_; }
  int maxHeight() const noexcept { return height_; }

 private:
  void makeCurrent() noexcept;

  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> row_;  // one row, for the vertical flip
};

}  // namespace domo::sim::detail
