# The `mien` executable: one file per command group. Only this target links CLI11, the offline
# face builders and the renderer.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
add_executable(mien main.cpp commands.cpp config_kinds.cpp config.cpp fap.cpp face.cpp render.cpp speech.cpp
               emotion.cpp behave.cpp script.cpp say.cpp view.cpp serve.cpp capture.cpp played_face.cpp)
target_link_libraries(mien PRIVATE mien::agent mien::agent_serve mien::face_offline mien::render CLI11::CLI11
                                   nlohmann_json::nlohmann_json)
# The executable sits at the top of the build tree: build/<preset>/mien.
set_target_properties(mien PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
