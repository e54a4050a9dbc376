// `mien say`: the main job. Text becomes speech (espeak-ng), an emotion impulse runs through the
// emotion engine, the agent's timeline mixes speech, expression, blinks, gaze and head motion into
// FAP frames, the deformer poses the face and render/ writes the MP4, with the .fap and .wav
// beside it.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli.h"
#include "agent/emotion_port.h"
#include "agent/timeline.h"
#include "config/error.h"
#include "emotion/engine.h"
#include "emotion/personality.h"
#include "face/build/face_loader.h"
#include "face/build/influence_builder.h"
#include "render/video.h"
#include "speech/espeak_engine.h"
#include "speech/speak.h"
#include "speech/wav.h"

namespace mien::agent {
namespace {

constexpr std::string_view kWhere = "agent::say";

// "joy=0.7,surprise=0.3" (or "joy", intensity 1) -> an impulse per emotion of `model`.
std::vector<float> parseImpulses(const std::vector<std::string>& arguments, const emotion::Model& model) {
  std::vector<float> impulses(model.emotionCount(), 0.0f);
  for (const std::string& argument : arguments) {
    std::string_view rest = argument;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      const std::size_t equals = item.find('=');
      const std::string_view name = item.substr(0, equals);
      const int index = model.emotionIndex(name);
      if (index < 0) {
        std::string names;
        for (const std::string& known : model.emotion_names) names += (names.empty() ? "" : ", ") + known;
        throw InputError(errorText(kWhere, "--emotion " + std::string(item), "an emotion of model " + model.name +
                                                                                  " (" + names + ")",
                                   quote(name)));
      }
      double intensity = 1.0;
      if (equals != std::string_view::npos) {
        const std::string_view text = item.substr(equals + 1);
        const auto result = std::from_chars(text.data(), text.data() + text.size(), intensity);
        if (result.ec != std::errc() || result.ptr != text.data() + text.size() || !(intensity >= 0 && intensity <= 1)) {
          throw InputError(errorText(kWhere, "--emotion " + std::string(item), "an intensity in [0, 1]", quote(text)));
        }
      }
      impulses[static_cast<std::size_t>(index)] += static_cast<float>(intensity);
    }
  }
  return impulses;
}

std::filesystem::path beside(const std::filesystem::path& video, std::string_view extension) {
  std::filesystem::path path = video;
  return path.replace_extension(extension);
}

}  // namespace

void addSayCommand(CLI::App& app) {
  struct Options {
    std::string text, output, model = "default", emotion_model = "ekman", personality = "average", voice = "en";
    std::vector<std::string> emotions;
    int fps = 25, size = 512;
    bool progress = false;
  };
  auto options = std::make_shared<Options>();
  auto* say = app.add_subcommand("say", "Speak TEXT with a talking, emoting head; writes OUT.mp4, OUT.fap and OUT.wav");
  say->add_option("TEXT", options->text, "What the agent says (UTF-8)")->required();
  say->add_option("-o,--output", options->output, "MP4 to write; the .fap and .wav go beside it")->required();
  say->add_option("--emotion", options->emotions, "Emotion impulses at the start, e.g. joy=0.7 (repeat or join with commas)");
  say->add_option("--model", options->model, "\"default\" (the built-in head) or a face model file")->capture_default_str();
  say->add_option("--emotion-model", options->emotion_model, "Emotion model: shipped name or YAML file")->capture_default_str();
  say->add_option("--personality", options->personality, "Personality: shipped name or YAML file")->capture_default_str();
  say->add_option("--voice", options->voice, "espeak-ng voice or language")->capture_default_str();
  say->add_option("--fps", options->fps, "Frames per second: 25, 30 or 60")->capture_default_str()->check(CLI::IsMember({25, 30, 60}));
  say->add_option("--size", options->size, "Frame width and height in pixels (even)")->capture_default_str()->check(CLI::Range(64, 2048));
  say->add_flag("--progress", options->progress, "Show a progress bar on stderr");
  say->footer("Prints a JSON summary on stdout.");
  say->callback([options] {
    // Emotion: the impulse at t = 0, then the engine decays it frame by frame on the timeline.
    const emotion::Model model = emotion::findModel(options->emotion_model);
    const std::vector<double> personality = emotion::findPersonality(options->personality, model);
    emotion::Engine engine(model, personality);
    const std::vector<float> impulses = parseImpulses(options->emotions, model);
    emotion::AppraisalEvent impulse;
    impulse.impulses = impulses;
    engine.appraise(impulse);

    // Speech, shaped by the expression it starts under (legibility constraints inside speech/).
    const speech::SpeechAssets assets = speech::loadShippedSpeechAssets();
    speech::EspeakEngine espeak;
    face::FapValues expression{};
    const emotion::FapVector start = engine.expressionFaps();
    std::copy(start.begin(), start.end(), expression.begin());
    const speech::Speech spoken =
        speech::speak(espeak, {.text = options->text, .voice = options->voice}, assets,
                      speech::expressionFromFaps(expression), options->fps);
    std::vector<float> audio(spoken.utterance.pcm.size());
    for (std::size_t i = 0; i < audio.size(); ++i) audio[i] = static_cast<float>(spoken.utterance.pcm[i]) / 32768.0f;

    // One timeline mixes it all.
    TimelineConfig timeline_config;
    timeline_config.fps = options->fps;
    Timeline timeline(timeline_config);
    EngineEmotion emotion_port(engine);
    FapSequenceSpeech speech_port(spoken.faps, audio, spoken.utterance.sample_rate);
    timeline.attachEmotion(&emotion_port);
    timeline.attachSpeech(&speech_port);
    const auto frames = static_cast<std::int64_t>(std::ceil(spoken.utterance.duration() * options->fps));
    face::FapSequence sequence = timeline.run(std::max<std::int64_t>(frames, 1));
    sequence.name = "mien-say";

    const std::filesystem::path video = options->output;
    if (video.has_parent_path()) std::filesystem::create_directories(video.parent_path());
    const std::filesystem::path fap_file = beside(video, ".fap"), wav_file = beside(video, ".wav");
    face::writeFapFile(fap_file, sequence);
    speech::writeWav(wav_file, {spoken.utterance.sample_rate, spoken.utterance.pcm});

    // The face: influence regions from its feature points, then one deformation per frame.
    std::vector<std::string> warnings;
    const face::FaceModel face_model = face::loadFaceModel(options->model, &warnings);
    for (const std::string& warning : warnings) std::cerr << "warning: " << warning << "\n";
    const face::InfluenceTable table = face::build::buildInfluence(face_model);

    render::VideoOptions video_options;
    video_options.width = video_options.height = options->size;
    if (options->progress || isatty(STDERR_FILENO)) {
      video_options.progress = [](std::size_t done, std::size_t total) {
        std::fprintf(stderr, "\rmien say: %zu/%zu frames", done, total);
        if (done == total) std::fprintf(stderr, "\n");
      };
    }
    const render::VideoStats stats =
        render::renderVideo(face_model, table, sequence, wav_file, video, video_options);

    nlohmann::ordered_json out;
    out["video"] = video.string();
    out["fap"] = fap_file.string();
    out["wav"] = wav_file.string();
    out["frames"] = stats.frames;
    out["fps"] = options->fps;
    out["duration"] = stats.duration;
    out["audio_duration"] = stats.audio_duration;
    out["seconds"] = stats.total_seconds;
    std::cout << out.dump() << "\n";
  });
}

}  // namespace mien::agent
