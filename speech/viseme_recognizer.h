// Visemes from audio alone: for speech whose text and timings are unknown.
//
// The frame classifier is the "LDA + GMM" front end of HMM recognisers (Haeb-Umbach and Ney 1992,
// "Linear discriminant analysis for improved large vocabulary continuous speech recognition",
// ICASSP; Kaldi's splice + LDA recipe, Povey et al. 2011, "The Kaldi speech recognition toolkit",
// ASRU), over the viseme classes (visemes.csv, 0..14):
//   * each 10 ms frame's cepstra c0..c12 (speech/mfcc.h, normalised per utterance) are spliced with
//     those of the `context` frames either side (the first and last frame repeated past the
//     edges): 13 · (2 · context + 1) numbers;
//   * Fisher's linear discriminant projects them to `dims` numbers: the generalised eigenvectors of
//     the between-class scatter against the within-class scatter of the corpus's phonemes (each
//     language's mnemonics, a diphthong's halves apart: finer classes than the 15 visemes, whose
//     scatter has at most 14 directions), so that the projection whitens the within-phoneme spread;
//   * each viseme class is a mixture of up to `components` diagonal Gaussians over the projection
//     (grown by splitting, each split followed by EM iterations: the HTK Book 3.4 §8.5 and
//     HHEd's MU), plus the class's log prior.
// The class sequence is the Viterbi path (Viterbi 1967) through a fully connected model whose
// every change of class costs `switch_penalty` (log-likelihood units), so that classes last several
// frames; frames more than 35 dB below the loudest, or below −60 dB re full scale, are silence
// (viseme 0). Runs of one class become phonemes named by a representative English mnemonic of that
// viseme (kVisemeMnemonics), so that the ordinary pipeline (speech/lipsync.h: dominance, legibility
// constraints, expression) animates them.
// English adds a phone recogniser (recognizeSpeech below: PocketSphinx, as Rhubarb) to this model;
// every other language has the model alone. Why this classifier: the spliced frames see a phoneme's
// transitions (formant motion, a stop's burst after its closure) that one frame and its deltas do
// not, the projection keeps what separates phonemes and drops what separates voices, and it stays
// small (config/speech/viseme_model.json) and fast: a frame costs one dims × 13 · (2 · context + 1)
// projection and 15 · components diagonal Gaussians of `dims` numbers, then 15 × 15 Viterbi steps.
// Its limit is the training audio: espeak-ng's formant voices are not human voices.
//
// Training (`mien speech train-visemes CORPUS.txt -o MODEL.json`): each line of the corpus (the
// train-pca format: "voice: xx" lines switch the voice, "rate:" and "pitch:" lines set espeak-ng's)
// is synthesised with espeak-ng; each frame louder than the silence rule is labelled with the viseme
// and the phoneme it falls in (a diphthong's second half by its end viseme); the projection from the
// phonemes' scatter; per class, its mixture (variances floored at 0.01, the projection's
// within-phoneme variance being about 1) and its share of the frames as the prior.
#pragma once

#include <array>
#include <cstdint>
#include <span>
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

// Bounds of the model's sizes (its arrays are fixed, so that scoring a frame allocates nothing).
inline constexpr int kVisemeMaxContext = 6;      // frames spliced on either side
inline constexpr int kVisemeMaxDims = 40;        // numbers after the projection
inline constexpr int kVisemeMaxComponents = 16;  // Gaussians per class
inline constexpr int kVisemeMaxSpliced = kMfccCepstra * (2 * kVisemeMaxContext + 1);

// How trainVisemeModel sizes the model (the shipped one: these defaults).
// Chosen on en+f2 and en-us+m4 (the model alone, each at its best switch penalty): context 4,
// 24 numbers, 4 Gaussians agree on 76.3 % of their frames; 5, 24, 8 on 80.2 %; 4, 32, 8 on 80.4 %;
// 5, 32, 16 on 83.4 %; 4, 40, 16 on 84.5 %.
struct VisemeTraining {
  int context = 4;      // frames either side, 0..kVisemeMaxContext
  int dims = 40;        // 1..kVisemeMaxDims, at most the spliced width
  int components = 16;  // 1..kVisemeMaxComponents (a power of two: grown by splitting)
  int iterations = 5;   // EM iterations after each split
};

