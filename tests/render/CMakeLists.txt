# render: the OpenGL renderer (EGL surfaceless, no X server), video through ffmpeg, and the GLFW
# window under Xvfb. Mesa leaks a little in every GL test (docs/platform.md §2.4), so LeakSanitizer
# is off for them; ASan's other checks stay on. render_test replaces operator new to count
# allocations, and Mesa's LLVM JIT then frees with free() what ASan saw it allocate with new: the
# alloc/dealloc pairing check is off for that reason, not for mien's code.
mien_test(render_test render SOURCES render_test.cpp ../support/allocation_counter.cpp LIBS mien::render mien::face_offline)
if(TARGET render_test)
  target_compile_definitions(render_test PRIVATE MIEN_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  set_tests_properties(render_test PROPERTIES ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
mien_test(render_video_test render SOURCES video_test.cpp LIBS mien::render)
if(TARGET render_video_test)
  set_tests_properties(render_video_test PROPERTIES ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
mien_benchmark(render_bench render SOURCES render_bench.cpp LIBS mien::render mien::face_offline)
if(TARGET render_bench)
  target_compile_definitions(render_bench PRIVATE MIEN_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  add_dependencies(render_bench mien)  # BM_SayToMp4 runs the main job
  set_tests_properties(render_bench PROPERTIES ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
find_package(nlohmann_json CONFIG REQUIRED)
mien_test(render_cli_test render SOURCES cli_render_test.cpp LIBS nlohmann_json::nlohmann_json)
if(TARGET render_cli_test)
  add_dependencies(render_cli_test mien)
  set_tests_properties(render_cli_test PROPERTIES ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
# Morph-target faces through the executable: export, render, say (tinygltf edits one GLB).
find_package(TinyGLTF CONFIG REQUIRED)
mien_test(render_morph_cli_test render SOURCES cli_morph_test.cpp LIBS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
if(TARGET render_morph_cli_test)
  add_dependencies(render_morph_cli_test mien)
  set_tests_properties(render_morph_cli_test PROPERTIES ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
# The window test needs an X server: xvfb-run -a picks a free display number (docs/platform.md §2.3).
find_program(MIEN_XVFB_RUN xvfb-run)
if(MIEN_BUILD_TESTS)
  add_executable(render_window_test window_test.cpp)
  target_link_libraries(render_window_test PRIVATE mien_test_support mien::render)
  if(MIEN_XVFB_RUN)
    add_test(NAME render_window_test COMMAND ${MIEN_XVFB_RUN} -a -s "-screen 0 640x480x24"
             $<TARGET_FILE:render_window_test> --gtest_brief=1)
  else()
    add_test(NAME render_window_test COMMAND render_window_test --gtest_brief=1)
  endif()
  set_tests_properties(render_window_test PROPERTIES LABELS render
                       ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
# `mien view` under Xvfb: the real executable, its window, scripted keys and the audio fallback.
if(MIEN_BUILD_TESTS)
  add_executable(render_view_test cli_view_test.cpp)
  target_link_libraries(render_view_test PRIVATE mien_test_support mien::render nlohmann_json::nlohmann_json)
  add_dependencies(render_view_test mien)
  if(MIEN_XVFB_RUN)
    add_test(NAME render_view_test COMMAND ${MIEN_XVFB_RUN} -a -s "-screen 0 640x480x24"
             $<TARGET_FILE:render_view_test> --gtest_brief=1)
  else()
    add_test(NAME render_view_test COMMAND render_view_test --gtest_brief=1)
  endif()
  set_tests_properties(render_view_test PROPERTIES LABELS render
                       ENVIRONMENT "${mien_test_environment};ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0")
endif()
