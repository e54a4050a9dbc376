// The compact binary FAP stream: mien's wire format for FAP frames (format version 1).
// Specification with examples: agent/docs/fap-stream.md. In short:
//
//   header packet   0xFF "MFS", version 0x01, fps * 100 (uint16 LE), fap_quant (uint8, 1..31),
//                   flags (uint8, 0): 9 bytes; its top two bits (11) set it apart from any frame
//   frame packet    bit-packed, most significant bit first, zero-padded to a byte:
//                   2 bits type: 0 = P (delta), 1 = I (intra), 2 = repeat, 3 = reserved
//                   I: group mask; P: 1 bit "mask changed" (+ group mask); repeat: nothing more
//                   high-level FAPs 1 and 2 as raw fields when masked
//                   each masked low-level FAP k: symbol = round(value / (QP[k] * fap_quant))
//                     I: signed exp-Golomb (order 2) of the symbol
//                     P: adaptive Golomb-Rice (LOCO-I parameter rule) of the zigzagged prediction
//                        error; the predictor (previous symbol, or linear extrapolation from the last
//                        two) is picked per FAP from past errors, so no side information is sent;
//                        all coder state resets at every I frame
//                   a right-side FAP (7, 9 ... 68) codes the difference of its value (I) or
//                   prediction error (P) to its left partner's, when that is masked too
//
// QP[k] is face::fapInfo(k).quant_step, so decoded values lie within QP * fap_quant / 2 of the
// input (MPEG-4's own quantiser, ISO/IEC 14496-2 FBA; docs/mpeg4.md §5).
// A byte stream (file, pipe) frames each packet with its length as an unsigned LEB128 varint;
// over a WebSocket, each packet is one binary message.
//
// Encoder and decoder allocate nothing per frame once constructed. The decoder never throws and
// never reads past a packet: bad input returns false with an exact message in error().
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "face/fap_file.h"

namespace mien::agent {

inline constexpr int kFapStreamVersion = 1;

namespace detail {
// Per-FAP coding state that encoder and decoder update step for step. The predictor of each FAP
// is chosen backward-adaptively (no side information): constant (order 1) or linear extrapolation
// (order 2), whichever had the smaller recent error.
struct FapCoderState {
  std::array<std::int32_t, face::kFapCount> prev1{}, prev2{};
  std::array<std::uint8_t, face::kFapCount> history{};  // consecutive masked frames, at most 2
  std::array<std::uint32_t, face::kFapCount> cost1{}, cost2{}, rice_sum{}, rice_count{};
  void reset();                                         // at every I frame
  std::int32_t predict(std::size_t index) const;        // the prediction of this frame's symbol
  void update(std::size_t index, std::int32_t symbol);  // FAP masked this frame
  void drop(std::size_t index);                         // FAP not masked this frame
};
}  // namespace detail

struct FapStreamConfig {
  double fps = 25.0;  // frames per second, 0.01..655.35 (sent as fps * 100)
  // 1..31: multiplies every FAP's quant_step. 2 keeps every FAP within one quant_step of its
  // input (at most 0.13 mm of lip motion on a 30 mm mouth-nose face, 0.01 deg of head turn)
  // and brings real speech under 4 kbps at 25 fps; 1 is the finest MPEG-4 quantiser.
  int fap_quant = 2;
  int intra_period = 100;  // frames between I frames (a late joiner waits at most this long)
};

class FapStreamEncoder {
 public:
  // Throws InputError for a config out of range.
  explicit FapStreamEncoder(const FapStreamConfig& config = {});

  // The header packet; send it first.
  std::span<const std::uint8_t> header() const { return header_; }
  // Encodes one frame. The packet stays valid until the next call.
  std::span<const std::uint8_t> encode(const face::FapFrame& frame);
  // The next frame will be an I frame (e.g. when a client joins).
  void forceIntra() { since_intra_ = -1; }

 private:
  FapStreamConfig config_;
  std::vector<std::uint8_t> header_;
  std::vector<std::uint8_t> packet_;
  std::array<std::int32_t, face::kFapCount> symbols_{};
  detail::FapCoderState state_;
  std::bitset<face::kFapCount> mask_;
  face::VisemeFap viseme_;
  face::ExpressionFap expression_;
  int since_intra_ = -1;
};

class FapStreamDecoder {
 public:
  FapStreamDecoder();
  // Decodes the next packet: the header first, then frames into `out`. Returns false for bad input,
  // with the reason in error(); `out` is then unspecified but the decoder stays usable: a later
  // header resets it, a later I frame resynchronises it.
  bool decode(std::span<const std::uint8_t> packet, face::FapFrame& out);
  bool headerSeen() const { return header_seen_; }
  // True when the last decode() was the header (no frame was produced).
  bool lastWasHeader() const { return last_was_header_; }
  double fps() const { return fps_; }
  int fapQuant() const { return fap_quant_; }
  const std::string& error() const { return error_; }

 private:
  bool decodeHeader(std::span<const std::uint8_t> packet);

  bool header_seen_ = false, synced_ = false, last_was_header_ = false;
  double fps_ = 0.0;
  int fap_quant_ = 1;
  std::int64_t packet_index_ = 0;
  std::string error_;
  detail::FapCoderState state_;
  face::FapFrame frame_;
};

// A whole sequence as a length-prefixed byte stream (header first). Throws InputError for a bad config.
std::vector<std::uint8_t> encodeFapStream(const face::FapSequence& sequence,
                                          const FapStreamConfig& config = {});
// Reads such a byte stream; `source` names it in messages. Throws InputError with the packet number.
face::FapSequence decodeFapStream(std::span<const std::uint8_t> bytes, std::string_view source);

}  // namespace mien::agent
