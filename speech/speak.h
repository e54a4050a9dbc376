// The one call agent/ makes: text (or external timings) + voice + expression -> audio, a FAP
// track aligned to it to the sample, and the timings.
//
//   speech::SpeechAssets assets = speech::loadShippedSpeechAssets();
//   speech::EspeakEngine espeak;
//   speech::ExpressionInput face = speech::speakingExpression(emotion_faps, assets.articulation, weights);
//   speech::Speech out = speech::speak(espeak, {.text = "Hello", .voice = "en"}, assets, face, 25.0);
//   // out.utterance.pcm (22050 Hz), out.faps (FapSequence), formatTimings(out.utterance, out.plan)
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "face/fap_file.h"
#include "speech/lipsync.h"
#include "speech/speech_config.h"
#include "speech/tts.h"

namespace mien::speech {

// Everything speech reads from config: phoneme tables, visemes, the PCA model, articulation.
struct SpeechAssets {
  std::vector<PhonemeTable> tables;  // one per language
  ArticulationConfig articulation;
  LipSync lipsync;
  // The table of `language`; throws InputError listing the languages there are.
  const PhonemeTable& table(std::string_view language) const;
};

// Loads config/speech/{phonemes-*.yaml, visemes.yaml, articulation.yaml, mouth_pca.json}
// (or the same names in `dir`). Throws InputError naming the bad file.
SpeechAssets loadSpeechAssets(const std::filesystem::path& dir);
SpeechAssets loadShippedSpeechAssets();

// An expression vector as emotion/ hands it over (68 FAPs, FAPU) with no articulation shaping.
ExpressionInput expressionFromFaps(const face::FapValues& faps);
// One expression of the emotion model and its weight in [0, 1] (emotion::Engine::expressionWeights).
struct ExpressionWeight {
  std::string_view name;
  double weight = 0;
};
// The expression the face wears (FAPs from emotion/, FAPU) and how its expressions shape
// articulation: jaw_scale = Σ w·jaw_scale and lip_tension = min(1, Σ w·lip_tension) over the
// `weights` that have a style in `styles`; the others shape nothing.
ExpressionInput speakingExpression(const face::FapValues& faps, const ArticulationConfig& styles,
                                   std::span<const ExpressionWeight> weights);

struct Speech {
  Utterance utterance;     // audio and events
  SpeechPlan plan;         // segments (for timings and analysis)
  face::FapSequence faps;  // frame i at i / fps seconds
};

// Synthesises `request` with `engine` and animates it. Throws InputError for a bad request.
Speech speak(TtsEngine& engine, const TtsRequest& request, const SpeechAssets& assets,
             const ExpressionInput& expression, double fps);
// Animates an utterance that already has audio and timings (external engines).
Speech animateUtterance(Utterance utterance, const SpeechAssets& assets, const ExpressionInput& expression,
                        double fps);

// Walks a training corpus: each non-empty line not starting with '#' is synthesised in the voice of
// the last "voice: NAME" line before it (en before any), at the rate and pitch of the last "rate: N"
// (words per minute, 175 before any) and "pitch: N" (0..100, 50 before any) lines, and handed to
// `use` with the phoneme table of its language. Throws InputError naming `where` when a voice's
// language has no table, `where(): line 7 rate, expected a whole number but got "fast"` for a rate or
// pitch that is not one, and the engine's errors for a value out of its range.
void forEachCorpusUtterance(TtsEngine& engine, std::string_view corpus,
                            const std::vector<PhonemeTable>& tables, std::string_view where,
                            const std::function<void(const Utterance&, const PhonemeTable&)>& use);

// Training frames for the PCA from text: each non-empty line of `corpus` (lines starting with
// '#' are comments; "voice: XX" switches the voice) is synthesised and co-articulated in FAP
// space from the viseme targets, sampled at `fps`. Rows: frames, columns: speechFaps().
std::vector<double> corpusTrainingFrames(TtsEngine& engine, std::string_view corpus,
                                         const VisemeConfig& visemes, const std::vector<PhonemeTable>& tables,
                                         double fps);

}  // namespace mien::speech
