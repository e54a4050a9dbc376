#include "render/offscreen.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "config/error.h"

namespace mien::render {
namespace {

void requireComplete(GLuint fbo, const char* which) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", status);
    throw RuntimeError(errorText("render::OffscreenTarget", std::string(which) + " framebuffer is incomplete",
                                 "GL_FRAMEBUFFER_COMPLETE", code));
  }
}

}  // namespace

OffscreenTarget::OffscreenTarget(int width, int height, int samples) : width_(width), height_(height) {
  GLint max_size = 0, max_samples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size)
    throw InputError(errorText("render::OffscreenTarget", "image size",
                               "1.." + std::to_string(max_size) + " pixels a side",
                               std::to_string(width) + "x" + std::to_string(height)));
  if (samples < 0 || samples > max_samples)
    throw InputError(errorText("render::OffscreenTarget", "MSAA samples", "0.." + std::to_string(max_samples),
                               std::to_string(samples)));
  samples_ = samples <= 1 ? 0 : samples;

  glBindRenderbuffer(GL_RENDERBUFFER, colour_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  requireComplete(draw_fbo_.id(), "draw");
  if (samples_ > 0) {
    glBindRenderbuffer(GL_RENDERBUFFER, resolved_colour_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolved_colour_.id());
    requireComplete(resolve_fbo_.id(), "resolve");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  checkGl("OffscreenTarget");
}

void OffscreenTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_.id());
  glViewport(0, 0, width_, height_);
}

bool OffscreenTarget::readRgba(std::span<std::uint8_t> out) const {
  if (out.size() != byteSize()) return false;
  GLuint source = draw_fbo_.id();
  if (samples_ > 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_.id());
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    source = resolve_fbo_.id();
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, source);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, out.data());
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_.id());
  return true;
}

RgbaImage OffscreenTarget::readImage() const {
  RgbaImage image{width_, height_, std::vector<std::uint8_t>(byteSize())};
  std::vector<std::uint8_t> bottom_up(byteSize());
  readRgba(bottom_up);
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(image.pixels.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  return image;
}

RgbaImage readWindowImage(glm::ivec2 size) {
  const int width = std::max(size.x, 0), height = std::max(size.y, 0);
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(height));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  RgbaImage image{width, height, std::vector<std::uint8_t>(bottom_up.size())};
  for (int y = 0; y < height; ++y)
    std::memcpy(image.pixels.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  return image;
}

}  // namespace mien::render
