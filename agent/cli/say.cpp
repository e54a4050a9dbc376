// `mien say`: the main job. Text becomes speech (espeak-ng), an emotion impulse runs through the
// emotion engine, the agent's timeline mixes speech, expression, blinks, gaze and head motion into
// FAP frames, the deformer poses the face and render/ writes the MP4, with the .fap and .wav
// beside it.
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/played_face.h"
#include "agent/cli/video_output.h"
#include "agent/live_agent.h"
#include "config/error.h"
#include "emotion/engine.h"
#include "render/video.h"
#include "speech/speak.h"
#include "speech/wav.h"

namespace mien::agent::cli {
namespace {

constexpr std::string_view kWhere = "agent::say";

}  // namespace

std::filesystem::path besideVideo(const std::filesystem::path& video, std::string_view extension) {
  std::filesystem::path path = video;
  return path.replace_extension(extension);
}

render::VideoStats renderFaceVideo(const FaceVideoRequest& request, const face::FapSequence& sequence,
                                   const std::filesystem::path& wav, const std::filesystem::path& video) {
  // The face: an FDP face posed by its influence regions, or a morph-target face by weights.
  PlayedFace played(request.model, request.springs);

  render::VideoOptions options;
  options.width = options.height = request.size;
  if (request.progress || isatty(STDERR_FILENO)) {
    options.progress = [label = std::string(request.label)](std::size_t done, std::size_t total) {
      std::fprintf(stderr, "\r%s: %zu/%zu frames", label.c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  return renderPlayedVideo(played, sequence, wav, video, options);
}

void addSayCommand(CLI::App& app) {
  struct Options {
    std::string text, output, model = "default", emotion_model = "ekman", personality = "average", voice = "en";
    std::string gltf, springs;
    bool no_springs = false;
    std::vector<std::string> emotions;
    int fps = 25, size = 512;
    bool progress = false;
  };
  auto options = std::make_shared<Options>();
  auto* say = app.add_subcommand(
      "say", "Speak TEXT with a talking, emoting head; writes OUT.mp4, OUT.fap and OUT.wav");
  say->add_option("TEXT", options->text, "What the agent says (UTF-8)")->required()->check(wordsToSay());
  say->add_option("-o,--output", options->output, "MP4 to write; the .fap and .wav go beside it")
      ->required()
      ->check(outputFile(true));
  say->add_option("--emotion", options->emotions,
                  "Emotion impulses at the start, e.g. joy=0.7 (repeat or join with commas)");
  say->add_option("--model", options->model,
                  "\"default\" (the shipped scanned head), \"procedural\" or a face model file")
      ->capture_default_str();
  say->add_option("--emotion-model", options->emotion_model, "Emotion model: shipped name or YAML file")
      ->capture_default_str();
  say->add_option("--personality", options->personality, "Personality: shipped name or YAML file")
      ->capture_default_str();
  say->add_option("--voice", options->voice, "espeak-ng voice or language")->capture_default_str();
  say->add_option("--fps", options->fps, "Frames per second: 25, 30 or 60")->capture_default_str()->check(CLI::IsMember({25, 30, 60}));
  say->add_option("--size", options->size, "Frame width and height in pixels (even)")->capture_default_str()->check(CLI::Range(64, 2048));
  say->add_flag("--progress", options->progress, "Show a progress bar on stderr");
  auto* springs = say->add_option("--springs", options->springs,
                                  "Correct the FDPs' motion with the springs of this file (mien face "
                                  "fit-springs) instead of the face's own (its sidecar's `springs`); an FDP face only");
  say->add_flag("--no-springs", options->no_springs, "Play the face without its spring correction")->excludes(springs);
  say->add_option(
         "--gltf", options->gltf,
         "Also write the face as a GLB with ARKit-named morph targets and the animation as their weights")
      ->check(outputFile(true));
  say->footer("Prints a JSON summary on stdout.");
  say->callback([options] {
    // Emotion: the impulse at t = 0, then the engine decays it frame by frame on the timeline.
    LiveAgent agent({.fps = options->fps,
                     .emotion_model = options->emotion_model,
                     .personality = options->personality,
                     .voice = options->voice});
    const std::vector<float> impulses = parseImpulses(options->emotions, agent.model(), kWhere);
    emotion::AppraisalEvent impulse;
    impulse.impulses = impulses;
    agent.emotion().appraise(impulse);

    // Speech, shaped by the expression it starts under; inline marks ([nod], [joy 0.8]) work too.
    const SpokenUtterance& spoken = agent.say(parseMarks(options->text, "TEXT"));
    const speech::Utterance& utterance = spoken.speech.utterance;
    const auto frames = std::max<std::int64_t>(static_cast<std::int64_t>(std::ceil(utterance.duration() * options->fps)), 1);
    face::FapSequence sequence;
    sequence.name = "mien-say";
    sequence.fps = options->fps;
    sequence.frames.reserve(static_cast<std::size_t>(frames));
    for (std::int64_t i = 0; i < frames; ++i) sequence.frames.push_back(agent.step());

    const std::filesystem::path video = options->output;
    if (video.has_parent_path()) makeFolders(video.parent_path(), "option -o");
    const std::filesystem::path fap_file = besideVideo(video, ".fap"), wav_file = besideVideo(video, ".wav");
    face::writeFapFile(fap_file, sequence);
    speech::writeWav(wav_file, {utterance.sample_rate, utterance.pcm});

    const render::VideoStats stats = renderFaceVideo(
        {.model = options->model,
         .size = options->size,
         .progress = options->progress,
         .label = "mien say",
         .springs = {.file = options->springs, .off = options->no_springs}},
        sequence, wav_file, video);

    GltfExportStats exported;
    if (!options->gltf.empty()) exported = exportMorphGltf(options->model, sequence, options->gltf);

    nlohmann::ordered_json out;
    out["video"] = video.string();
    out["fap"] = fap_file.string();
    out["wav"] = wav_file.string();
    if (!options->gltf.empty()) out["gltf"] = exported.json(options->gltf);
    out["frames"] = stats.frames;
    out["fps"] = options->fps;
    out["duration"] = stats.duration;
    out["audio_duration"] = stats.audio_duration;
    out["seconds"] = stats.total_seconds;
    std::cout << out.dump() << "\n";
  });
}

}  // namespace mien::agent::cli
