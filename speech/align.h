// Forced alignment: the phonemes of a known text timed on recorded speech.
//
// Two methods, chosen by the language of the voice (AlignmentMethod::kByLanguage):
//
// English: PocketSphinx's US English acoustic model (speech/sphinx.h). Each word of the text takes
// its CMU dictionary pronunciations (cmudict-en-us.dict, the model's own lexicon; a word not in it
// takes espeak-ng's phonemes of it in ARPAbet); the decoder's best path through a grammar that is
// exactly those phones, with an optional silence between words, times every phone in 10 ms frames.
// Phones become the espeak-ng English mnemonics of the same sound (speech::espeakOfArpabet), words
// and the one sentence come from the text. Why: the model is trained on human speech, so it places
// boundaries where a human voice has them (bursts, voicing onsets, nasal edges) rather than where
// espeak-ng's formant voice has them; tests/speech/align_test.cpp measures both methods on the same
// audio. When no path survives (speech that is not the text), the template warp below is used.
//
// French, German, Spanish (and any language espeak-ng speaks): the template warp, dynamic time
// warping against espeak-ng's own rendering of the same text.
//   1. espeak-ng phonemises and synthesises `text` (the template); its phoneme events give
//      exact template times (speech/espeak_engine.h).
//   2. The template is re-synthesised at the speaking rate of the audio: the rate (words per
//      minute) is scaled by the ratio of the two voiced extents (frames within 35 dB of the
//      loudest), so that the warp stays near the diagonal.
//   3. MFCCs (speech/mfcc.h; c0..c12 and deltas, normalised per utterance over each voiced extent
//      plus 100 ms) of both, every `step` seconds.
//   4. DTW (Sakoe & Chiba 1978, "Dynamic programming algorithm optimization for spoken word
//      recognition", IEEE Trans. ASSP 26(1)): symmetric steps (1,0), (0,1) with weight 1 plus
//      `step_penalty` and (1,1) with weight 2, Euclidean frame distance, within a band of
//      ±min(`band_fixed` + `band_share` · length, `band_max`) around the diagonal of the two extents. The
//      penalty keeps a template phoneme from collapsing onto one audio frame where the two voices differ.
//   4b. Pauses of the speaker's that the template lacks (silences of 120 ms or more inside the
//      voiced extent) become SSML breaks after the template word whose end the first warp maps
//      nearest, and the template is rendered and warped once more.
//   5. Every template phoneme and word boundary goes through the warp path: a template frame maps
//      to the mean audio frame the path pairs with it, linearly interpolated between frames;
//      times outside the voiced extents are shifted with their nearer end.
// Why this where PocketSphinx has no model: it needs no acoustic model, so it works for every
// language espeak-ng speaks (mien's en, fr, de, es alike), with
// exactly the phonemes the phoneme tables know; the warp carries espeak-ng's phoneme durations
// over, so short phonemes keep plausible lengths where the acoustics are ambiguous. Its limit:
// espeak-ng's formant voice is far from a human one, so within a stretch of similar sounds (a
// liquid and a diphthong, "lightly") a boundary can drift by a phoneme.
#pragma once

#include <string>
#include <string_view>

#include "speech/tts.h"
#include "speech/wav.h"

namespace mien::speech {

class EspeakEngine;

enum class AlignmentMethod {
  kByLanguage,    // English: kAcousticModel; any other language: kTemplateWarp
  kTemplateWarp,  // DTW against espeak-ng's rendering of the text
  kAcousticModel  // PocketSphinx's US English model (English text only)
};

struct AlignmentOptions {
  AlignmentMethod method = AlignmentMethod::kByLanguage;
  // The template warp's parameters:
  double step = 0.005;       // seconds between feature frames
  double band_fixed = 0.3;   // seconds of band either side of the diagonal
  double band_share = 0.15;  // plus this share of the longer voiced extent
  double band_max = 3;       // seconds: the band's half-width at most (memory: 1 byte per cell)
  int template_rate = 175;   // words per minute of the first template
  double step_penalty = 1;   // added to each (1,0) or (0,1) step; frames of two voices lie about 5 apart
};

// The phonemes (espeak-ng mnemonics) and words of `text` for `voice`, timed on `audio`; the
// utterance carries `audio` (its pcm and sample rate). Throws InputError for a bad voice or text
// (`speech::alignText(): text, expected words espeak-ng speaks but got "..."`), for
// `speech::alignText(): audio, expected speech (a frame within 35 dB of the loudest) but got silence`, and
// (English) speech::findSphinxModel's when the PocketSphinx model is not installed.
Utterance alignText(EspeakEngine& espeak, const Audio& audio, std::string_view text, const std::string& voice,
                    const AlignmentOptions& options = {});

}  // namespace mien::speech
