// Any voice: lip-sync of audio that did not come from espeak-ng's events, each figure against a
// baseline measured in the same run.
//   BM_AlignText         forced alignment (speech/align.h) of en-us+f3 speech at 140 wpm by both methods, on
//                        the thread's CPU time: x_realtime of each; baseline: the template warp
//                        (model_speed_vs_warp). Quality: median and 90th percentile boundary errors on that
//                        speech (the warp's by name, the model's by viseme; fail above the floors of
//                        align_test.cpp) and on the Crystal TTVS demo against mien's annotation (fails
//                        above the goal, 20 / 50 ms, for English's method).
//   BM_RecognizeVisemes  audio-only visemes (speech/viseme_recognizer.h) of en-us+f3 speech on one thread:
//                        the LDA + GMM model alone and the English recogniser (recognizeSpeech: the model's
//                        path with PocketSphinx's phones as hints); x_realtime of each against the thread's
//                        CPU time (goal >= 50x real time; also the English recogniser on the demo, where it
//                        runs the phones alone: demo_english_x_realtime); baseline: the model
//                        alone (english_speed_vs_gaussian). Quality: frames agreeing with the true visemes
//                        (floors of recognition_test.cpp), on the demo against the annotation, and the
//                        jaw-loudness r of the English track (fails below 0.6).
//   BM_LiveLipClosure    live lip-sync without a transcript (speech/streaming_lipsync.h) of the English test
//                        sentences in held-out voices (test::kHeldOutEnglishVoices), streamed in 100 ms
//                        chunks: the share of true bilabials the lips close on and of other phonemes
//                        closed all the same (speech::LipClosureCount; fails below test::kLiveClosureFloor or
//                        above kLiveFalseClosureCeiling), the demo's two; baseline: the offline model
//                        recogniser (recognizeVisemes, animated) on the same audio (closure_vs_offline).
//                        Cost: the stream's thread CPU per second of audio (the share of a core one live
//                        session's lip-sync takes).
//   BM_JawLoudness       speech::JawLoudness of espeak-ng speech per language, pooled (r_VOICE) and
//                        per sentence (r_VOICE_sentence, the mean); fails below 0.6 (the goal);
//                        baseline: r of the same tracks with the jaw of the visemes alone
//                        (jaw_loudness.weight 0: r_VOICE_visemes_only).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include "speech/align.h"
#include "speech/audio_file.h"
#include "speech/lip_metrics.h"
#include "speech/viseme_recognizer.h"
#include "tests/speech/alignment_eval.h"
#include "tests/speech/live_closure_eval.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace mien;

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

std::optional<std::filesystem::path> demo() {
  return test::sharedData("crystal-ttvs/Demo");
}

speech::AlignmentOptions withMethod(speech::AlignmentMethod method) {
  speech::AlignmentOptions options;
  options.method = method;
  return options;
}

