// OpenGL 3.3 core for mien: the GL headers and move-only owners of GL objects.
//
// Mesa exports every core entry point, so no loader is needed (docs/platform.md §2). Every
// object here must be created and destroyed while a context is current; the owners are meant to
// live inside a renderer that is destroyed before its context.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>
#include <string_view>
#include <utility>

namespace mien::render {

// A move-only GL name with its deleter: Buffer, VertexArray, Framebuffer, Renderbuffer, Texture.
template <void (*Create)(GLuint*), void (*Destroy)(GLuint)>
class GlName {
 public:
  GlName() { Create(&id_); }
  ~GlName() {
    if (id_) Destroy(id_);
  }
  GlName(GlName&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  GlName& operator=(GlName&& other) noexcept {
    if (this != &other) {
      if (id_) Destroy(id_);
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

namespace detail {
inline void createBuffer(GLuint* id) {
  glGenBuffers(1, id);
}
inline void deleteBuffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
inline void createVertexArray(GLuint* id) {
  glGenVertexArrays(1, id);
}
inline void deleteVertexArray(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
inline void createFramebuffer(GLuint* id) {
  glGenFramebuffers(1, id);
}
inline void deleteFramebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
inline void createRenderbuffer(GLuint* id) {
  glGenRenderbuffers(1, id);
}
inline void deleteRenderbuffer(GLuint id) {
  glDeleteRenderbuffers(1, &id);
}
inline void createTexture(GLuint* id) {
  glGenTextures(1, id);
}
inline void deleteTexture(GLuint id) {
  glDeleteTextures(1, &id);
}
}  // namespace detail

using Buffer = GlName<detail::createBuffer, detail::deleteBuffer>;
using VertexArray = GlName<detail::createVertexArray, detail::deleteVertexArray>;
using Framebuffer = GlName<detail::createFramebuffer, detail::deleteFramebuffer>;
using Renderbuffer = GlName<detail::createRenderbuffer, detail::deleteRenderbuffer>;
using Texture = GlName<detail::createTexture, detail::deleteTexture>;

// A linked GLSL program, move-only.
class Program {
 public:
  // Compiles and links; throws RuntimeError with the driver's log, naming `name`.
  Program(std::string_view name, std::string_view vertex_source, std::string_view fragment_source);
  ~Program();
  Program(Program&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Program& operator=(Program&& other) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  GLuint id() const { return id_; }
  // The location of uniform `name`; throws RuntimeError when the program has none (a typo in a
  // uniform name must not fail silently).
  GLint uniform(const char* name) const;

 private:
  GLuint id_ = 0;
};

// Throws RuntimeError("render::<where>(): OpenGL error, expected GL_NO_ERROR but got 0x...") when
// glGetError() reports one. For load-time code only.
void checkGl(std::string_view where);

// Tunes glibc's malloc for llvmpipe, once per process: llvmpipe's draw module mallocs and frees
// vertex buffers of a few hundred KB on every draw call, and with glibc's defaults each becomes an
// mmap/munmap pair or a heap trim whose page faults cost more main-thread CPU than the frame's
// drawing (docs/performance.md). Raising the mmap and trim thresholds keeps that memory in the heap. Also
// sets LP_NUM_THREADS, unless the user has, to twice the cores (see gl.cpp). Called by both contexts before
// Mesa starts.
void tuneAllocatorForSoftwareGl();

// "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6" for the current context.
std::string describeCurrentContext();

}  // namespace mien::render