struct VisemeModel {
  double step = 0.01;  // seconds between frames
  // Log-likelihood cost of a change of class: chosen among 1-20 on en+f2 and en-us+m4 (voices that
  // neither train nor test the model; 12 agrees on the most of their frames).
  double switch_penalty = 12;
  int context = 4;      // frames spliced on either side of a frame
  int dims = 40;        // numbers after the projection
  int components = 16;  // Gaussians per class (a class with few frames may use fewer: weight 0)
  // The projection y = projection · (x − projection_mean), x the spliced cepstra
  // (13 · (2 · context + 1) numbers, frame −context first); rows 0..dims−1 of projection are used.
  std::array<float, kVisemeMaxSpliced> projection_mean{};
  std::array<std::array<float, kVisemeMaxSpliced>, kVisemeMaxDims> projection{};
  std::array<double, kVisemeCount> log_prior{};
  std::array<int, kVisemeCount> frames{};  // training frames per class (0: class unused)
  struct Component {
    double weight = 0;  // share of the class's mixture (0: unused)
    std::array<float, kVisemeMaxDims> mean{}, variance{};
    double log_normaliser = 0;  // log weight − ½ Σ_d log(2π · variance[d]): set from the above
  };
  std::array<std::array<Component, kVisemeMaxComponents>, kVisemeCount> mixture{};

  int splicedWidth() const { return kMfccCepstra * (2 * context + 1); }
  // The JSON of config/speech/viseme_model.json; `sources` names the training files.
  std::string toJson(const std::vector<std::string>& sources) const;
  // Throws InputError `SOURCE: speech::VisemeModel::fromJson(): classes[3].components[1].mean, expected
  // 24 numbers but got 25` (and likewise for every field: its path, what it must be).
  static VisemeModel fromJson(std::string_view json, std::string_view source);
};

// The log-likelihood of each class (log prior included; −∞ for a class without frames) at frame
// `k` of `features` (frames × kMfccWidth, normalised; the cepstra of frames k − context .. k +
// context, clamped to the span, are spliced). No allocation.
void visemeFrameScores(const VisemeModel& model, std::span<const float> features, std::size_t k,
                       std::array<double, kVisemeCount>& scores);

// config/speech/viseme_model.json (or MIEN_CONFIG_DIR's).
VisemeModel loadShippedVisemeModel();

// Trains on a corpus as above. `tables`: the phoneme tables of the corpus's languages.
// Throws InputError `speech::trainVisemeModel(): training.dims, expected 1 to 32 and at most the
// spliced width but got 40` for sizes out of bounds.
VisemeModel trainVisemeModel(TtsEngine& engine, std::string_view corpus,
                             const std::vector<PhonemeTable>& tables, const VisemeTraining& training = {});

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

// How well the model explains `audio`: the mean, over the frames louder than the silence rule, of
// the best class's score (visemeFrameScores); −∞ for audio with no such frame.
double visemeModelFit(const VisemeModel& model, const Audio& audio);

// The English recogniser (recognizeSpeech), in the model's log-likelihood units. Audio that the model
// fits (visemeModelFit at least kEnglishModelFit): the Viterbi path of the model, a frame whose class
// differs from the one PocketSphinx's phone gives it paying kEnglishDisagreement, a change of class
// kEnglishSwitchPenalty (in place of the model's switch_penalty). Both were chosen among 0-3 and
// 5-12 on espeak-ng voices that neither train nor test the model (en+f2, en-us+m4): every cost from 0
// to 1 with a change cost of 8 or 12 agrees on 84.4-84.5 % of their frames, and the largest cost
// among them keeps the most of the phones. Audio it fits less (a human voice, far from espeak-ng's
// formants): PocketSphinx's phones alone. kEnglishModelFit is the lowest fit of a test sentence in
// those two voices (−59.5) less the spread of their fits (12.0), so that the gate is set by them
// alone (docs/speech-and-affect.md §8).
inline constexpr double kEnglishDisagreement = 1;
inline constexpr double kEnglishSwitchPenalty = 8;
inline constexpr double kEnglishModelFit = -71.5;

// Audio-only lip-sync by language. Any language but English: recognizeVisemes with `model`.
// English: when the model fits the audio (above), the Viterbi path of decodeVisemeFrames over the
// model's log-likelihoods plus the phones of recognizeEnglishPhonemes, each frame's phone viseme
// (through `english`, the en phoneme table) a hint that every other class pays kEnglishDisagreement
// to overrule; a frame the phones call silence or noise has no hint; a quiet frame (the energy rule
// above) inside a phone keeps that phone's viseme (a stop's closure) or silence. When it does not,
// the phones alone (recognizeEnglishPhonemes): they carry recorded speech (an acoustic model of
// human voices), the model carries espeak-ng's formant voices, which PocketSphinx can take for
// silence. One resampling to 16 kHz (ResampleQuality::kFastest) serves the phones, the MFCCs and the
// energy.
Utterance recognizeSpeech(const VisemeModel& model, const PhonemeTable& english, const Audio& audio,
                          std::string_view language);

}  // namespace mien::speech
