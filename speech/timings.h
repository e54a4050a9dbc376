// The timings JSON: what `mien speech say --timings` writes and what other TTS engines hand in.
//
//   {
//     "duration": 1.23,
//     "phonemes": [ { "phoneme": "b", "start": 0.10, "end": 0.17, "viseme": 1 } ],
//     "words": [ { "word": "Bob", "start": 0.10, "end": 0.45 } ]
//   }
// Times are seconds from the start of the audio.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "speech/lipsync.h"
#include "speech/tts.h"

namespace mien::speech {

class EspeakEngine;

// The JSON above for an utterance and its plan (visemes per phoneme).
std::string formatTimings(const Utterance& utterance, const SpeechPlan& plan);

// External timings: `json` from another engine (the shape above; "duration" and "viseme" are
// optional, and one of "phonemes" or "words" is required; phonemes are espeak-ng mnemonics)
// together with its audio. Word-only timings are phonemised with `phonemizer` (espeak-ng
// TextToPhonemes for `voice`), each word's phonemes sharing its time equally.
// Throws InputError `FILE: speech::readTimings(): phonemes[3].start, expected ... but got ...`.
Utterance utteranceFromTimings(std::string_view json, std::string_view source, std::vector<std::int16_t> pcm,
                               int sample_rate, const std::string& voice, EspeakEngine* phonemizer);
// `wav` is any file readAudioFile() reads (speech/audio_file.h), at its own sample rate.
Utterance readExternalUtterance(const std::filesystem::path& wav, const std::filesystem::path& timings,
                                const std::string& voice, EspeakEngine* phonemizer);

}  // namespace mien::speech
