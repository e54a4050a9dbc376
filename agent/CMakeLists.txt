# mien::agent: the agent's run time. Non-verbal behaviour, layer mixing and the one timeline to
# MPEG-4 FAP frames, the compact FAP stream, the dialogue-mark language, dialogue scripts and the
# live agent that joins emotion and speech. No CLI, no renderer, no network.
mien_module(agent SOURCES behaviour.cpp layers.cpp timeline.cpp fap_stream.cpp marks.cpp script.cpp script_runner.cpp
            emotion_port.cpp live_agent.cpp speech_playback.cpp
            LIBS mien::config mien::face mien::emotion mien::speech)
# Dialogue-script triggers: RE2 (Debian's libre2-dev), linear-time matching that does not recurse.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2)
target_link_libraries(mien_agent PRIVATE PkgConfig::RE2)

add_subdirectory(serve)
add_subdirectory(cli)
