// A live utterance of a `mien serve` session: audio a client streams (`say_audio`, protocol.md
// "Live audio"), lip-synced as it arrives by speech::StreamingLipSync and played through the
// timeline as any speech track, under the session's expression of the moment.
//
// Chunks: the binary message (kLiveAudioHeaderBytes of header, then interleaved little-endian
// samples) or the `say_audio_chunk` JSON message of the same payload in base64. Each is checked
// (utterance, first sample, rate, length, finite floats) and refused with the protocol's error
// text, naming the field; channels are averaged and float samples clipped to [-1, 1] and scaled
// to 16 bits, as speech/audio_file.h does for files.
//
// With a transcript, the stream aligns the audio to espeak-ng's rendering of the text (its
// phonemes and words; speech/streaming_lipsync.h). Events (protocol.md "Live audio"): the decoded
// runs (the transcript's phonemes, or the recogniser's viseme classes without one) and, with a
// transcript, its words, each once the audio a frame shows has passed its end.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "agent/timeline.h"
#include "speech/speak.h"
#include "speech/streaming_lipsync.h"

namespace mien::agent::serve {

// The binary chunk header (protocol.md "Live audio"): FF 4D 41 49 ("MAI"), utterance, first
// sample, sample rate (u32 LE each).
inline constexpr std::size_t kLiveAudioHeaderBytes = 16;

struct LiveAudioFormat {
  int sample_rate = 16000;  // Hz
  int channels = 1;         // 1 or 2, interleaved
  bool float32 = false;     // f32le; else s16le
  std::size_t bytesPerFrame() const { return static_cast<std::size_t>(channels) * (float32 ? 4 : 2); }
  std::string name() const { return float32 ? "f32le" : "s16le"; }
};

// One `viseme` or `word` event of live audio; times in seconds of the audio.
struct LiveAudioEvent {
  bool word = false;
  double start = 0, end = 0;
  int viseme = 0;         // viseme events: MPEG-4 viseme 0..14
  std::string_view name;  // the phoneme's mnemonic, or the word's text
  std::size_t index = 0;  // word events: the word's index in the transcript
};

class LiveAudioSpeech final : public SpeechPort {
 public:
  // `assets` and `model` outlive it. Allocates its buffers for `max_seconds` of audio. A
  // `transcript_language` (one with a phoneme table in `assets`) says a transcript in it comes
  // (setTranscript()); until it has, the utterance does not start.
  LiveAudioSpeech(std::uint32_t utterance, LiveAudioFormat format, const speech::SpeechAssets& assets,
                  const speech::VisemeModel& model, double max_seconds,
                  std::string_view transcript_language = {});
  // espeak-ng's rendering of the audio's text: the audio is aligned to it. Throws InputError as
  // speech::StreamingLipSync does.
  void setTranscript(const speech::Utterance& transcript);
  bool awaitsTranscript() const { return awaits_transcript_; }

  std::uint32_t utterance() const { return utterance_; }
  const LiveAudioFormat& format() const { return format_; }
  double lag() const { return stream_.options().lag; }
  const speech::StreamingLipSync& stream() const { return stream_; }

  // A binary chunk, header included; or the fields of `say_audio_chunk` with its decoded bytes.
  // Returns the error text (agent::Session::handle(): ...) of a bad chunk, nothing when it was
  // taken.
  std::optional<std::string> binaryChunk(std::string_view message);
  std::optional<std::string> chunk(std::uint32_t utterance, std::int64_t first_sample, std::string_view bytes,
                                   std::string_view what);
  void end() { stream_.finish(); }
  bool ended() const { return stream_.finished(); }
  // The frame whose mouth shows sample 0 may play: the stream has its lookahead (or has ended).
  bool startable() const { return !awaits_transcript_ && stream_.ready() >= 0.0 && stream_.samples() > 0; }

  void setExpression(const speech::ExpressionInput& expression) { expression_ = expression; }
  // Until end(): practically endless; then the audio's duration.
  double duration() const override { return stream_.finished() ? stream_.received() : 1e9; }
  SpeechSample sample(double t, double dt, LayerFrame& mouth) override;

  // The events whose run has ended by the audio time of the last sampled frame (all of them with
  // `all`: the utterance is over), each once, in order; they stay valid until the next call.
  std::span<const LiveAudioEvent> takeEvents(bool all);  // not const: it may decode the last frames
  std::size_t words() const { return words_.size(); }

 private:
  struct Word {
    std::string text;
    int first = 0, last = 0;  // its phonemes in the transcript
  };
  void closeRun(std::size_t end);  // the open run ends at frame `end`: its events

  bool awaits_transcript_ = false;
  std::vector<std::string> phonemes_;  // the transcript's mnemonics
  std::vector<Word> words_;
  double sampled_ = 0;         // audio time of the last sampled frame
  std::size_t committed_ = 0;  // frames whose run is known
  std::size_t run_start_ = 0;
  int run_key_ = -1;  // the open run's class, or its ordinal in the transcript (0: silence before)
  int run_viseme_ = 0;
  std::size_t next_word_ = 0;
  double word_start_ = -1;
  std::vector<LiveAudioEvent> events_;

  std::uint32_t utterance_;
  LiveAudioFormat format_;
  speech::StreamingLipSync stream_;
  speech::ExpressionInput expression_;
  std::vector<std::int16_t> mono_;  // one chunk, converted
  face::FapFrame frame_;
};

// Standard base64 (RFC 4648 §4, padding required) of `text` into `out`; false at the first
// character that does not belong, with its offset in `bad_at`.
bool decodeBase64(std::string_view text, std::string& out, std::size_t& bad_at);

}  // namespace mien::agent::serve
