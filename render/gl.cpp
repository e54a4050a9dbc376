#include "render/gl.h"

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config/error.h"

namespace mien::render {
namespace {

std::string shaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
  if (length > 0) glGetShaderInfoLog(shader, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

GLuint compile(std::string_view name, GLenum type, std::string_view source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = shaderLog(shader);
    glDeleteShader(shader);
    throw RuntimeError(errorText("render::Program", std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                                        " shader of " + std::string(name) + " does not compile",
                                 "valid GLSL 3.30", log));
  }
  return shader;
}

}  // namespace

Program::Program(std::string_view name, std::string_view vertex_source, std::string_view fragment_source) {
  const GLuint vertex = compile(name, GL_VERTEX_SHADER, vertex_source);
  GLuint fragment = 0;
  try {
    fragment = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  } catch (...) {
    glDeleteShader(vertex);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vertex);
  glAttachShader(id_, fragment);
  glLinkProgram(id_);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
    if (length > 0) glGetProgramInfoLog(id_, length, nullptr, log.data());
    glDeleteProgram(id_);
    id_ = 0;
    throw RuntimeError(
        errorText("render::Program", "program " + std::string(name) + " does not link", "linkable shaders", log));
  }
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Program& Program::operator=(Program&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteProgram(id_);
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

GLint Program::uniform(const char* name) const {
  const GLint location = glGetUniformLocation(id_, name);
  if (location < 0)
    throw RuntimeError(errorText("render::Program::uniform", "no active uniform " + quote(name),
                                 "a uniform the shader uses", "none"));
  return location;
}

void checkGl(std::string_view where) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", error);
  throw RuntimeError(errorText("render::" + std::string(where), "OpenGL error", "GL_NO_ERROR", code));
}

void tuneAllocatorForSoftwareGl() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    // llvmpipe bins triangles on the calling thread and rasterises on LP_NUM_THREADS threads, one
    // per core by default. Twice that overlaps the two better (render_bench BM_HeadlessFrame with
    // and without LP_NUM_THREADS set: docs/performance.md). The pixels do not change with it; the
    // user's setting wins.
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    setenv("LP_NUM_THREADS", std::to_string(std::min(2 * cores, 16u)).c_str(), /*overwrite=*/0);
  });
}

std::string describeCurrentContext() {
  const auto text = [](GLenum name) {
    const auto* value = reinterpret_cast<const char*>(glGetString(name));
    return std::string(value ? value : "(none)");
  };
  return text(GL_RENDERER) + ", " + text(GL_VERSION);
}

}  // namespace mien::render
