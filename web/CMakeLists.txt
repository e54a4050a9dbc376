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

