// `mien fap encode|decode` (the compact FAP stream), `mien script check|run` (dialogue scripts) and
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

// ---- script check / run ----

// Runs a script headless and reports each call of the host as one JSON line. Without speech/
// connected, an utterance lasts `seconds_per_character` per character of its text.
class TraceHost final : public ScriptHost {
 public:
  TraceHost(Timeline& timeline, double seconds_per_character)
      : timeline_(timeline), seconds_per_character_(seconds_per_character) {}
  double say(const Utterance& utterance) override {
    nlohmann::ordered_json marks = nlohmann::json::array();
    for (const Mark& mark : utterance.marks) {
      nlohmann::ordered_json item{{"offset", mark.offset}, {"name", mark.name}};
      if (mark.kind != Mark::Kind::kGesture) item["value"] = mark.value;
      marks.push_back(item);
      if (mark.kind == Mark::Kind::kGesture) timeline_.behaviour().trigger(mark.gesture);
    }
    const double seconds =
        std::round(seconds_per_character_ * static_cast<double>(utterance.text.size()) * 1000) / 1000;
    emit({{"type", "say"}, {"text", utterance.text}, {"marks", marks}, {"seconds", seconds}});
    return seconds;
  }
  void event(const AppraisalEvent& event) override {
    nlohmann::ordered_json values = nlohmann::json::object();
    for (const auto& [key, value] : event.values) values[key] = value;
    emit({{"type", "event"}, {"name", event.name}, {"values", values}});
  }
  void expression(const ExpressionSpec& expression) override {
    emit({{"type", "expression"},
          {"name", expression.name},
          {"intensity", expression.intensity},
          {"duration", expression.duration}});
  }
  void gesture(Gesture gesture) override {
    timeline_.behaviour().trigger(gesture);
    static constexpr std::string_view kNames[] = {"nod", "shake", "blink", "look_away", "look_at"};
    emit({{"type", "gesture"}, {"name", kNames[static_cast<int>(gesture)]}});
  }

 private:
  void emit(nlohmann::ordered_json line) {
    nlohmann::ordered_json out{{"t", std::round(timeline_.time() * 1000) / 1000}};
    out.update(line);
    std::cout << out.dump() << "\n";
  }
  Timeline& timeline_;
  double seconds_per_character_;
};

void addScriptCommands(CLI::App& app) {
  auto* script = app.add_subcommand("script", "Check and run dialogue scripts (agent/docs/dialogue-scripts.md)");
  script->require_subcommand(1);

  auto file = std::make_shared<std::string>();
  auto* check = script->add_subcommand("check", "Validate a dialogue script; errors give file:line:column");
  check->add_option("FILE", *file, "Script (.yaml)")->required();
  check->callback([file] {
    const Script loaded = loadScript(*file);
    std::cout << *file << ": ok (" << loaded.scenes.size() << " scenes, " << loaded.triggerCount()
              << " triggers, " << loaded.variables.size() << " variables)\n";
  });

  struct Options {
    std::string file, out;
    std::vector<std::string> inputs, events;
    double seconds = 0.0;
    double gap = 1.0;
    double seconds_per_character = 0.07;
  };
  auto options = std::make_shared<Options>();
  auto* run =
      script->add_subcommand("run", "Run a script headless: one JSON line per reaction, FAP frames to -o");
  run->add_option("FILE", options->file, "Script (.yaml)")->required();
  run->add_option("--input", options->inputs, "User text, fed in order whenever the agent is idle")
      ->take_all();
  run->add_option("--event", options->events, "Named event, raised after the inputs")->take_all();
  run->add_option("--seconds", options->seconds, "Seconds to run at least (default: until done)")
      ->check(CLI::Range(0.0, 3600.0));
  run->add_option("--gap", options->gap, "Seconds of quiet before each input")->check(CLI::Range(0.0, 60.0));
  run->add_option("--seconds-per-character", options->seconds_per_character,
                  "Utterance length until speech/ is connected")
      ->check(CLI::Range(0.0, 1.0));
  run->add_option("-o,--output", options->out, ".fap file for the behaviour frames (blinks, gaze, gestures)");
  run->callback([options] {
    auto loaded = std::make_shared<const Script>(loadScript(options->file));
    Timeline timeline({.fps = 25});
    TraceHost host(timeline, options->seconds_per_character);
    ScriptRunner runner(loaded, host);
    runner.start();
    face::FapSequence sequence;
    sequence.name = "mien-script";
    std::vector<std::string> pending = options->inputs;
    std::size_t next_input = 0, next_event = 0;
    double quiet = 0.0;
    const double dt = 1.0 / timeline.fps();
    const auto limit = static_cast<std::int64_t>(3600 * timeline.fps());
    for (std::int64_t frame = 0; frame < limit; ++frame) {
      const bool inputs_done = next_input >= pending.size() && next_event >= options->events.size();
      if (inputs_done && !runner.busy() && timeline.time() >= options->seconds) break;
      quiet = runner.busy() ? 0.0 : quiet + dt;
      if (!runner.busy() && quiet >= options->gap) {
        if (next_input < pending.size()) {
          const bool matched = runner.input(pending[next_input]);
          if (!matched) {
            std::cout << nlohmann::ordered_json{{"t", std::round(timeline.time() * 1000) / 1000},
                                                {"type", "unmatched_input"},
                                                {"text", pending[next_input]}}
                             .dump()
                      << "\n";
          }
          ++next_input;
          quiet = 0.0;
        } else if (next_event < options->events.size()) {
          runner.raise(options->events[next_event++]);
          quiet = 0.0;
        }
      }
      runner.advance(dt);
      sequence.frames.push_back(timeline.step());
    }
    std::cout << nlohmann::ordered_json{{"t", std::round(timeline.time() * 1000) / 1000},
                                        {"type", "end"},
                                        {"scene", runner.scene()}}
                     .dump()
              << "\n";
    if (!options->out.empty()) face::writeFapFile(options->out, sequence);
  });
}

// ---- serve ----
void addServeCommand(CLI::App& app) {
  struct Options {
    std::string config, host, token, state_dir, emotion_model, voice;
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
