// `mien serve`: the WebSocket / JSON-lines server for chatbot front-ends (agent/docs/protocol.md);
// registers the serve config kind.
#include <malloc.h>

#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/serve/agent_services.h"
#include "agent/serve/server.h"
#include "agent/timeline.h"
#include "config/schema.h"

namespace mien::agent::cli {

using serve::AgentServices;
using serve::ServeConfig;
using serve::serveJsonLines;
using serve::Server;

void addServeCommand(CLI::App& app, ConfigKinds& kinds) {
  kinds.add({"serve", "The `mien serve` WebSocket server: address, token, limits (agent/serve/session.h)",
             [] {
               return config::dump(ServeConfig{},
                                   "mien serve config (agent/serve/session.h, agent/docs/protocol.md).");
             },
             [](const std::filesystem::path& file) { (void)config::load<ServeConfig>(file); }});

  struct Options {
    std::string config, host, token, state_dir, state_store, emotion_model, voice, script, web;
    std::optional<int> port, fps;
    bool stdio = false;
    std::int64_t frames = 0;
  };
  auto options = std::make_shared<Options>();
  auto* command =
      app.add_subcommand("serve", "Serve chatbot front-ends over WebSocket (agent/docs/protocol.md)");
  command->add_option("--config", options->config, "Server config (`mien config dump serve`)");
  command->add_option("--host", options->host, "Bind address (default 127.0.0.1; others need --token)");
  command->add_option("--port", options->port, "TCP port (default 8765; 0 = any free port)")
      ->check(CLI::Range(0, 65535));
  command->add_option("--token", options->token,
                      "Token clients must send (Authorization: Bearer TOKEN or ?token=)");
  command->add_option("--fps", options->fps, "Frame rate: 25, 30 or 60");
  command->add_flag("--stdio", options->stdio, "JSON lines on stdin/stdout instead of WebSocket");
  command->add_option("--state-dir", options->state_dir,
                      "Snapshot sessions here; a client reconnecting with ?session=ID resumes its session");
  command->add_option("--state-store", options->state_store,
                      "Snapshot sessions in Redis (redis://HOST:PORT), shared by several instances");
  command->add_option("--emotion-model", options->emotion_model,
                      "Emotion model of the sessions (none: arousal/valence)");
  command->add_option("--voice", options->voice, "espeak-ng voice of `say`");
  command->add_option(
      "--script", options->script,
      "Dialogue script every session runs (reloaded when it changes; `input` messages feed it)");
  command->add_option("--web", options->web,
                      "Also answer plain HTTP GET on the port with this folder's files (`/` = index.html): "
                      "the page, the client library, the wasm module, faces (web/stage-site)");
  command
      ->add_option("--frames", options->frames,
                   "Stop after this many frames (stdio mode; 0 = until end of input)")
      ->check(wholeNumber(0, std::numeric_limits<std::int64_t>::max()));
  command->footer(
      "Prints {\"listening\": \"HOST:PORT\"} once bound. Stop with SIGINT or SIGTERM; on stderr, a line per "
      "stall "
      "of the frame clock and the frames dropped in total at the end.");
  command->callback([options] {
    ServeConfig config;
    if (!options->config.empty()) config = config::load<ServeConfig>(options->config);
    if (!options->host.empty()) config.host = options->host;
    if (!options->token.empty()) config.token = options->token;
    if (options->port) config.port = *options->port;
    if (options->fps) config.fps = *options->fps;
    if (!options->state_dir.empty()) config.state_dir = options->state_dir;
    if (!options->state_store.empty()) config.state_store = options->state_store;
    if (!options->emotion_model.empty()) config.emotion_model = options->emotion_model;
    if (!options->voice.empty()) config.voice = options->voice;
    if (!options->script.empty()) config.script = options->script;
    if (options->stdio) {
      Timeline check({.fps = config.fps});  // rejects a bad frame rate with the usual message
      AgentServices services(config, true);
      serveJsonLines(config, std::cin, std::cout, options->frames, &services);
      return;
    }
    // Every utterance's audio (tens to hundreds of kB) gets a mapping of its own, returned to the
    // system when the utterance ends. By default glibc raises this threshold past the size of
    // the first such buffer freed, and the audio of all the utterances playing at once then
    // lives in the heap, which keeps the pages of its highest point: resident memory grew with
    // every new peak of concurrent speech (docs/performance.md, the speaking load).
    mallopt(M_MMAP_THRESHOLD, 64 * 1024);
    AgentServices services(config, false);  // speech (espeak-ng) and emotion for every session
    Server server(config, &services);
    if (!options->web.empty()) server.serveSite(serve::StaticSite(options->web));
    const std::uint16_t port = server.listen();
    std::cout << nlohmann::json{{"listening", config.host + ":" + std::to_string(port)}}.dump() << std::endl;
    const serve::StopOnSignals signals(server);
    server.run();
    std::cerr << "mien serve: stopped: " << server.framesDropped() << " frames dropped ("
              << server.ticksSkipped() << " ticks skipped), " << server.sessionsClosedSlow()
              << " sessions closed for a slow call\n";
  });
}

}  // namespace mien::agent::cli
