# mien::render: the OpenGL view of a face, offscreen (EGL surfaceless, no X server) or in a GLFW
# window, and headless video with sound through ffmpeg. GL, EGL and GLFW appear nowhere else.
#
# Targets and link order follow docs/platform.md §4: GLVND's libOpenGL dispatches
# gl* calls to whichever context is current, EGL's or GLFW's (GLX), so one library serves both.
find_package(glm CONFIG REQUIRED)
find_package(glfw3 3.3 CONFIG REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# Sound for the live view (`mien view`): ALSA, Debian's libasound2-dev.
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)

mien_module(render
  SOURCES gl.cpp egl_context.cpp glfw_window.cpp image.cpp camera.cpp face_renderer.cpp offscreen.cpp video.cpp audio_output.cpp
  LIBS mien::face mien::errors glm::glm)
target_link_libraries(mien_render PRIVATE OpenGL::OpenGL OpenGL::EGL glfw PkgConfig::STB PkgConfig::ALSA)
