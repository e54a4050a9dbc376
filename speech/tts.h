// Text to speech behind one interface, so that espeak-ng is one engine among others.
//
// An engine turns a TtsRequest into an Utterance: mono 16-bit PCM plus the phoneme, word and
// sentence events that drive the lips. Every time is an exact sample index into `pcm`, so the face
// can be aligned to the audio to the sample; seconds are derived (sample / sample_rate).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mien::speech {

struct TtsRequest {
  std::string text;          // UTF-8 text, or SSML when `ssml` is set
  bool ssml = false;         // `text` is SSML, of the subset speech/ssml.h lists
  std::string voice = "en";  // engine voice or language: "en", "en-us", "fr", "de", "es", "en-us+f3"
  int rate = 175;            // words per minute, 80..450
  int pitch = 50;            // 0..100 (espeak-ng's scale: 50 is the voice's own base pitch)
};

// One phoneme: an espeak-ng mnemonic (Kirshenbaum ASCII, e.g. "oU", "tS", "_:" for a pause).
struct PhonemeEvent {
  std::string phoneme;
  std::int64_t start = 0;     // samples from the start of the utterance
  std::int64_t duration = 0;  // samples
};

// A word or a sentence: its text and the samples it spans.
struct TextSpan {
  std::string text;
  std::int64_t start = 0;  // samples
  std::int64_t end = 0;    // samples, exclusive
};

struct Utterance {
  int sample_rate = 22050;             // Hz
  std::vector<std::int16_t> pcm;       // mono samples
  std::vector<PhonemeEvent> phonemes;  // in time order, contiguous, covering the speech
  std::vector<TextSpan> words;         // in time order
  std::vector<TextSpan> sentences;     // in time order
  std::string language = "en";         // the language whose phoneme table applies ("en", "fr" ...)

  double duration() const { return sample_rate > 0 ? static_cast<double>(pcm.size()) / sample_rate : 0.0; }
  double seconds(std::int64_t sample) const { return static_cast<double>(sample) / sample_rate; }
};

// A speech synthesiser. Implementations must be safe to call from several threads at once.
class TtsEngine {
 public:
  virtual ~TtsEngine() = default;
  virtual std::string_view name() const = 0;
  // Throws InputError for a bad request (voice, rate, pitch, text encoding), RuntimeError when
  // the engine itself fails.
  virtual Utterance synthesize(const TtsRequest& request) = 0;
};

// The language of a voice name: "en-us+f3" -> "en", "gmw/fr" -> "fr", "de" -> "de".
std::string languageOfVoice(std::string_view voice);

// Throws InputError `where(): text, expected valid UTF-8 but got byte 0xNN at offset K` unless
// `text` is well-formed UTF-8.
void requireUtf8(std::string_view text, std::string_view where);

}  // namespace mien::speech
