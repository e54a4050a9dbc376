# web/: mien's face in the browser (web/README.md).
#
# The glue (face_wasm.cpp, the face-mesh file and agent/fap_stream.cpp, the FAP stream decoder) is
# built twice from the same sources: into web/mien_face.{mjs,wasm} by the wasm preset, and into the
# native mien_web_tool, which packs faces for it and times the same code natively.
set(mien_web_glue face_wasm.cpp face_mesh_file.cpp ${PROJECT_SOURCE_DIR}/agent/fap_stream.cpp)

if(EMSCRIPTEN)
  # An ES module exporting createMienFaceModule(); the C interface of face_wasm.h, memory that grows
  # while faces load (the views of web/mien-face.js renew then), no file system, no threads.
  # ENVIRONMENT=web: Emscripten 3.1's Node.js loader uses __dirname, which an ES module lacks; Node.js
  # runs the web build when given the bytes (createMienFaceModule({wasmBinary})).
  add_executable(mien_face_wasm ${mien_web_glue})
  target_link_libraries(mien_face_wasm PRIVATE mien::face)
  set_target_properties(mien_face_wasm PROPERTIES OUTPUT_NAME mien_face SUFFIX .mjs)
  target_link_options(mien_face_wasm PRIVATE -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMienFaceModule
    -sENVIRONMENT=web -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0
    "-sEXPORTED_FUNCTIONS=['_malloc','_free']" "-sEXPORTED_RUNTIME_METHODS=['UTF8ToString']")
  return()
endif()

add_executable(mien_web_tool web_tool.cpp ${mien_web_glue})
target_link_libraries(mien_web_tool PRIVATE mien::face mien::face_offline)
if(MIEN_BUILD_TESTS)  # mien_test comes from tests/, which the fuzz preset does not build
  mien_test(web_face_mesh_test web SOURCES test/face_mesh_file_test.cpp face_mesh_file.cpp LIBS mien::face_offline)
endif()

# The browser tests: web/test/face_parity.mjs (the wasm build, the wasm preset's build/wasm/web/,
# against this build, in Node.js and headless Chromium), web/test/serve_site.mjs (`mien serve
# --web` and the demo page in Chromium) and the three below. Registered when the tools are here; under
# CI (the CI environment variable) a missing tool registers a test that fails and says which.
if(MIEN_BUILD_TESTS)
  set(MIEN_WASM_DIR "${PROJECT_SOURCE_DIR}/build/wasm/web" CACHE PATH "The wasm preset's web/ output, for the web tests")
  find_program(MIEN_NODE node)
  find_program(MIEN_CHROMIUM chromium)
  set(missing "")
  if(NOT MIEN_NODE)
    list(APPEND missing "node (.ci/setup-web)")
  endif()
  if(NOT MIEN_CHROMIUM)
    list(APPEND missing "chromium (.ci/setup-web)")
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/puppeteer-core)
    list(APPEND missing "web/node_modules/puppeteer-core (.ci/setup-web)")
  endif()
  if(NOT missing)
    add_test(NAME web_face_parity
             COMMAND ${MIEN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/face_parity.mjs --mien $<TARGET_FILE:mien>
                     --tool $<TARGET_FILE:mien_web_tool> --wasm-dir ${MIEN_WASM_DIR} --data ${MIEN_SHARED_DATA}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/face_parity --chromium ${MIEN_CHROMIUM})
    # 77: the shared data (Crystal TTVS) is absent, as the other data tests skip.
    set_tests_properties(web_face_parity PROPERTIES LABELS web SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON)
    add_test(NAME web_serve_site
             COMMAND ${MIEN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/serve_site.mjs --mien $<TARGET_FILE:mien>
                     --tool $<TARGET_FILE:mien_web_tool> --wasm-dir ${MIEN_WASM_DIR}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/serve_site --chromium ${MIEN_CHROMIUM})
    set_tests_properties(web_serve_site PROPERTIES LABELS web TIMEOUT 300 RUN_SERIAL ON)
    # web/test/audio_sync.mjs (sound, lips on the audio clock, a stalled stream),
    # web/test/session_page.mjs (errors, resumed sessions, the demo page's controls and viewports) and
    # web/test/render_parity.mjs (the page's renderer against `mien render`, pixel by pixel).
    foreach(test audio_sync session_page render_parity)
      add_test(NAME web_${test}
               COMMAND ${MIEN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/${test}.mjs --mien $<TARGET_FILE:mien>
                       --tool $<TARGET_FILE:mien_web_tool> --wasm-dir ${MIEN_WASM_DIR}
                       --work ${CMAKE_CURRENT_BINARY_DIR}/${test} --chromium ${MIEN_CHROMIUM})
      set_tests_properties(web_${test} PROPERTIES LABELS web TIMEOUT 300 RUN_SERIAL ON)
    endforeach()
  elseif(DEFINED ENV{CI})
    string(JOIN ", " missing_text ${missing})
    add_test(NAME web_tools COMMAND sh -c "echo 'web tests: tools, expected node, chromium and puppeteer-core but got ${missing_text} missing' >&2; exit 1")
    set_tests_properties(web_tools PROPERTIES LABELS web)
  else()
    message(STATUS "web tests off: missing ${missing}")
  endif()
endif()
