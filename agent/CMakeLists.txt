# mien::agent wires the modules together: the timeline, the protocol and the `mien` CLI.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
mien_module(agent SOURCES config_kinds.cpp cli.cpp cli_config.cpp cli_fap.cpp
            LIBS mien::config mien::face CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(mien main.cpp)
target_link_libraries(mien PRIVATE mien::agent)
# The executable sits at the top of the build tree: build/<preset>/mien.
set_target_properties(mien PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# One block per module the agent wires in; each adds its CLI file and its library.
target_sources(mien_agent PRIVATE cli_face.cpp)
target_link_libraries(mien_agent PUBLIC mien::face_build)
target_sources(mien_agent PRIVATE cli_render.cpp)
target_link_libraries(mien_agent PUBLIC mien::render)
target_sources(mien_agent PRIVATE cli_speech.cpp)
target_link_libraries(mien_agent PUBLIC mien::speech)
target_sources(mien_agent PRIVATE cli_emotion.cpp)
target_link_libraries(mien_agent PUBLIC mien::emotion)
# Behaviour, layer mixing, the timeline, the compact FAP stream, dialogue scripts.
target_sources(mien_agent PRIVATE layers.cpp behaviour.cpp timeline.cpp fap_stream.cpp script.cpp cli_agent.cpp)
# The live agent (emotion + speech + timeline) and the main job, `mien say`, which need every module.
target_sources(mien_agent PRIVATE live_agent.cpp cli_say.cpp cli_script.cpp emotion_port.cpp)
# `mien view`: the agent live in a window with sound (window and audio output in render/).
target_sources(mien_agent PRIVATE cli_view.cpp)
# `mien serve`: WebSocket server (websocketpp over standalone asio, Debian libwebsocketpp-dev + libasio-dev).
find_package(websocketpp CONFIG REQUIRED)
find_package(Threads REQUIRED)
target_sources(mien_agent PRIVATE session.cpp server.cpp ws_transport.cpp agent_services.cpp)
# websocketpp 0.8.2 does not compile as C++20: its one user is a C++17 file behind a plain header.
set_source_files_properties(ws_transport.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_link_libraries(mien_agent PRIVATE websocketpp::websocketpp)
target_link_libraries(mien_agent PUBLIC Threads::Threads)
# GCC 12 with -fsanitize=address reports -Wmaybe-uninitialized falsely inside std::regex's
# std::function members (GCC documents that sanitizers can cause such false positives); script.h uses std::regex.
if(MIEN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mien_agent PUBLIC -Wno-maybe-uninitialized)
endif()
