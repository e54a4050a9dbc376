# What the WebAssembly build (the wasm preset, Emscripten's toolchain) sets up before the modules.
#
# GLM: the host's headers, through a folder holding only a `glm` link to them. Adding the host's
# /usr/include instead would put glibc's headers in front of Emscripten's libc. The glm::glm target
# that face/CMakeLists.txt finds is defined here (glm_DIR), since the toolchain searches packages in
# Emscripten's sysroot only.
#
# Exceptions: WebAssembly exception handling (-fwasm-exceptions, in Chromium and Node.js 20), so the
# loaders' InputError reaches web/face_wasm.cpp, which turns it into an error message for JavaScript.
# The frame loop throws nothing, and wasm exceptions cost nothing where none is thrown.
find_path(MIEN_GLM_INCLUDE_DIR glm/glm.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH REQUIRED)
set(mien_glm_shim ${CMAKE_BINARY_DIR}/glm-include)
file(MAKE_DIRECTORY ${mien_glm_shim})
file(CREATE_LINK ${MIEN_GLM_INCLUDE_DIR}/glm ${mien_glm_shim}/glm SYMBOLIC)
file(WRITE ${CMAKE_BINARY_DIR}/glm-config/glmConfig.cmake
     "if(NOT TARGET glm::glm)\n"
     "  add_library(glm::glm INTERFACE IMPORTED)\n"
     "  set_target_properties(glm::glm PROPERTIES INTERFACE_INCLUDE_DIRECTORIES \"${mien_glm_shim}\")\n"
     "endif()\n")
set(glm_DIR ${CMAKE_BINARY_DIR}/glm-config CACHE PATH "GLM for the WebAssembly build (web/emscripten.cmake)" FORCE)

add_compile_options(-fwasm-exceptions)
add_link_options(-fwasm-exceptions)

# What this libc++ lacks (web/wasm_libcxx.h).
add_compile_options("SHELL:-include ${PROJECT_SOURCE_DIR}/web/wasm_libcxx.h")
# SIMD: WebAssembly's 128-bit SIMD (in Chromium since 91 and Node.js since 16.4), with Emscripten's
# SSE2 headers on top (-msse2 defines __SSE2__), so the deformer runs its SSE2 kernels, which give
# the same bits as its scalar code (face/deformer.h); web/test/face_parity.mjs checks the bits.
add_compile_options(-msimd128 -msse2)
