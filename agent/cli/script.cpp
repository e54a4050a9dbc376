// `mien script check|run`: dialogue scripts (agent/docs/dialogue-scripts.md). `run` plays a
// script headless on a live agent (real espeak-ng, the emotion engine, behaviour, one timeline),
// prints one JSON line per reaction, and writes the FAP track with its WAV, and the MP4 when the
// output names one.
#include <cmath>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/video_output.h"
#include "agent/live_agent.h"
#include "agent/script.h"
#include "agent/serve/session.h"
#include "config/error.h"
#include "config/schema.h"
#include "speech/wav.h"

namespace mien::agent::cli {
namespace {

double milliseconds(double seconds) { return std::round(seconds * 1000) / 1000; }

// Carries the script's reactions out on the agent and records the audio of the whole run:
// each utterance at its start frame, cutting off whatever an interrupted one had left.
class LiveHost final : public ScriptHost {
 public:
  explicit LiveHost(LiveAgent& agent) : agent_(agent) {}

  double say(const MarkedText& utterance) override {
    const SpokenUtterance& spoken = agent_.say(utterance);
    const speech::Utterance& audio = spoken.speech.utterance;
    sample_rate_ = audio.sample_rate;
    pcm_.resize(sampleAt(spoken.start_frame), 0);
    pcm_.insert(pcm_.end(), audio.pcm.begin(), audio.pcm.end());

    nlohmann::ordered_json marks = nlohmann::json::array();
    for (const Mark& mark : utterance.marks) {
      nlohmann::ordered_json item{{"offset", mark.offset}, {"name", mark.name}};
      if (mark.kind != Mark::Kind::kGesture) item["value"] = mark.value;
      marks.push_back(item);
    }
    emit({{"type", "say"}, {"text", utterance.text}, {"marks", marks}, {"seconds", milliseconds(audio.duration())}});
    return audio.duration();
  }
  void event(const NamedEvent& event) override {
    agent_.appraise(event);
    nlohmann::ordered_json values = nlohmann::json::object();
    for (const auto& [key, value] : event.values) values[key] = value;
    emit({{"type", "event"}, {"name", event.name}, {"values", values}});
  }
  void expression(const ExpressionSpec& expression) override {
    agent_.express(expression);
    emit({{"type", "expression"},
          {"name", expression.name},
          {"intensity", expression.intensity},
          {"duration", expression.duration}});
  }
  void gesture(Gesture gesture) override {
    agent_.gesture(gesture);
    static constexpr std::string_view kNames[] = {"nod", "shake", "blink", "look_away", "look_at"};
    emit({{"type", "gesture"}, {"name", kNames[static_cast<int>(gesture)]}});
  }

  // The run's audio, padded with silence to `frames` frames.
  speech::Audio audio(std::int64_t frames) {
    pcm_.resize(sampleAt(frames), 0);
    return {sample_rate_, pcm_};
  }

 private:
  std::size_t sampleAt(std::int64_t frame) const {
    return static_cast<std::size_t>(std::llround(static_cast<double>(frame) * sample_rate_ / agent_.fps()));
  }
  void emit(nlohmann::ordered_json line) {
    nlohmann::ordered_json out{{"t", milliseconds(agent_.time())}};
    out.update(line);
    std::cout << out.dump() << "\n";
  }

