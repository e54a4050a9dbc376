# mien::agent_serve: `mien serve`'s server. Sessions (one live agent each, the protocol of
# agent/docs/protocol.md), their snapshots, and the WebSocket transport (websocketpp over standalone
# asio, Debian's libwebsocketpp-dev + libasio-dev); snapshots in a directory or in Redis (hiredis).
find_package(nlohmann_json CONFIG REQUIRED)
find_package(websocketpp CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)  # Debian's libhiredis-dev: snapshots in Redis
mien_module(agent_serve SOURCES session.cpp session_messages.cpp session_snapshot.cpp session_live_audio.cpp live_audio.cpp json_fields.cpp server.cpp ws_transport.cpp agent_services.cpp state_store.cpp
            LIBS mien::agent mien::face_offline nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(mien_agent_serve PRIVATE PkgConfig::HIREDIS)
# websocketpp 0.8.2 does not compile as C++20: its one user is a C++17 file behind a plain header.
set_source_files_properties(ws_transport.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
target_link_libraries(mien_agent_serve PRIVATE websocketpp::websocketpp)
# The files `mien serve --web DIR` answers plain HTTP GET with.
target_sources(mien_agent_serve PRIVATE static_site.cpp)