void BM_AlignText(benchmark::State& state) {
  std::vector<speech::Utterance> truths;
  const auto sentences = test::sentences("en");
  double audio_seconds = 0;
  for (const auto& sentence : sentences) {
    truths.push_back(test::espeak().synthesize({.text = sentence, .voice = "en-us+f3", .rate = 140}));
    audio_seconds += truths.back().duration();
  }
  const auto& table = test::speechAssets().table("en");
  double warp_cpu = 0, model_cpu = 0;
  std::vector<double> warp_errors, model_errors;
  for (auto _ : state) {
    warp_errors.clear();
    model_errors.clear();
    for (const auto method :
         {speech::AlignmentMethod::kTemplateWarp, speech::AlignmentMethod::kAcousticModel}) {
      const bool warp = method == speech::AlignmentMethod::kTemplateWarp;
      const double start = threadCpuSeconds();
      for (std::size_t i = 0; i < truths.size(); ++i) {
        const auto aligned = speech::alignText(test::espeak(), {truths[i].sample_rate, truths[i].pcm},
                                               sentences[i], "en-us", withMethod(method));
        const auto e = warp ? test::espeakBoundaryErrors(aligned, truths[i])
                            : test::espeakBoundaryErrorsByViseme(aligned, truths[i], table);
        (warp ? warp_errors : model_errors)
            .insert((warp ? warp_errors : model_errors).end(), e.begin(), e.end());
      }
      (warp ? warp_cpu : model_cpu) += threadCpuSeconds() - start;
    }
  }
  const double iterations = static_cast<double>(state.iterations());
  // Baseline: the template warp of the same audio in the same process.
  state.counters["warp_x_realtime"] = audio_seconds * iterations / warp_cpu;
  state.counters["model_x_realtime"] = audio_seconds * iterations / model_cpu;
  state.counters["model_speed_vs_warp"] = warp_cpu / model_cpu;
  state.counters["espeak_warp_median_ms"] = test::quantile(warp_errors, 0.5) * 1000;
  state.counters["espeak_warp_p90_ms"] = test::quantile(warp_errors, 0.9) * 1000;
  state.counters["espeak_model_median_ms"] = test::quantile(model_errors, 0.5) * 1000;
  state.counters["espeak_model_p90_ms"] = test::quantile(model_errors, 0.9) * 1000;
  if (test::quantile(warp_errors, 0.5) > 0.020 || test::quantile(warp_errors, 0.9) > 0.050)
    state.SkipWithError("template warp of en-us+f3 above its floor");
  if (test::quantile(model_errors, 0.5) > 0.023 || test::quantile(model_errors, 0.9) > 0.068)
    state.SkipWithError("acoustic model on en-us+f3 above its floor");
  if (const auto dir = demo()) {
    const speech::Audio audio = speech::readAudioFile(*dir / "demoEnglish.wav");
    const auto annotation = test::readDemoAnnotation();
    const auto model = test::annotatedBoundaryErrors(
        speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us"), annotation, table);
    const auto warp = test::annotatedBoundaryErrors(
        speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us",
                          withMethod(speech::AlignmentMethod::kTemplateWarp)),
        annotation, table);
    state.counters["demo_model_median_ms"] = test::quantile(model, 0.5) * 1000;
    state.counters["demo_model_p90_ms"] = test::quantile(model, 0.9) * 1000;
    state.counters["demo_warp_median_ms"] = test::quantile(warp, 0.5) * 1000;
    state.counters["demo_warp_p90_ms"] = test::quantile(warp, 0.9) * 1000;
    // The goal, against mien's annotation of the demo (align_test.cpp).
    if (test::quantile(model, 0.5) > 0.020 || test::quantile(model, 0.9) > 0.050)
      state.SkipWithError("alignment of the demo above the goal (20 / 50 ms)");
  }
}
BENCHMARK(BM_AlignText)->Unit(benchmark::kMillisecond)->Iterations(1);

// Frames agreeing with `truth`'s visemes, over all utterances.
double espeakAgreement(const std::vector<speech::Utterance>& truths,
                       const std::vector<std::vector<int>>& recognised) {
  std::size_t same = 0, total = 0;
  for (std::size_t i = 0; i < truths.size(); ++i) {
    const auto expected = speech::timedVisemeFrames(truths[i], test::speechAssets().table("en"), 0.01);
    const std::size_t n = std::min(expected.size(), recognised[i].size());
    for (std::size_t k = 0; k < n; ++k) same += expected[k] == recognised[i][k];
    total += n;
  }
  return static_cast<double>(same) / static_cast<double>(total);
}

