# mien::agent: the agent's run time. Non-verbal behaviour, layer mixing and the one timeline to
# MPEG-4 FAP frames, the compact FAP stream, the dialogue-mark language, dialogue scripts and the
# live agent that joins emotion and speech. No CLI, no renderer, no network.
mien_module(agent SOURCES behaviour.cpp layers.cpp timeline.cpp fap_stream.cpp marks.cpp script.cpp
            emotion_port.cpp live_agent.cpp speech_playback.cpp
            LIBS mien::config mien::face mien::emotion mien::speech)
# GCC 12 with -fsanitize=address reports -Wmaybe-uninitialized falsely inside std::regex's
# std::function members (GCC documents that sanitizers can cause such false positives); script.h uses std::regex.
if(MIEN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mien_agent PUBLIC -Wno-maybe-uninitialized)
endif()

add_subdirectory(serve)
add_subdirectory(cli)
