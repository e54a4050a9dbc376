// Any voice: lip-sync of audio that did not come from espeak-ng's events, each figure against a
// baseline measured in the same run.
//   BM_AlignText         forced alignment (speech/align.h) of the Crystal TTVS demo and of en-us+f3
//                        speech at 140 wpm; baseline: the audio's duration (x_realtime). Quality:
//                        median and 90th percentile boundary error (goal 20 / 50 ms); fails above
//                        the floors of align_test.cpp.
//   BM_RecognizeVisemes  audio-only visemes (speech/viseme_recognizer.h) on one thread; baseline: the
//                        audio's duration (goal >= 50x real time), against the thread's CPU time
//                        (x_realtime) and the wall clock (x_realtime_wall, lower on a loaded machine).
//                        Quality: frames agreeing with the true visemes on en-us+f3 (goal 70 %), jaw-loudness
//                        r of the track.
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

void BM_AlignText(benchmark::State& state) {
  std::vector<speech::Utterance> truths;
  for (const auto& sentence : test::sentences("en"))
    truths.push_back(test::espeak().synthesize({.text = sentence, .voice = "en-us+f3", .rate = 140}));
  const auto sentences = test::sentences("en");
  double seconds = 0, audio_seconds = 0;
  std::vector<double> espeak_errors, demo_errors;
  for (auto _ : state) {
    espeak_errors.clear();
    demo_errors.clear();
    audio_seconds = 0;
    const auto start = Clock::now();
    for (std::size_t i = 0; i < truths.size(); ++i) {
      const auto aligned =
          speech::alignText(test::espeak(), {truths[i].sample_rate, truths[i].pcm}, sentences[i], "en-us");
      const auto e = test::espeakBoundaryErrors(aligned, truths[i]);
      espeak_errors.insert(espeak_errors.end(), e.begin(), e.end());
      audio_seconds += truths[i].duration();
    }
    if (const auto dir = demo()) {
      const speech::Audio audio = speech::readAudioFile(*dir / "demoEnglish.wav");
      const auto aligned = speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us");
      demo_errors = test::demoBoundaryErrors(aligned, test::readDemoReference(*dir / "demoEnglish.txt"),
                                             test::speechAssets().table("en"));
      audio_seconds += aligned.duration();
    }
    seconds += std::chrono::duration<double>(Clock::now() - start).count();
  }
  const double espeak_median = test::quantile(espeak_errors, 0.5),
               espeak_p90 = test::quantile(espeak_errors, 0.9);
  if (espeak_median > 0.020 || espeak_p90 > 0.050)
    state.SkipWithError("alignment of en-us+f3 above its floor");
  state.counters["x_realtime"] = audio_seconds * static_cast<double>(state.iterations()) / seconds;
  state.counters["espeak_median_ms"] = espeak_median * 1000;
  state.counters["espeak_p90_ms"] = espeak_p90 * 1000;
  if (!demo_errors.empty()) {
    const double median = test::quantile(demo_errors, 0.5), p90 = test::quantile(demo_errors, 0.9);
    if (median > 0.265 || p90 > 0.430) state.SkipWithError("alignment of the demo above its floor");
    state.counters["demo_median_ms"] = median * 1000;
    state.counters["demo_p90_ms"] = p90 * 1000;
  }
}
BENCHMARK(BM_AlignText)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_RecognizeVisemes(benchmark::State& state) {
  const speech::VisemeModel model = speech::loadShippedVisemeModel();
  std::vector<speech::Utterance> truths;
  double audio_seconds = 0;
  for (const auto& sentence : test::sentences("en")) {
    truths.push_back(test::espeak().synthesize({.text = sentence, .voice = "en-us+f3"}));
    audio_seconds += truths.back().duration();
  }
  double best = 1e9, best_cpu = 1e9;
  std::vector<std::vector<int>> recognised(truths.size());
  for (auto _ : state) {
    const auto start = Clock::now();
    const double cpu_start = threadCpuSeconds();
    for (std::size_t i = 0; i < truths.size(); ++i) {
      recognised[i] = speech::recognizeVisemeFrames(model, {truths[i].sample_rate, truths[i].pcm});
      benchmark::DoNotOptimize(recognised[i].data());
    }
    best_cpu = std::min(best_cpu, threadCpuSeconds() - cpu_start);
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::size_t same = 0, total = 0;
  speech::JawLoudness jaw;
  for (std::size_t i = 0; i < truths.size(); ++i) {
    const auto expected = speech::timedVisemeFrames(truths[i], test::speechAssets().table("en"), model.step);
    const std::size_t n = std::min(expected.size(), recognised[i].size());
    for (std::size_t k = 0; k < n; ++k) same += expected[k] == recognised[i][k];
    total += n;
    const speech::Audio audio{truths[i].sample_rate, truths[i].pcm};
    jaw.add(
        speech::animateUtterance(speech::recognizeVisemes(model, audio), test::speechAssets(), {}, 25.0).faps,
        truths[i].pcm, truths[i].sample_rate);
  }
  const double agreement = static_cast<double>(same) / static_cast<double>(total);
  if (agreement < 0.48) state.SkipWithError("audio-only visemes below their floor");
  state.counters["x_realtime"] = audio_seconds / best_cpu;
  state.counters["x_realtime_wall"] = audio_seconds / best;
  state.counters["meets_50x"] = audio_seconds / best_cpu >= 50 ? 1 : 0;
  state.counters["frames_agree_pct"] = agreement * 100;
  state.counters["jaw_loudness_r"] = jaw.r();
}
BENCHMARK(BM_RecognizeVisemes)->Unit(benchmark::kMillisecond);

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

BENCHMARK_MAIN();