void BM_RecognizeVisemes(benchmark::State& state) {
  const speech::VisemeModel model = speech::loadShippedVisemeModel();
  std::vector<speech::Utterance> truths;
  double audio_seconds = 0;
  for (const auto& sentence : test::sentences("en")) {
    truths.push_back(test::espeak().synthesize({.text = sentence, .voice = "en-us+f3"}));
    audio_seconds += truths.back().duration();
  }
  double gaussian_cpu = 1e9, english_cpu = 1e9, best = 1e9;
  std::vector<std::vector<int>> gaussian(truths.size()), english(truths.size());
  for (auto _ : state) {
    const auto start = Clock::now();
    double cpu_start = threadCpuSeconds();
    for (std::size_t i = 0; i < truths.size(); ++i) {
      gaussian[i] = speech::recognizeVisemeFrames(model, {truths[i].sample_rate, truths[i].pcm});
      benchmark::DoNotOptimize(gaussian[i].data());
    }
    gaussian_cpu = std::min(gaussian_cpu, threadCpuSeconds() - cpu_start);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
    cpu_start = threadCpuSeconds();
    for (std::size_t i = 0; i < truths.size(); ++i) {
      english[i] =
          speech::timedVisemeFrames(speech::recognizeSpeech(model, test::speechAssets().table("en"),
                                                            {truths[i].sample_rate, truths[i].pcm}, "en"),
                                    test::speechAssets().table("en"), 0.01);
      benchmark::DoNotOptimize(english[i].data());
    }
    english_cpu = std::min(english_cpu, threadCpuSeconds() - cpu_start);
  }
  speech::JawLoudness jaw;
  for (const auto& truth : truths) {
    const speech::Audio audio{truth.sample_rate, truth.pcm};
    jaw.add(speech::animateUtterance(
                speech::recognizeSpeech(model, test::speechAssets().table("en"), audio, "en"),
                test::speechAssets(), {}, 25.0)
                .faps,
            truth.pcm, truth.sample_rate);
  }
  const double gaussian_agreement = espeakAgreement(truths, gaussian),
               english_agreement = espeakAgreement(truths, english);
  if (gaussian_agreement < 0.72) state.SkipWithError("the model's visemes below their floor on en-us+f3");
  if (english_agreement < 0.72) state.SkipWithError("English recogniser below its floor on en-us+f3");
  if (jaw.r() < 0.6) state.SkipWithError("jaw-loudness r below 0.6");
  state.counters["gaussian_x_realtime"] = audio_seconds / gaussian_cpu;
  state.counters["gaussian_x_realtime_wall"] = audio_seconds / best;
  state.counters["english_x_realtime"] = audio_seconds / english_cpu;
  // Baseline: the Gaussian model on the same audio in the same process.
  state.counters["english_speed_vs_gaussian"] = gaussian_cpu / english_cpu;
  state.counters["english_meets_50x"] = audio_seconds / english_cpu >= 50 ? 1 : 0;
  state.counters["gaussian_frames_agree_pct"] = gaussian_agreement * 100;
  state.counters["english_frames_agree_pct"] = english_agreement * 100;
  state.counters["english_jaw_loudness_r"] = jaw.r();
  if (const auto dir = demo()) {
    const speech::Audio audio = speech::readAudioFile(*dir / "demoEnglish.wav");
    double demo_cpu = 1e9;
    std::vector<int> frames;
    for (int run = 0; run < 3; ++run) {
      const double cpu_start = threadCpuSeconds();
      frames = speech::timedVisemeFrames(
          speech::recognizeSpeech(model, test::speechAssets().table("en"), audio, "en"),
          test::speechAssets().table("en"), 0.01);
      demo_cpu = std::min(demo_cpu, threadCpuSeconds() - cpu_start);
    }
    const double demo_x_realtime = static_cast<double>(audio.pcm.size()) / audio.sample_rate / demo_cpu;
    state.counters["demo_english_x_realtime"] = demo_x_realtime;
    const double agreement = test::knownAgreement(
        frames, test::annotatedVisemeFrames(test::readDemoAnnotation(), frames.size(), 0.01));
    state.counters["demo_english_frames_agree_pct"] = agreement * 100;
    if (agreement < 0.55) state.SkipWithError("English recogniser below its floor on the demo");
  }
}
BENCHMARK(BM_RecognizeVisemes)->Unit(benchmark::kMillisecond);

