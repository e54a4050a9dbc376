// Where GL calls go: an OpenGL 3.3 core context behind one interface, so the renderer does not
// care whether it draws offscreen or into a window.
//
//   HeadlessContext  EGL with EGL_PLATFORM_SURFACELESS_MESA: no X server, no window, no surface;
//                    the renderer draws into its own framebuffer objects. For tests, benchmarks
//                    and `mien render`.
//   GlfwWindow       an interactive window (GLFW 3.3 needs X11, e.g. Xvfb: `xvfb-run -a`).
//
// Both are move-free owners (they hand their address to C callbacks), created and destroyed on the
// same thread. Creating one makes it current.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace mien::render {

struct GlfwCallbacks;

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context current on the calling thread.
  virtual void makeCurrent() = 0;
  // The size of the default framebuffer in pixels; {0, 0} when there is none (headless).
  virtual glm::ivec2 framebufferSize() const = 0;
  // Renderer and version, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  std::string description() const;
};

// EGL surfaceless (docs/platform.md §2.1). Throws RuntimeError naming the failing EGL call and its
// error code, e.g. when Mesa's swrast driver is missing (docs/platform.md §2.2).
class HeadlessContext final : public GlContext {
 public:
  HeadlessContext();
  ~HeadlessContext() override;
  void makeCurrent() override;
  glm::ivec2 framebufferSize() const override { return {0, 0}; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

struct WindowOptions {
  int width = 800;   // pixels
  int height = 800;  // pixels
  std::string title = "mien";
  bool visible = true;
  bool vsync = true;
};

// The keys a window reports by name; typed text comes through WindowEvents::text instead.
enum class Key { kEscape, kEnter, kBackspace, kLeft, kRight, kUp, kDown };

// What the window's user reacts to. Each handler may be empty; they run inside pollEvents().
struct WindowEvents {
  std::function<void(Key)> key;                    // pressed, or held down (repeats)
  std::function<void(char32_t)> text;              // a typed Unicode code point (GLFW's char callback)
  std::function<void(double dx, double dy)> drag;  // pointer motion with the left button held, pixels
  std::function<void(double steps)> scroll;        // mouse wheel, positive away from the user
};

// A GLFW window with a 3.3 core context. Throws RuntimeError with GLFW's own message when there is
// no display ("X11: The DISPLAY environment variable is missing") or no context.
class GlfwWindow final : public GlContext {
  friend struct GlfwCallbacks;

 public:
  explicit GlfwWindow(const WindowOptions& options);
  ~GlfwWindow() override;
  void makeCurrent() override;
  glm::ivec2 framebufferSize() const override;
  // Top-left corner of the window's content area on the screen, pixels.
  glm::ivec2 position() const;

  bool shouldClose() const;
  void requestClose();
  // Binds the window's own framebuffer for drawing, with the viewport over all of it.
  void bindFramebuffer();
  void swapBuffers();
  // Processes window events (keys, resize); GLFW callbacks run inside.
  void pollEvents();
  void setEvents(WindowEvents events) { events_ = std::move(events); }
  // The events handlers, for scripted input (tests, --script-keys): the same paths as real input.
  const WindowEvents& events() const { return events_; }
  void setTitle(const std::string& title);
  GLFWwindow* handle() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  WindowEvents events_;
  bool dragging_ = false;
  double pointer_x_ = 0, pointer_y_ = 0;
};

}  // namespace mien::render
