// `mien fap encode|decode` (the compact FAP stream), `mien serve`, and
// `mien behave` (non-verbal behaviour to a .fap file); registers the behaviour and dialogue-script
// config kinds.
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/agent_services.h"
#include "agent/cli.h"
#include "agent/fap_stream.h"
#include "agent/script.h"
#include "agent/server.h"
#include "agent/timeline.h"
#include "config/error.h"
#include "config/schema.h"
#include "face/fap_file.h"

namespace mien::agent {
namespace {

std::vector<std::uint8_t> readBytes(const std::string& file, std::string_view where) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(errorText(where, "cannot read file " + file, "a readable file", "no such file"));
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& file, std::span<const std::uint8_t> bytes, std::string_view where) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw RuntimeError(errorText(where, "cannot write file " + file));
}

// ---- fap encode / decode ----
void addFapStreamCommands(CLI::App& app) {
  CLI::App* fap = app.get_subcommand("fap");
  struct Options {
    std::string in, out;
    int fap_quant = FapStreamConfig{}.fap_quant;
    int intra_period = FapStreamConfig{}.intra_period;
  };
  auto options = std::make_shared<Options>();
  auto* encode =
      fap->add_subcommand("encode", "Encode a .fap file as a compact FAP stream (agent/docs/fap-stream.md)");
  encode->add_option("FILE", options->in, ".fap file")->required();
  encode->add_option("-o,--output", options->out, "Stream file to write (length-prefixed packets)")
      ->required();
  encode->add_option("--quant", options->fap_quant, "fap_quant, 1..31: multiplies each FAP's quant_step");
  encode->add_option("--intra", options->intra_period, "Frames between I frames");
  encode->footer("Prints {\"frames\", \"bytes\", \"bytes_per_frame\", \"kbps\", \"fap_bytes\"} as JSON.");
  encode->callback([options] {
    const face::FapSequence sequence = face::readFapFile(options->in);
    const auto bytes =
        encodeFapStream(sequence, {.fap_quant = options->fap_quant, .intra_period = options->intra_period});
    writeBytes(options->out, bytes, "agent::fapEncode");
    const double frames = static_cast<double>(sequence.frames.size());
    nlohmann::ordered_json out;
    out["frames"] = sequence.frames.size();
    out["bytes"] = bytes.size();
    out["bytes_per_frame"] =
        frames > 0 ? std::round(static_cast<double>(bytes.size()) / frames * 100) / 100 : 0.0;
    out["kbps"] =
        frames > 0 ? std::round(static_cast<double>(bytes.size()) * 8 * sequence.fps / frames) / 1000 : 0.0;
    out["fap_bytes"] = face::formatFap(sequence).size();
    std::cout << out.dump() << "\n";
  });

  auto decode_options = std::make_shared<Options>();
  auto* decode = fap->add_subcommand("decode", "Decode a compact FAP stream into a .fap file");
  decode->add_option("FILE", decode_options->in, "Stream file")->required();
  decode->add_option("-o,--output", decode_options->out, ".fap file to write (version 2.1)")->required();
  decode->callback([decode_options] {
    const auto bytes = readBytes(decode_options->in, "agent::fapDecode");
    const face::FapSequence sequence = decodeFapStream(bytes, decode_options->in);
    face::writeFapFile(decode_options->out, sequence);
  });
}

// ---- behave ----
void addBehaveCommand(CLI::App& app) {
  struct Options {
    std::string config, speech, out;
    double seconds = 10.0;
    int fps = 25;
    std::optional<double> liveliness;
    std::optional<std::uint64_t> seed;
  };
  auto options = std::make_shared<Options>();
  auto* behave =
      app.add_subcommand("behave", "Run non-verbal behaviour (blinks, gaze, head) and write the FAP frames");
  behave->add_option("-o,--output", options->out, ".fap file to write")->required();
  behave->add_option("--seconds", options->seconds, "Seconds to simulate")->check(CLI::Range(0.0, 86400.0));
  behave->add_option("--fps", options->fps, "Frame rate: 25, 30 or 60");
  behave->add_option("--config", options->config, "Behaviour config (`mien config dump behaviour`)");
  behave->add_option("--liveliness", options->liveliness, "Overrides liveliness.overall, 0..1")
      ->check(CLI::Range(0.0, 1.0));
  behave->add_option("--seed", options->seed, "Overrides the config's seed");
  behave->add_option("--speech", options->speech, ".fap file whose mouth FAPs play as speech from t = 0");
  behave->callback([options] {
    TimelineConfig config{.fps = options->fps};
    if (!options->config.empty()) config.behaviour = config::load<BehaviourConfig>(options->config);
    if (options->liveliness) config.behaviour.liveliness.overall = *options->liveliness;
    if (options->seed) config.behaviour.seed = *options->seed;
    Timeline timeline(config);
    std::unique_ptr<FapSequenceSpeech> speech;
    if (!options->speech.empty()) {
      // No audio here: the mouth plays, and the speaking state raises the blink rate.
      speech = std::make_unique<FapSequenceSpeech>(face::readFapFile(options->speech),
                                                   std::span<const float>(), 0);
      timeline.attachSpeech(speech.get());
    }
    face::FapSequence sequence =
        timeline.run(static_cast<std::int64_t>(std::llround(options->seconds * options->fps)));
    sequence.name = "mien-behave";
    face::writeFapFile(options->out, sequence);
  });
}