  LiveAgent& agent_;
  int sample_rate_ = 22050;
  std::vector<std::int16_t> pcm_;
};

}  // namespace

void addScriptCommands(CLI::App& app, ConfigKinds& kinds) {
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
    std::string file, out, model = "default", emotion_model = "ekman", personality = "average", voice = "en";
    std::vector<std::string> inputs, events;
    double seconds = 0.0;
    double gap = 1.0;
    int fps = 25, size = 512;
    bool progress = false;
  };
  auto options = std::make_shared<Options>();
  auto* run = script->add_subcommand(
      "run", "Run a script headless on a live agent: one JSON line per reaction; FAP + WAV (and MP4) to -o");
  run->add_option("FILE", options->file, "Script (.yaml)")->required();
  run->add_option("--input", options->inputs, "User text, fed in order whenever the agent is idle")
      ->take_all();
  run->add_option("--event", options->events, "Named event, raised after the inputs")->take_all();
  run->add_option("--seconds", options->seconds, "Seconds to run at least (default: until done)")
      ->check(finiteNumber(0.0, 3600.0));
  run->add_option("--gap", options->gap, "Seconds of quiet before each input")
      ->check(finiteNumber(0.0, 60.0));
  run->add_option(
         "-o,--output", options->out,
         "OUT.fap (FAP track, OUT.wav beside it) or OUT.mp4 (video, with OUT.fap and OUT.wav beside it)")
      ->check(outputFile(true));
  run->add_option("--model", options->model,
                  "Face model for the video: \"default\", \"procedural\" or a model file")
      ->capture_default_str();
  run->add_option("--emotion-model", options->emotion_model, "Emotion model: shipped name or YAML file")
      ->capture_default_str();
  run->add_option("--personality", options->personality, "Personality: shipped name or YAML file")
      ->capture_default_str();
  run->add_option("--voice", options->voice, "espeak-ng voice or language")->capture_default_str();
  run->add_option("--fps", options->fps, "Frames per second: 25, 30 or 60")
      ->capture_default_str()
      ->check(CLI::IsMember({25, 30, 60}));
  run->add_option("--size", options->size, "Video frame width and height in pixels (even)")
      ->capture_default_str()
      ->check(CLI::Range(64, 2048));
  run->add_flag("--progress", options->progress, "Show a progress bar on stderr while the video renders");
  run->callback([options] {
    std::filesystem::path out = options->out;
    const std::string extension = out.extension().string();
    if (!out.empty() && extension != ".fap" && extension != ".mp4") {
      throw InputError(errorText("agent::runScript", "-o " + out.string(), "a .fap or .mp4 file", quote(extension)));
    }
    auto loaded = std::make_shared<const Script>(loadScript(options->file));
    LiveAgent agent({.fps = options->fps,
                     .emotion_model = options->emotion_model,
                     .personality = options->personality,
                     .voice = options->voice});
    serve::checkScriptForModel(*loaded, &agent.model());  // marks, expressions and events of the model in use
    LiveHost host(agent);
    ScriptRunner runner(loaded, host);
    runner.start();
    face::FapSequence sequence;
    sequence.name = "mien-script";
    sequence.fps = options->fps;
    std::size_t next_input = 0, next_event = 0;
    double quiet = 0.0;
    const double dt = 1.0 / agent.fps();
    const auto limit = static_cast<std::int64_t>(3600 * agent.fps());
    for (std::int64_t frame = 0; frame < limit; ++frame) {
      const bool inputs_done = next_input >= options->inputs.size() && next_event >= options->events.size();
      if (inputs_done && !runner.busy() && agent.time() >= options->seconds) break;
      quiet = runner.busy() ? 0.0 : quiet + dt;
      if (!runner.busy() && quiet >= options->gap) {
        if (next_input < options->inputs.size()) {
          if (!runner.input(options->inputs[next_input])) {
            std::cout << nlohmann::ordered_json{{"t", milliseconds(agent.time())},
                                                {"type", "unmatched_input"},
                                                {"text", options->inputs[next_input]}}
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
      sequence.frames.push_back(agent.step());
    }
    nlohmann::ordered_json end{{"t", milliseconds(agent.time())}, {"type", "end"}, {"scene", runner.scene()}};
    if (out.empty()) {
      std::cout << end.dump() << "\n";
      return;
    }
    if (out.has_parent_path()) makeFolders(out.parent_path(), "option -o");
    const std::filesystem::path fap_file = besideVideo(out, ".fap"), wav_file = besideVideo(out, ".wav");
    face::writeFapFile(fap_file, sequence);
    speech::writeWav(wav_file, host.audio(static_cast<std::int64_t>(sequence.frames.size())));
    end["fap"] = fap_file.string();
    end["wav"] = wav_file.string();
    if (extension == ".mp4") {
      renderFaceVideo({.model = options->model, .size = options->size, .progress = options->progress,
                       .label = "mien script run"},
                      sequence, wav_file, out);
      end["video"] = out.string();
    }
    std::cout << end.dump() << "\n";
  });
}

}  // namespace mien::agent::cli
