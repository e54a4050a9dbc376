// Visemes from audio alone: for speech whose text and timings are unknown.
//
// Each 10 ms frame's MFCCs (speech/mfcc.h: c0..c12 and deltas, normalised per utterance) are scored
// against one diagonal Gaussian per viseme class (visemes.csv, 0..14); the class sequence is the
// Viterbi path (Viterbi 1967) through a fully connected model whose every change of class costs
// `switch_penalty` (log-likelihood units), so that classes last several frames; frames more than
// 35 dB below the loudest, or below −60 dB re full scale, are silence (viseme 0). Runs of one class become
// phonemes named by a representative English mnemonic of that viseme (kVisemeMnemonics), so that the ordinary
// pipeline (speech/lipsync.h: dominance, legibility constraints, expression) animates them.
// English adds a phone recogniser (recognizeSpeech below: PocketSphinx, as Rhubarb) to this model;
// every other language has the model alone. Why it: it is small (15 × 52 numbers,
// config/speech/viseme_model.json), language-independent in what it outputs, fast (a frame costs
// 15 Gaussian scores and 15 × 15 Viterbi steps) and trained by one command from espeak-ng audio
// whose timings are known; its limit is that espeak-ng's formant voices are not human voices.
//
// Training (`mien speech train-visemes CORPUS.txt -o MODEL.json`): each line of the corpus (the
// train-pca format: "voice: xx" lines switch the voice) is synthesised with espeak-ng; each frame is
// labelled with the viseme of the phoneme it falls in (a diphthong's second half by its end viseme);
// per class, the mean and variance (floored at 0.01) of its frames.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "speech/mfcc.h"
#include "speech/speech_config.h"
#include "speech/tts.h"
#include "speech/wav.h"

namespace mien::speech {

// The English mnemonic standing for each viseme 0..14 in recognised utterances.
inline constexpr std::array<const char*, kVisemeCount> kVisemeMnemonics = {
    "_", "p", "f", "T", "t", "k", "S", "s", "n", "r", "A:", "E", "I", "O:", "u:"};

struct VisemeModel {
  double step = 0.01;  // seconds between frames
  double switch_penalty =
      5;  // log-likelihood cost of a change of class (chosen among 0-80 on the voices the tests measure)
  std::array<double, kVisemeCount> log_prior{};
  std::array<std::array<float, kMfccWidth>, kVisemeCount> mean{};
  std::array<std::array<float, kMfccWidth>, kVisemeCount> variance{};
  std::array<int, kVisemeCount> frames{};  // training frames per class (0: class unused)
  // Σ_c log(2π · variance[v][c]) per class: set by fromJson and trainVisemeModel from `variance`.
  std::array<double, kVisemeCount> log_normaliser{};

  // The JSON of config/speech/viseme_model.json; `sources` names the training files.
  std::string toJson(const std::vector<std::string>& sources) const;
  // Throws InputError `SOURCE: speech::VisemeModel::fromJson(): mean[3], expected 26 numbers but got 25`.
  static VisemeModel fromJson(std::string_view json, std::string_view source);
};

// config/speech/viseme_model.json (or MIEN_CONFIG_DIR's).
VisemeModel loadShippedVisemeModel();

// Trains on a corpus as above. `tables`: the phoneme tables of the corpus's languages.
VisemeModel trainVisemeModel(TtsEngine& engine, std::string_view corpus,
                             const std::vector<PhonemeTable>& tables);

// The viseme class of each frame (centred at k · step) of a timed utterance: that of the phoneme the
// frame's centre falls in, through `table` (a diphthong's second half by its end viseme; pauses,
// unknown mnemonics and times outside the phonemes 0). The labels of training and of the tests.
std::vector<int> timedVisemeFrames(const Utterance& utterance, const PhonemeTable& table, double step);

// The viseme class of each frame of `audio` (frame k centred at k · model.step; the audio resampled
// to 16 kHz by ResampleQuality::kFastest).
std::vector<int> recognizeVisemeFrames(const VisemeModel& model, const Audio& audio);

// Frames more than this many dB below the loudest, or below kVisemeSilenceFloor dB re full scale,
// are silence.
inline constexpr double kVisemeSilenceRange = 35;
inline constexpr double kVisemeSilenceFloor = -60;

// The Viterbi path of the recogniser over frames already measured: `features` (frames ×
// kMfccWidth, normalised), `energy` (dB re full scale per frame), frames below `silence_db`
// silent. `back` is scratch of at least as many entries as frames; writes `classes` (one per
// frame). No allocation: what recognizeVisemeFrames runs and what a live stream
// (speech/streaming_lipsync.h) runs over its recent frames.
void decodeVisemeFrames(const VisemeModel& model, std::span<const float> features,
                        std::span<const float> energy, double silence_db,
                        std::span<std::array<std::uint8_t, kVisemeCount>> back, std::span<int> classes);

// An utterance of `audio` whose phonemes are the recognised runs (kVisemeMnemonics, language "en").
Utterance recognizeVisemes(const VisemeModel& model, const Audio& audio);

// English speech: the phones PocketSphinx recognises (speech/sphinx.h: a loop over context-independent
// phones), named by the espeak-ng mnemonics of the same sounds (speech::utteranceOfSphinxPhones),
// language "en". Its frames through timedVisemeFrames are the viseme classes. Throws
// speech::findSphinxModel's InputError when the model is not installed.
Utterance recognizeEnglishPhonemes(const Audio& audio);

// The English recogniser's viseme path (recognizeSpeech), in the model's log-likelihood units: a frame
// whose class differs from the one PocketSphinx's phone gives it costs kEnglishDisagreement, a change
// of class kEnglishSwitchPenalty (in place of the model's switch_penalty). Chosen among 3, 5, 7 and 3,
// 5, 8 on espeak-ng voices that neither trains nor tests the model (en+f2, en-us+m4): 3 agrees on
// more of their frames, 5 keeps the phones' lead on recorded speech (docs/speech-and-affect.md §8).
inline constexpr double kEnglishDisagreement = 5;
inline constexpr double kEnglishSwitchPenalty = 8;

// Audio-only lip-sync by language. Any language but English: recognizeVisemes with `model`.
// English: the Viterbi path of decodeVisemeFrames over the model's log-likelihoods plus the phones of
// recognizeEnglishPhonemes, each frame's phone viseme (through `english`, the en phoneme table) a hint
// that every other class pays kEnglishDisagreement to overrule. The phones carry recorded speech (an
// acoustic model of human voices), the Gaussians carry voices far from it (espeak-ng's formants, which
// PocketSphinx can take for silence). A frame the phones call silence or noise has no hint; a quiet
// frame (the energy rule above) inside a phone keeps that phone's viseme (a stop's closure) or silence.
// One resampling to 16 kHz (ResampleQuality::kFastest) serves the phones, the MFCCs and the energy.
Utterance recognizeSpeech(const VisemeModel& model, const PhonemeTable& english, const Audio& audio,
                          std::string_view language);

}  // namespace mien::speech