// ---- serve ----
void addServeCommand(CLI::App& app) {
  struct Options {
    std::string config, host, token, state_dir, emotion_model, voice, script;
    std::optional<int> port, fps;
    bool stdio = false;
    std::int64_t frames = 0;
  };
  auto options = std::make_shared<Options>();
  auto* serve = app.add_subcommand("serve", "Serve chatbot front-ends over WebSocket (agent/docs/protocol.md)");
  serve->add_option("--config", options->config, "Server config (`mien config dump serve`)");
  serve->add_option("--host", options->host, "Bind address (default 127.0.0.1; others need --token)");
  serve->add_option("--port", options->port, "TCP port (default 8765; 0 = any free port)")
      ->check(CLI::Range(0, 65535));
  serve->add_option("--token", options->token,
                    "Token clients must send (Authorization: Bearer TOKEN or ?token=)");
  serve->add_option("--fps", options->fps, "Frame rate: 25, 30 or 60");
  serve->add_flag("--stdio", options->stdio, "JSON lines on stdin/stdout instead of WebSocket");
  serve->add_option("--state-dir", options->state_dir,
                    "Snapshot sessions here; a client reconnecting with ?session=ID resumes its session");
  serve->add_option("--emotion-model", options->emotion_model, "Emotion model of the sessions (none: arousal/valence)");
  serve->add_option("--voice", options->voice, "espeak-ng voice of `say`");
  serve->add_option("--script", options->script,
                    "Dialogue script every session runs (reloaded when it changes; `input` messages feed it)");
  serve->add_option("--frames", options->frames,
                    "Stop after this many frames (stdio mode; 0 = until end of input)");
  serve->footer("Prints {\"listening\": \"HOST:PORT\"} once bound. Stop with SIGINT or SIGTERM.");
  serve->callback([options] {
    ServeConfig config;
    if (!options->config.empty()) config = config::load<ServeConfig>(options->config);
    if (!options->host.empty()) config.host = options->host;
    if (!options->token.empty()) config.token = options->token;
    if (options->port) config.port = *options->port;
    if (options->fps) config.fps = *options->fps;
    if (!options->state_dir.empty()) config.state_dir = options->state_dir;
    if (!options->emotion_model.empty()) config.emotion_model = options->emotion_model;
    if (!options->voice.empty()) config.voice = options->voice;
    if (!options->script.empty()) config.script = options->script;
    if (options->stdio) {
      Timeline check({.fps = config.fps});  // rejects a bad frame rate with the usual message
      AgentServices services(config, true);
      serveJsonLines(config, std::cin, std::cout, options->frames, &services);
      return;
    }
    AgentServices services(config, false);  // speech (espeak-ng) and emotion for every session
    Server server(config, &services);
    const std::uint16_t port = server.listen();
    std::cout << nlohmann::json{{"listening", config.host + ":" + std::to_string(port)}}.dump() << std::endl;
    static Server* running = nullptr;
    running = &server;
    const auto stop = [](int) {
      if (running) running->stop();
    };
    std::signal(SIGINT, stop);
    std::signal(SIGTERM, stop);
    server.run();
    running = nullptr;
  });
}

}  // namespace

void addAgentCommands(CLI::App& app, ConfigKinds& kinds) {
  kinds.add({"behaviour", "Non-verbal behaviour: blinks, gaze, head motion, liveliness (agent/behaviour.h)",
             [] { return config::dump(BehaviourConfig{}, "mien behaviour config (agent/behaviour.h)."); },
             [](const std::filesystem::path& file) { (void)config::load<BehaviourConfig>(file); }});
  kinds.add({"dialogue-script", "A dialogue script (agent/docs/dialogue-scripts.md)",
             [] {
               // A one-scene example, so that the dump documents scenes, triggers and reactions too.
               ScriptSpec example;
               example.start = "lobby";
               example.variables = {{"visits", "0"}};
               SceneSpec lobby;
               lobby.on_enter.push_back({.say = "Hello! [joy 0.5] [nod]"});
               TriggerSpec hello{.input = "hello|hi"};
               hello.actions.push_back({.add = AddSpec{"visits", 1.0}});
               hello.actions.push_back({.say = "Hi again."});
               lobby.triggers.push_back(hello);
               example.scenes = {{"lobby", lobby}};
               return config::dump(example,
                                   "mien dialogue script: see agent/docs/dialogue-scripts.md and config/scripts/ "
                                   "for complete examples.\nUnset reactions and triggers show as null.");
             },
             [](const std::filesystem::path& file) { (void)loadScript(file); }});
  addFapStreamCommands(app);
  addBehaveCommand(app);
  addScriptCommands(app);
  kinds.add(
      {"serve", "The `mien serve` WebSocket server: address, token, limits (agent/session.h)",
       [] { return config::dump(ServeConfig{}, "mien serve config (agent/session.h, agent/docs/protocol.md)."); },
       [](const std::filesystem::path& file) { (void)config::load<ServeConfig>(file); }});
  addServeCommand(app);
}

}  // namespace mien::agent
