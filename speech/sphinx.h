// PocketSphinx (Huggins-Daines et al. 2006, "PocketSphinx: a free, real-time continuous speech
// recognition system for hand-held devices", ICASSP) with the US English acoustic model that Debian
// ships (packages libpocketsphinx-dev, pocketsphinx-en-us 0.8+5prealpha: a 5000-senone PTM model of
// 39 ARPAbet phones plus silence over 16 kHz audio, 10 ms frames). PocketSphinx is linked here and
// nowhere else; its model is found at run time, never downloaded.
//
// Two uses:
//   * forced alignment: a dictionary whose words are single phones and a JSGF grammar that is the
//     text's phone sequence, each word's CMU dictionary pronunciations as alternatives and an
//     optional silence between words (no other filler); the decoder's best path through it times
//     every phone;
//   * audio-only phone recognition: the allphone search over context-independent phones, as Rhubarb
//     Lip Sync does (Wolf 2016, github.com/DanielSWolf/rhubarb-lip-sync), but with no phonetic
//     language model (sphinxRecognizePhones says why).
// Both run on one process-wide decoder each, created on first use and guarded by a mutex, so callers
// on any thread may share them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "speech/tts.h"
#include "speech/wav.h"

namespace mien::speech {

// The files of the model.
struct SphinxModelFiles {
  std::filesystem::path acoustic;    // the acoustic model folder (mdef, means, variances ...)
  std::filesystem::path dictionary;  // cmudict-en-us.dict: words and their ARPAbet pronunciations
};

// The model in `dir`; empty means $MIEN_POCKETSPHINX_MODEL, else Debian's
// /usr/share/pocketsphinx/model/en-us. Throws InputError
// `speech::findSphinxModel(): PocketSphinx model, expected a folder with en-us/mdef and
//  cmudict-en-us.dict (Debian package pocketsphinx-en-us) but got DIR`.
SphinxModelFiles findSphinxModel(const std::filesystem::path& dir = {});

// Pronunciations of one word, each a sequence of ARPAbet phones in upper case ("HH", "AH", "L", "OW").
using Pronunciations = std::vector<std::vector<std::string>>;

// The CMU dictionary's pronunciations of each of `words` (matched lower-case), in the dictionary's
// order; none for a word not in it. One pass over the dictionary file.
std::vector<Pronunciations> cmuPronunciations(const std::vector<std::string>& words);

// A phone timed by the decoder: ARPAbet in upper case, "SIL" for silence.
struct SphinxPhone {
  std::string phone;
  std::size_t word = 0;  // index of the word it belongs to (alignment only; silence: the word before it)
  double start = 0;      // seconds
  double end = 0;        // seconds, exclusive
};

// Forced alignment of `words` (each with one or more pronunciations, in spoken order) on `audio`
// (any sample rate; resampled to 16 kHz). Phones and silences cover the audio contiguously; empty
// when no path through the grammar survives the beams (speech that is not the text).
std::vector<SphinxPhone> sphinxAlign(const Audio& audio, const std::vector<Pronunciations>& words);

// Phones recognised in `audio` (any sample rate) with no text: ARPAbet, "SIL", or "NOISE" for the
// model's noise fillers; contiguous over the audio. A phone loop over the model's context-independent
// phones with no phonetic language model (any phone may follow any other).
std::vector<SphinxPhone> sphinxRecognizePhones(const Audio& audio);

// An utterance of `audio` (its pcm and rate, language "en") whose phonemes are `phones` named by their
// espeak-ng English mnemonics (espeakOfArpabet; silence, noise and unknown phones "_:"), timed in
// samples and clamped to the audio; phones shorter than a sample are left out. `kept` (when given)
// receives the index in `phones` of each phoneme. No words or sentences.
Utterance utteranceOfSphinxPhones(const Audio& audio, const std::vector<SphinxPhone>& phones,
                                  std::vector<std::size_t>* kept = nullptr);

// The espeak-ng English mnemonic of an ARPAbet phone, as the shipped en phoneme table names the same
// sound ("AA" -> "A:", "AH" -> "@", "SIL" and "NOISE" -> "_"); empty for anything else.
std::string_view espeakOfArpabet(std::string_view phone);

// The ARPAbet phones of an espeak-ng English mnemonic ("aI" -> AY, "i@" -> IY AH); stress and
// variant marks (a trailing digit, #, /, - or ^) ignored; none for pauses and marks without sound.
std::vector<std::string> arpabetOfEspeak(std::string_view mnemonic);

}  // namespace mien::speech
