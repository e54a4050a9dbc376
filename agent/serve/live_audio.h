// A live utterance of a `mien serve` session: audio a client streams (`say_audio`, protocol.md
// "Live audio"), lip-synced as it arrives by speech::StreamingLipSync and played through the
// timeline as any speech track, under the session's expression of the moment.
//
// Chunks: the binary message (kLiveAudioHeaderBytes of header, then interleaved little-endian
// samples) or the `say_audio_chunk` JSON message of the same payload in base64. Each is checked
// (utterance, first sample, rate, length, finite floats) and refused with the protocol's error
// text, naming the field; channels are averaged and float samples clipped to [-1, 1] and scaled
// to 16 bits, as speech/audio_file.h does for files.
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

class LiveAudioSpeech final : public SpeechPort {
 public:
  // `assets` and `model` outlive it. Allocates its buffers for `max_seconds` of audio.
  LiveAudioSpeech(std::uint32_t utterance, LiveAudioFormat format, const speech::SpeechAssets& assets,
                  const speech::VisemeModel& model, double max_seconds);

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
  bool startable() const { return stream_.ready() >= 0.0 && stream_.samples() > 0; }

  void setExpression(const speech::ExpressionInput& expression) { expression_ = expression; }
  // Until end(): practically endless; then the audio's duration.
  double duration() const override { return stream_.finished() ? stream_.received() : 1e9; }
  SpeechSample sample(double t, double dt, LayerFrame& mouth) override;

 private:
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
