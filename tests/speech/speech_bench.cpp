// Speech benchmarks, each against a baseline measured in the same run:
//   BM_TextToFapTrack        phonemes -> visemes -> co-articulated, expression-blended FAP track at
//                            25 fps, synthesis excluded; baseline: the audio's own duration (target
//                            >= 2000x real time). Quality: the worst bilabial gap, % of MNS0.
//   BM_SpeakIncludingEspeak  speak() = espeak-ng + the above; baseline: espeak-ng alone on the same
//                            sentences, interleaved in the same loop (target <= 1.3x).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "speech/espeak_engine.h"
#include "speech/lip_metrics.h"
#include "speech/speak.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace mien;

std::vector<std::string> englishSentences() {
  std::ifstream stream(std::string(MIEN_TEST_DATA) + "/speech/sentences-en.txt");
  std::vector<std::string> out;
  for (std::string line; std::getline(stream, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

const speech::SpeechAssets& assets() {
  static const speech::SpeechAssets value = speech::loadShippedSpeechAssets();
  return value;
}

speech::EspeakEngine& espeak() {
  static speech::EspeakEngine engine;
  return engine;
}

// Worst |inner-lip gap| at the middle of every p, b, m of a track, % of MNS0.
double worstClosure(const speech::Speech& spoken, const speech::ExpressionInput& expression) {
  double worst = 0;
  for (const auto& p : spoken.utterance.phonemes) {
    if (p.phoneme != "p" && p.phoneme != "b" && p.phoneme != "m") continue;
    face::FapFrame frame;
    assets().lipsync.frame(spoken.plan,
                           spoken.utterance.seconds(p.start) + 0.5 * spoken.utterance.seconds(p.duration),
                           expression, frame);
    worst = std::max(worst, std::abs(speech::innerLipGap(frame.values, 0, 0)) / 1024.0 * 100.0);
  }
  return worst;
}

void BM_TextToFapTrack(benchmark::State& state) {
  std::vector<speech::Utterance> utterances;
  double audio_seconds = 0;
  for (const auto& sentence : englishSentences()) {
    utterances.push_back(espeak().synthesize({.text = sentence, .voice = "en-us"}));
    audio_seconds += utterances.back().duration();
  }
  const auto joy = test::ekmanExpression("joy");
  double best = 1e9;
  std::vector<speech::Speech> tracks(utterances.size());
  for (auto _ : state) {
    const auto start = Clock::now();
    for (std::size_t i = 0; i < utterances.size(); ++i) {
      tracks[i] = speech::animateUtterance(utterances[i], assets(), joy, 25.0);
      benchmark::DoNotOptimize(tracks[i].faps.frames.data());
    }
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  // The result: every track as long as its audio to a frame, and every bilabial closed under joy.
  double worst_gap = 0;
  for (const auto& spoken : tracks) {
    if (std::abs(spoken.faps.duration() - spoken.utterance.duration()) > 1.0 / 25.0) {
      state.SkipWithError("track duration differs from the audio's by more than a frame");
      return;
    }
    worst_gap = std::max(worst_gap, worstClosure(spoken, joy));
  }
  if (worst_gap > 5.0) state.SkipWithError("a bilabial stayed open under joy");
  state.counters["audio_s"] = audio_seconds;
  state.counters["x_realtime"] = audio_seconds / best;
  state.counters["meets_2000x"] = audio_seconds / best >= 2000 ? 1 : 0;
  state.counters["bilabial_gap_pct_mns0"] = worst_gap;
}
BENCHMARK(BM_TextToFapTrack)->Unit(benchmark::kMillisecond);

void BM_SpeakIncludingEspeak(benchmark::State& state) {
  const auto sentences = englishSentences();
  espeak().synthesize({.text = "warm up", .voice = "en-us"});
  double espeak_total = 0, speak_total = 0, audio_seconds = 0;
  double r_sum = 0;
  for (auto _ : state) {
    audio_seconds = 0;
    for (const auto& sentence : sentences) {
      auto start = Clock::now();
      const auto alone = espeak().synthesize({.text = sentence, .voice = "en-us"});
      espeak_total += std::chrono::duration<double>(Clock::now() - start).count();
      start = Clock::now();
      const auto spoken = speech::speak(espeak(), {.text = sentence, .voice = "en-us"}, assets(), {}, 25.0);
      speak_total += std::chrono::duration<double>(Clock::now() - start).count();
      audio_seconds += spoken.utterance.duration();
      // Same text, same engine: the audio agrees within espeak-ng's own drift (docs/platform.md §1.4:
      // a repeated text comes out about 3 % longer than its first synthesis).
      if (std::abs(static_cast<double>(alone.pcm.size()) - static_cast<double>(spoken.utterance.pcm.size())) >
          0.05 * static_cast<double>(alone.pcm.size())) {
        state.SkipWithError("speak() audio differs from espeak-ng's own");
        return;
      }
      state.PauseTiming();
      // Quality figure: jaw against loudness on this sentence (Pearson r), averaged.
      r_sum += speech::jawLoudnessCorrelation(spoken.faps, spoken.utterance.pcm, spoken.utterance.sample_rate);
      state.ResumeTiming();
    }
  }
  const double ratio = speak_total / espeak_total;
  state.counters["audio_s"] = audio_seconds;
  state.counters["x_espeak_alone"] = ratio;
  state.counters["meets_1.3x"] = ratio <= 1.3 ? 1 : 0;
  state.counters["espeak_x_realtime"] =
      audio_seconds * static_cast<double>(state.iterations()) / espeak_total;
  state.counters["jaw_loudness_r"] = r_sum / static_cast<double>(state.iterations() * sentences.size());
}
BENCHMARK(BM_SpeakIncludingEspeak)->Unit(benchmark::kMillisecond);

}  // namespace
