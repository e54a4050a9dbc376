// An offscreen colour + depth target with optional multisampling, and RGBA readback.
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec2.hpp>

#include "render/gl.h"
#include "render/image.h"

namespace mien::render {

class OffscreenTarget {
 public:
  // `samples` 0 or 1 means no multisampling; llvmpipe supports at most 4 (GL_MAX_SAMPLES).
  // Needs a current context. Throws InputError for a bad size or sample count (naming the limit)
  // and RuntimeError when the framebuffer is incomplete.
  OffscreenTarget(int width, int height, int samples);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  std::size_t byteSize() const { return static_cast<std::size_t>(width_) * height_ * 4; }

  // Binds the target for drawing and sets the viewport to it.
  void bind() const;
  // Resolves multisampling and reads the pixels as RGBA8, bottom row first (GL order: give ffmpeg
  // `-vf vflip`). Returns false, reading nothing, when out.size() != byteSize(). Allocates nothing.
  bool readRgba(std::span<std::uint8_t> out) const;
  // The same as an image, top row first.
  RgbaImage readImage() const;

 private:
  int width_ = 0, height_ = 0, samples_ = 0;
  Framebuffer draw_fbo_, resolve_fbo_;
  Renderbuffer colour_, depth_, resolved_colour_;
};

// Reads the bound window's back buffer (framebuffer 0) over `size` pixels, top row first: what
// the next swapBuffers() will show. Needs a current window context.
RgbaImage readWindowImage(glm::ivec2 size);

}  // namespace mien::render