void BM_LiveLipClosure(benchmark::State& state) {
  std::vector<speech::Utterance> truths;
  double audio_seconds = 0;
  for (const std::string& voice : test::kHeldOutEnglishVoices) {
    for (speech::Utterance& truth : test::englishSpeech(voice)) {
      audio_seconds += truth.duration();
      truths.push_back(std::move(truth));
    }
  }
  speech::LipClosureCount live;
  double cpu = 1e9;
  for (auto _ : state) {
    const double cpu_start = threadCpuSeconds();
    live = test::liveClosures(truths);
    cpu = std::min(cpu, threadCpuSeconds() - cpu_start);
  }
  speech::LipClosureCount offline;
  for (const speech::Utterance& truth : truths) {
    const speech::Audio audio{truth.sample_rate, truth.pcm};
    offline.add(speech::animateUtterance(speech::recognizeVisemes(test::shippedVisemeModel(), audio),
                                         test::speechAssets(), {}, 25.0)
                    .faps,
                test::referenceOf(truth), test::speechAssets().lipsync.visemes().legibility);
  }
  if (live.closedShare() < test::kLiveClosureFloor)
    state.SkipWithError("live bilabial closures below their floor");
  if (live.falseShare() > test::kLiveFalseClosureCeiling)
    state.SkipWithError("live false closures above their ceiling");
  state.counters["bilabials"] = live.bilabials;
  state.counters["closed_pct"] = live.closedShare() * 100;
  state.counters["false_closed_pct"] = live.falseShare() * 100;
  state.counters["offline_closed_pct"] = offline.closedShare() * 100;
  state.counters["offline_false_closed_pct"] = offline.falseShare() * 100;
  // Baseline: the offline Gaussian recogniser on the same audio in the same process.
  state.counters["closure_vs_offline"] =
      offline.closed > 0 ? static_cast<double>(live.closed) / offline.closed : 0;
  state.counters["core_share_per_session"] = cpu / audio_seconds;
  if (const auto dir = demo()) {
    const speech::LipClosureCount count = test::demoLiveClosures(*dir);
    state.counters["demo_bilabials_closed"] = count.closed;
    state.counters["demo_false_closed"] = count.others_closed;
  }
}
BENCHMARK(BM_LiveLipClosure)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_JawLoudness(benchmark::State& state) {
  const std::vector<std::string> voices = {"en-us", "en", "fr", "de", "es"};
  speech::SpeechAssets visemes_only = test::speechAssets();
  speech::VisemeConfig config = visemes_only.lipsync.visemes();
  config.jaw_loudness.weight = 0;
  visemes_only.lipsync = speech::LipSync(config, visemes_only.lipsync.model());
  std::vector<double> pooled_r(voices.size()), sentence_r(voices.size()), baseline_r(voices.size());
  for (auto _ : state) {
    for (std::size_t v = 0; v < voices.size(); ++v) {
      speech::JawLoudness pooled, baseline;
      double sum = 0;
      int count = 0;
      for (const auto& sentence : test::sentences(speech::languageOfVoice(voices[v]))) {
        const auto spoken = speech::speak(test::espeak(), {.text = sentence, .voice = voices[v]},
                                          test::speechAssets(), {}, 25.0);
        const auto& u = spoken.utterance;
        pooled.add(spoken.faps, u.pcm, u.sample_rate);
        sum += speech::jawLoudnessCorrelation(spoken.faps, u.pcm, u.sample_rate);
        ++count;
        baseline.add(speech::animateUtterance(u, visemes_only, {}, 25.0).faps, u.pcm, u.sample_rate);
      }
      pooled_r[v] = pooled.r();
      sentence_r[v] = sum / count;
      baseline_r[v] = baseline.r();
    }
  }
  for (std::size_t v = 0; v < voices.size(); ++v) {
    state.counters["r_" + voices[v]] = pooled_r[v];
    state.counters["r_" + voices[v] + "_sentence"] = sentence_r[v];
    state.counters["r_" + voices[v] + "_visemes_only"] = baseline_r[v];
    if (pooled_r[v] < 0.6 || sentence_r[v] < 0.6) state.SkipWithError("jaw-loudness r below 0.6");
  }
}
BENCHMARK(BM_JawLoudness)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
