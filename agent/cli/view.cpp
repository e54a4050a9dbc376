// `mien view [MODEL]`: the agent live in a window. The emotion engine, speech, the timeline, the
// deformer and the renderer run in one loop whose clock is the audio device's (render/audio_output.h):
// the timeline is stepped to the frame that the sound being heard belongs to, so lips and sound
// stay together whatever the frame rate. Without a sound device the clock is the system's and a
// line on stderr says so, once.
//
// Keys (documented in --help and README): 1..9 trigger the model's emotions in order (Ekman:
// joy, sadness, anger, fear, disgust, surprise) and 0 returns to the neutral state, while the line
// being typed is empty; other characters type a line (shown in the window title) that Enter speaks;
// Backspace edits it; arrows or a left-button drag orbit the camera, the wheel zooms; Esc quits.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/played_face.h"
#include "agent/live_agent.h"
#include "config/error.h"
#include "emotion/personality.h"
#include "face/high_level.h"
#include "render/audio_output.h"
#include "render/face_renderer.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/offscreen.h"
#include "render/video.h"
#include "speech/speak.h"

namespace mien::agent::cli {
namespace {

constexpr std::string_view kWhere = "agent::view";

// One scripted input: a key, a typed character, or a pause on the playback clock.
struct ScriptStep {
  enum Kind { kKey, kText, kWait } kind = kText;
  render::Key key = render::Key::kEnter;
  char32_t text = 0;
  double seconds = 0;
};

// "1Hello{enter}{wait:2}{esc}": characters are typed; {enter} {esc} {backspace} {left} {right}
// {up} {down} press keys; {wait:S} waits S seconds on the playback clock; {{ is a literal {.
// One step runs per drawn frame. UTF-8 text is decoded to code points.
std::vector<ScriptStep> parseScript(const std::string& script) {
  std::vector<ScriptStep> steps;
  for (std::size_t i = 0; i < script.size();) {
    const auto byte = static_cast<unsigned char>(script[i]);
    if (script[i] == '{' && i + 1 < script.size() && script[i + 1] == '{') {
      steps.push_back({.kind = ScriptStep::kText, .text = U'{'});
      i += 2;
      continue;
    }
    if (script[i] == '{') {
      const std::size_t close = script.find('}', i);
      const std::string token =
          script.substr(i + 1, close == std::string::npos ? std::string::npos : close - i - 1);
      const std::string where =
          "--script-keys token " + std::to_string(steps.size() + 1) + " (byte " + std::to_string(i) + ")";
      if (close == std::string::npos)
        throw InputError(errorText(kWhere, where, "a closing }", quote(script.substr(i))));
      static const std::pair<const char*, render::Key> kKeys[] = {{"enter", render::Key::kEnter},
                                                                  {"esc", render::Key::kEscape},
                                                                  {"backspace", render::Key::kBackspace},
                                                                  {"left", render::Key::kLeft},
                                                                  {"right", render::Key::kRight},
                                                                  {"up", render::Key::kUp},
                                                                  {"down", render::Key::kDown}};
      bool found = false;
      for (const auto& [name, key] : kKeys) {
        if (token == name) {
          steps.push_back({.kind = ScriptStep::kKey, .key = key});
          found = true;
        }
      }
      if (!found && token.rfind("wait:", 0) == 0) {
        char* end = nullptr;
        const double seconds = std::strtod(token.c_str() + 5, &end);
        if (end == token.c_str() + 5 || *end != '\0' || !(seconds >= 0 && seconds <= 3600))
          throw InputError(
              errorText(kWhere, where, "{wait:SECONDS} with 0..3600 seconds", quote("{" + token + "}")));
        steps.push_back({.kind = ScriptStep::kWait, .seconds = seconds});
        found = true;
      }
      if (!found)
        throw InputError(errorText(kWhere, where,
                                   "one of {enter} {esc} {backspace} {left} {right} {up} {down} {wait:S} {{",
                                   quote("{" + token + "}")));
      i = close + 1;
      continue;
    }
    // UTF-8 to a code point.
    const int length = byte < 0x80           ? 1
                       : (byte >> 5) == 0x6  ? 2
                       : (byte >> 4) == 0xE  ? 3
                       : (byte >> 3) == 0x1E ? 4
                                             : 0;
    if (length == 0 || i + length > script.size())
      throw InputError(
          errorText(kWhere, "--script-keys byte " + std::to_string(i), "UTF-8 text", "an invalid byte"));
    char32_t code = length == 1 ? byte : byte & (0x7F >> length);
    for (int k = 1; k < length; ++k) code = (code << 6) | (static_cast<unsigned char>(script[i + k]) & 0x3F);
    steps.push_back({.kind = ScriptStep::kText, .text = code});
    i += static_cast<std::size_t>(length);
  }
  return steps;
}

void appendUtf8(std::string& out, char32_t code) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else if (code < 0x10000) {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (code >> 18));
    out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

void popUtf8(std::string& text) {
  while (!text.empty()) {
    const auto last = static_cast<unsigned char>(text.back());
    text.pop_back();
    if ((last & 0xC0) != 0x80) return;  // the first byte of the code point
  }
}

struct ViewOptions {
  std::string model = "default", emotion_model = "ekman", personality = "average", voice = "en";
  std::string script, screenshot, audio_device = "default";
  std::vector<std::string> say, emotions;
  int fps = 30, size = 640;
  double max_seconds = 0;
};

// espeak-ng's one sample rate (speech/espeak_engine.h), which the player is opened with.
constexpr int kSpeechRate = 22050;

void runView(const ViewOptions& options) {
  const std::vector<ScriptStep> script = parseScript(options.script);

  // Emotion, speech and the timeline: the live agent of `mien say` and `mien serve`.
  LiveAgent agent({.fps = options.fps,
                   .emotion_model = options.emotion_model,
                   .personality = options.personality,
                   .voice = options.voice});
  const emotion::Model& model = agent.model();
  const emotion::State neutral_state = agent.emotion().state();
  const std::vector<float> start_impulses = parseImpulses(options.emotions, model, kWhere);
  emotion::AppraisalEvent start_event;
  start_event.impulses = start_impulses;
  agent.emotion().appraise(start_event);

  // An FDP face posed by its influence regions, or a morph-target face by weights.
  PlayedFace played(options.model);

  render::GlfwWindow window(
      render::WindowOptions{.width = options.size, .height = options.size, .title = "mien"});
  render::FaceRenderer renderer(played.model());
  const render::Camera home = played.framing(1.0f).value_or(renderer.defaultCamera());
  // The clock starts with the face on screen, so that --say lines are seen from their start.
  render::AudioPlayer player(kSpeechRate, options.audio_device);
  if (!player.hasDevice())
    std::cerr << "mien view: no audio output (" << player.error()
              << "); speech is silent and the animation follows the system clock\n";
  float yaw = 0, pitch = 0, zoom = 1;
  bool camera_moved = false;

  // What happened, for the summary on stdout (and the test that reads it).
  nlohmann::ordered_json triggered = nlohmann::json::array(), spoken_lines = nlohmann::json::array();
  std::vector<double> peak_emotion(model.emotionCount(), 0.0);
  float max_open_jaw = 0;

  std::string line;   // being typed
  std::string title;  // the window's: the strongest emotion, speaking or not, and the line typed
  bool title_dirty = true;
  // The animation's time is the playback clock minus this offset, seconds. Each utterance sets it
  // so that its first frame falls on its first sound: synthesis takes some tens of milliseconds
  // while the clock runs on, and the utterance starts at the timeline's next frame.
  double clock_offset = 0;

  // A new line interrupts the one playing, in the agent and on the device alike.
  const auto speak = [&](const std::string& text) {
    try {
      const SpokenUtterance& spoken = agent.say(parseMarks(text, "typed line"));
      const speech::Utterance& utterance = spoken.speech.utterance;
      if (utterance.sample_rate != player.sampleRate())
        throw RuntimeError(errorText(kWhere, "speech sample rate",
                                     std::to_string(player.sampleRate()) + " Hz",
                                     std::to_string(utterance.sample_rate) + " Hz"));
      const double sound = player.play(utterance.pcm, /*interrupt=*/true);
      clock_offset = sound - static_cast<double>(spoken.start_frame) / options.fps;
      spoken_lines.push_back(text);
    } catch (const InputError& error) {
      std::cerr << "mien view: " << error.what() << "\n";  // a bad mark in a typed line: say so, go on
    }
  };

  window.setEvents({
      .key =
          [&](render::Key key) {
            switch (key) {
              case render::Key::kEscape:
                window.requestClose();
                return;
              case render::Key::kEnter:
                if (!line.empty()) speak(line);
                line.clear();
                title_dirty = true;
                return;
              case render::Key::kBackspace:
                popUtf8(line);
                title_dirty = true;
                return;
              case render::Key::kLeft:
                yaw -= 0.1f;
                break;
              case render::Key::kRight:
                yaw += 0.1f;
                break;
              case render::Key::kUp:
                pitch += 0.1f;
                break;
              case render::Key::kDown:
                pitch -= 0.1f;
                break;
            }
            camera_moved = true;
          },
      .text =
          [&](char32_t code) {
            if (line.empty() && code >= U'0' && code <= U'9') {
              const std::size_t index = code - U'0';
              if (index == 0) {
                agent.emotion().restore(neutral_state);
                triggered.push_back("neutral");
              } else if (index <= model.emotionCount()) {
                agent.impulse(model.emotion_names[index - 1], 0.8);
                triggered.push_back(model.emotion_names[index - 1]);
              }
              title_dirty = true;
              return;
            }
            appendUtf8(line, code);
            title_dirty = true;
          },
      .drag =
          [&](double dx, double dy) {
            yaw -= static_cast<float>(dx) * 0.01f;
            pitch += static_cast<float>(dy) * 0.01f;
            camera_moved = true;
          },
      .scroll =
          [&](double steps) {
            zoom = std::clamp(zoom * std::pow(0.9f, static_cast<float>(steps)), 0.2f, 5.0f);
            camera_moved = true;
          },
  });
  for (const std::string& text : options.say) speak(text);

  std::size_t next_step = 0;
  double wait_until = 0;
  std::size_t frames_drawn = 0;
  double last_title = -1;
  const auto dominant = [&] {
    std::size_t best = 0;
    const auto values = agent.emotion().emotions();
    for (std::size_t e = 1; e < values.size(); ++e)
      if (values[e] > values[best]) best = e;
    return best;
  };
  face::FapFrame shown;
  const face::HighLevelTables no_high_level{};
  const auto draw = [&] {
    const glm::ivec2 size = window.framebufferSize();
    const face::FapValues faps = face::expandHighLevel(shown, no_high_level);
    played.pose(faps, renderer);
    window.bindFramebuffer();
    renderer.draw(home.orbited(yaw, pitch).zoomed(zoom), size);
  };
  while (!window.shouldClose()) {
    window.pollEvents();
    const double now = player.now();
    if (next_step < script.size() && now >= wait_until) {
      const ScriptStep& step = script[next_step++];
      if (step.kind == ScriptStep::kWait) wait_until = now + step.seconds;
      if (step.kind == ScriptStep::kKey) window.events().key(step.key);
      if (step.kind == ScriptStep::kText) window.events().text(step.text);
    }
    if (options.max_seconds > 0 && now >= options.max_seconds) window.requestClose();

    // Step the timeline to the frame being heard; attach each utterance at its first sound.
    const auto target = static_cast<std::int64_t>(std::floor((now - clock_offset) * options.fps));
    bool stepped = false;
    while (agent.timeline().frameIndex() <= target) {
      shown = agent.step();
      if (agent.speaking()) max_open_jaw = std::max(max_open_jaw, shown.values[3 - 1]);
      stepped = true;
    }
    const auto emotions = agent.emotion().emotions();
    for (std::size_t e = 0; e < emotions.size(); ++e)
      peak_emotion[e] = std::max(peak_emotion[e], emotions[e]);

    if (title_dirty || now - last_title > 0.5) {
      const std::size_t top = dominant();
      char intensity[16];
      std::snprintf(intensity, sizeof intensity, "%.2f", emotions.empty() ? 0.0 : emotions[top]);
      title = "mien - " +
              (emotions.empty() ? std::string("no emotion") : model.emotion_names[top] + " " + intensity) +
              (agent.speaking() ? " - speaking" : "") + " - > " + line + "_";
      window.setTitle(title);
      title_dirty = false;
      last_title = now;
    }
    if (!stepped && !camera_moved) {
      // Nothing new to show: wait for the next frame's time instead of spinning.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    camera_moved = false;
    draw();
    window.swapBuffers();
    ++frames_drawn;
  }

  const double seconds = player.now();
  if (!options.screenshot.empty()) {
    draw();
    render::writePng(options.screenshot, render::readWindowImage(window.framebufferSize()));
  }
  nlohmann::ordered_json out;
  out["face"] = played.morphFace() ? "morph" : "fdp";
  out["frames_drawn"] = frames_drawn;
  out["animation_frames"] = agent.timeline().frameIndex();
  out["seconds"] = seconds;
  out["clock"] = player.hasDevice() ? "audio" : "system";
  out["audio_error"] = player.error();
  out["emotions_triggered"] = triggered;
  out["spoken"] = spoken_lines;
  out["animation_lag"] = clock_offset;
  nlohmann::ordered_json peaks;
  for (std::size_t e = 0; e < peak_emotion.size(); ++e) peaks[model.emotion_names[e]] = peak_emotion[e];
  out["peak_emotions"] = peaks;
  out["max_open_jaw"] = max_open_jaw;
  out["typed"] = line;
  out["title"] = title;
  std::cout << out.dump() << "\n";
}

}  // namespace

void addViewCommand(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  auto* view = app.add_subcommand(
      "view", "The agent live in a window: emotions on keys, typed lines spoken, sound in sync");
  view->add_option("MODEL", options->model,
                   "\"default\" (the shipped scanned head), \"procedural\" or a face model file (a glTF with "
                   "ARKit or Oculus morph targets and no FDP sidecar plays by weights)")
      ->capture_default_str();
  view->add_option("--emotion-model", options->emotion_model, "Emotion model: shipped name or YAML file")
      ->capture_default_str();
  view->add_option("--personality", options->personality, "Personality: shipped name or YAML file")
      ->capture_default_str();
  view->add_option("--voice", options->voice, "espeak-ng voice or language")->capture_default_str();
  view->add_option("--emotion", options->emotions, "Emotion impulses at the start, e.g. joy=0.7");
  view->add_option("--say", options->say, "Lines spoken at the start (repeat for more)");
  view->add_option("--fps", options->fps, "Animation frames per second: 25, 30 or 60")
      ->capture_default_str()
      ->check(CLI::IsMember({25, 30, 60}));
  view->add_option("--size", options->size, "Window width and height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 4096));
  view->add_option("--audio-device", options->audio_device,
                   "ALSA playback device, or \"none\" for silence on the system clock")
      ->capture_default_str();
  view->add_option(
      "--script-keys", options->script,
      "Scripted input, one step per frame: characters are typed; {enter} {esc} {backspace} {left} {right} "
      "{up} {down} press keys; {wait:S} waits S seconds; {{ is a {");
  view->add_option("--max-seconds", options->max_seconds,
                   "Quit after this many seconds on the playback clock (0: never)")
      ->check(finiteNumber(0.0, 86400.0));
  view->add_option("--screenshot", options->screenshot,
                   "Write the last frame drawn to this PNG when quitting")
      ->check(outputFile());
  view->footer(
      "Keys: 1-9 trigger the emotion model's emotions in order (ekman: 1 joy, 2 sadness, 3 anger, 4 fear, 5 "
      "disgust, "
      "6 surprise), 0 neutral, while no line is being typed; type a line (shown in the title) and press "
      "Enter to speak "
      "it; arrows or left-drag orbit, the wheel zooms; Esc quits. The audio device's clock drives the "
      "animation; "
      "without one the view says so on stderr and follows the system clock. Prints a JSON summary on stdout. "
      "Needs an X display (e.g. xvfb-run -a).");
  view->callback([options] { runView(*options); });
}

}  // namespace mien::agent::cli
