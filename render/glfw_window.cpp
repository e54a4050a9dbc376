#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>

#include "config/error.h"
#include "render/gl.h"
#include "render/gl_context.h"

namespace mien::render {
namespace {

// GLFW reports errors through a callback; keep the last one for the exception text.
thread_local std::string last_glfw_error;

void recordGlfwError(int code, const char* description) {
  last_glfw_error = std::string(description ? description : "unknown") + " (" + std::to_string(code) + ")";
}

[[noreturn]] void failGlfw(const char* what) {
  throw RuntimeError(
      errorText("render::GlfwWindow", what, "a display and an OpenGL 3.3 core context",
                last_glfw_error.empty() ? std::string("no GLFW error text") : last_glfw_error));
}

}  // namespace

// GLFW's C callbacks find the window through its user pointer.
struct GlfwCallbacks {
  static GlfwWindow& of(GLFWwindow* window) {
    return *static_cast<GlfwWindow*>(glfwGetWindowUserPointer(window));
  }
  static void key(GLFWwindow* handle, int key, int, int action, int) {
    if (action == GLFW_RELEASE) return;
    const WindowEvents& events = of(handle).events_;
    if (!events.key) return;
    switch (key) {
      case GLFW_KEY_ESCAPE:
        events.key(Key::kEscape);
        break;
      case GLFW_KEY_ENTER:
      case GLFW_KEY_KP_ENTER:
        events.key(Key::kEnter);
        break;
      case GLFW_KEY_BACKSPACE:
        events.key(Key::kBackspace);
        break;
      case GLFW_KEY_LEFT:
        events.key(Key::kLeft);
        break;
      case GLFW_KEY_RIGHT:
        events.key(Key::kRight);
        break;
      case GLFW_KEY_UP:
        events.key(Key::kUp);
        break;
      case GLFW_KEY_DOWN:
        events.key(Key::kDown);
        break;
      default:
        break;
    }
  }
  static void character(GLFWwindow* handle, unsigned int codepoint) {
    const WindowEvents& events = of(handle).events_;
    if (events.text) events.text(static_cast<char32_t>(codepoint));
  }
  static void button(GLFWwindow* handle, int button, int action, int) {
    GlfwWindow& window = of(handle);
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    window.dragging_ = action == GLFW_PRESS;
    glfwGetCursorPos(handle, &window.pointer_x_, &window.pointer_y_);
  }
  static void cursor(GLFWwindow* handle, double x, double y) {
    GlfwWindow& window = of(handle);
    if (window.dragging_ && window.events_.drag)
      window.events_.drag(x - window.pointer_x_, y - window.pointer_y_);
    window.pointer_x_ = x;
    window.pointer_y_ = y;
  }
  static void scroll(GLFWwindow* handle, double, double steps) {
    const WindowEvents& events = of(handle).events_;
    if (events.scroll) events.scroll(steps);
  }
};

GlfwWindow::GlfwWindow(const WindowOptions& options) {
  tuneAllocatorForSoftwareGl();
  last_glfw_error.clear();
  glfwSetErrorCallback(recordGlfwError);
  if (!glfwInit()) failGlfw("glfwInit failed");
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    failGlfw("glfwCreateWindow failed");
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, GlfwCallbacks::key);
  glfwSetCharCallback(window_, GlfwCallbacks::character);
  glfwSetMouseButtonCallback(window_, GlfwCallbacks::button);
  glfwSetCursorPosCallback(window_, GlfwCallbacks::cursor);
  glfwSetScrollCallback(window_, GlfwCallbacks::scroll);
  makeCurrent();
  glfwSwapInterval(options.vsync ? 1 : 0);
}

GlfwWindow::~GlfwWindow() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::makeCurrent() {
  glfwMakeContextCurrent(window_);
}

glm::ivec2 GlfwWindow::framebufferSize() const {
  glm::ivec2 size{0, 0};
  glfwGetFramebufferSize(window_, &size.x, &size.y);
  return size;
}

glm::ivec2 GlfwWindow::position() const {
  glm::ivec2 at{0, 0};
  glfwGetWindowPos(window_, &at.x, &at.y);
  return at;
}

bool GlfwWindow::shouldClose() const {
  return glfwWindowShouldClose(window_) != 0;
}
void GlfwWindow::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void GlfwWindow::bindFramebuffer() {
  const glm::ivec2 size = framebufferSize();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, size.x, size.y);
}
void GlfwWindow::swapBuffers() {
  glfwSwapBuffers(window_);
}
void GlfwWindow::pollEvents() {
  glfwPollEvents();
}
void GlfwWindow::setTitle(const std::string& title) {
  glfwSetWindowTitle(window_, title.c_str());
}

}  // namespace mien::render
