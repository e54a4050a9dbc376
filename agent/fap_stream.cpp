#include "agent/fap_stream.h"

#include <algorithm>
#include <cmath>

#include "config/error.h"

namespace mien::agent {
namespace {

constexpr std::size_t kCount = face::kFapCount;
constexpr std::uint8_t kHeaderTag = 0xFF;  // frame types are 0..2, so a header's top bits (11) are unique
constexpr std::size_t kHeaderSize = 9;
constexpr std::int32_t kMaxSymbol = (1 << 24) - 1;
constexpr std::uint32_t kRiceEscape = 20;  // unary quotients this long switch to exp-Golomb
constexpr int kIntraOrder = 2;
// MPEG-4 FAP groups: FAPs mask_index[g]+1 .. mask_index[g+1] form group g+1.
constexpr std::array<int, 11> kGroupBounds = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68};

// The left partner of each right-side FAP (index k-1), or -1: a right FAP is coded as its difference
// to the left one, since faces move mostly symmetrically (MPEG-4 values mirror left and right).
constexpr std::array<int, kCount> kLeftPartner = [] {
  std::array<int, kCount> partner{};
  partner.fill(-1);
  constexpr int kPairs[][2] = {{6, 7},   {8, 9},   {10, 11}, {12, 13}, {19, 20}, {21, 22}, {23, 24}, {25, 26},
                               {27, 28}, {29, 30}, {31, 32}, {33, 34}, {35, 36}, {37, 38}, {39, 40}, {41, 42},
                               {53, 54}, {55, 56}, {57, 58}, {59, 60}, {61, 62}, {65, 66}, {67, 68}};
  for (const auto& pair : kPairs) partner[static_cast<std::size_t>(pair[1] - 1)] = pair[0] - 1;
  return partner;
}();

enum FrameType : std::uint32_t { kPFrame = 0, kIFrame = 1, kRepeat = 2 };

class BitWriter {
 public:
  explicit BitWriter(std::vector<std::uint8_t>& out) : out_(out) { out_.clear(); }
  void bits(std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bit((value >> i) & 1u);
  }
  void bit(std::uint32_t b) {
    if (used_ == 0) out_.push_back(0);
    if (b) out_.back() |= static_cast<std::uint8_t>(0x80u >> used_);
    used_ = (used_ + 1) & 7;
  }
  void expGolomb(std::uint32_t value, int order) {
    const std::uint64_t w = static_cast<std::uint64_t>(value) + (1ull << order);
    int length = 0;
    while ((w >> length) > 1) ++length;  // w has length + 1 bits
    for (int i = order; i < length; ++i) bit(0);
    for (int i = length; i >= 0; --i) bit(static_cast<std::uint32_t>((w >> i) & 1u));
  }
  void rice(std::uint32_t value, int k) {
    const std::uint32_t q = value >> k;
    if (q >= kRiceEscape) {
      for (std::uint32_t i = 0; i < kRiceEscape; ++i) bit(1);
      expGolomb(value, 0);
      return;
    }
    for (std::uint32_t i = 0; i < q; ++i) bit(1);
    bit(0);
    bits(value & ((1u << k) - 1u), k);
  }

 private:
  std::vector<std::uint8_t>& out_;
  int used_ = 0;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint32_t bit() {
    if (position_ >= in_.size() * 8) {
      overrun_ = true;
      return 0;
    }
    const std::uint32_t b = (in_[position_ >> 3] >> (7 - (position_ & 7))) & 1u;
    ++position_;
    return b;
  }
  std::uint32_t bits(int count) {
    std::uint32_t value = 0;
    for (int i = 0; i < count; ++i) value = (value << 1) | bit();
    return value;
  }
  // False when the code is longer than 32 bits of payload.
  bool expGolomb(int order, std::uint32_t& value) {
    int zeros = 0;
    while (!overrun_ && bit() == 0) {
      if (++zeros + order > 31) return false;
    }
    const int length = zeros + order;  // payload bits after the leading 1
    std::uint64_t w = 1;
    for (int i = 0; i < length; ++i) w = (w << 1) | bit();
    value = static_cast<std::uint32_t>(w - (1ull << order));
    return true;
  }
  bool rice(int k, std::uint32_t& value) {
    std::uint32_t q = 0;
    while (!overrun_ && q < kRiceEscape && bit() == 1) ++q;
    if (q == kRiceEscape) return expGolomb(0, value);
    value = (q << k) | bits(k);
    return true;
  }
  bool overrun() const { return overrun_; }
  std::size_t position() const { return position_; }
  std::size_t size() const { return in_.size() * 8; }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t position_ = 0;
  bool overrun_ = false;
};

std::uint32_t zigzag(std::int32_t v) {
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31);
}
std::int32_t unzigzag(std::uint32_t u) {
  return static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1u);
}

double stepOf(std::size_t index, int fap_quant) {
  return static_cast<double>(face::fapTable()[index].quant_step) * fap_quant;
}

std::int32_t quantise(float value, std::size_t index, int fap_quant) {
  if (!std::isfinite(value)) return 0;
  const double symbol = std::round(static_cast<double>(value) / stepOf(index, fap_quant));
  return static_cast<std::int32_t>(
      std::clamp(symbol, -static_cast<double>(kMaxSymbol), static_cast<double>(kMaxSymbol)));
}

int riceParameter(std::uint32_t sum, std::uint32_t count) {
  int k = 0;
  while (k < 24 && (static_cast<std::uint64_t>(count) << k) < sum) ++k;
  return k;
}

void riceUpdate(std::uint32_t& sum, std::uint32_t& count, std::uint32_t value) {
  sum += std::min<std::uint32_t>(value, 1u << 26);
  if (++count >= 32) {
    sum >>= 1;
    count >>= 1;
  }
}

std::uint32_t magnitude(std::int64_t v) {
  return static_cast<std::uint32_t>(std::min<std::int64_t>(v < 0 ? -v : v, 1 << 26));
}

void writeMask(BitWriter& w, const std::bitset<kCount>& mask) {
  for (std::size_t g = 0; g + 1 < kGroupBounds.size(); ++g) {
    const auto begin = static_cast<std::size_t>(kGroupBounds[g]);
    const auto end = static_cast<std::size_t>(kGroupBounds[g + 1]);
    std::size_t set = 0;
    for (std::size_t i = begin; i < end; ++i) set += mask[i];
    if (set == 0) {
      w.bits(0, 2);
    } else if (set == end - begin) {
      w.bits(3, 2);
    } else {
      w.bits(1, 2);
      for (std::size_t i = begin; i < end; ++i) w.bit(mask[i]);
    }
  }
}

void writeHighLevel(BitWriter& w, const face::FapFrame& frame) {
  if (frame.mask[0]) {
    w.bits(frame.viseme.select1, 4);
    w.bits(frame.viseme.select2, 4);
    w.bits(frame.viseme.blend, 6);
    w.bit(frame.viseme.def);
  }
  if (frame.mask[1]) {
    w.bits(frame.expression.select1, 3);
    w.bits(frame.expression.intensity1, 6);
    w.bits(frame.expression.select2, 3);
    w.bits(frame.expression.intensity2, 6);
    w.bit(frame.expression.init_face);
    w.bit(frame.expression.def);
  }
}

}  // namespace

namespace detail {

void FapCoderState::reset() {
  prev1.fill(0);
  prev2.fill(0);
  history.fill(0);
  cost1.fill(0);
  cost2.fill(0);
  rice_sum.fill(4);
  rice_count.fill(1);
}

std::int32_t FapCoderState::predict(std::size_t i) const {
  if (history[i] == 0) return 0;
  if (history[i] == 1 || cost2[i] >= cost1[i]) return prev1[i];
  const std::int64_t linear = 2 * static_cast<std::int64_t>(prev1[i]) - prev2[i];
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(linear, -kMaxSymbol, kMaxSymbol));
}

void FapCoderState::update(std::size_t i, std::int32_t symbol) {
  // Errors decay with a 1/8 forgetting factor: the predictor follows the signal within a few frames.
  if (history[i] >= 1)
    cost1[i] = cost1[i] - (cost1[i] >> 3) + magnitude(static_cast<std::int64_t>(symbol) - prev1[i]);
  if (history[i] >= 2) {
    cost2[i] =
        cost2[i] - (cost2[i] >> 3) +
        magnitude(static_cast<std::int64_t>(symbol) - 2 * static_cast<std::int64_t>(prev1[i]) + prev2[i]);
  }
  prev2[i] = prev1[i];
  prev1[i] = symbol;
  history[i] = static_cast<std::uint8_t>(std::min(history[i] + 1, 2));
}

void FapCoderState::drop(std::size_t i) {
  prev1[i] = prev2[i] = 0;
  history[i] = 0;
  cost1[i] = cost2[i] = 0;
}

}  // namespace detail

// --- encoder ------------------------------------------------------------------------------------

FapStreamEncoder::FapStreamEncoder(const FapStreamConfig& config) : config_(config) {
  const auto fps100 = std::round(config.fps * 100.0);
  if (!(fps100 >= 1.0 && fps100 <= 65535.0)) {
    throw InputError(errorText("agent::FapStreamEncoder", "fps", "0.01 to 655.35", numberText(config.fps)));
  }
  if (config.fap_quant < 1 || config.fap_quant > 31) {
    throw InputError(
        errorText("agent::FapStreamEncoder", "fap_quant", "1 to 31", std::to_string(config.fap_quant)));
  }
  if (config.intra_period < 1) {
    throw InputError(errorText("agent::FapStreamEncoder", "intra_period", "at least 1 frame",
                               std::to_string(config.intra_period)));
  }
  const auto fps_code = static_cast<std::uint16_t>(fps100);
  header_ = {kHeaderTag,
             'M',
             'F',
             'S',
             static_cast<std::uint8_t>(kFapStreamVersion),
             static_cast<std::uint8_t>(fps_code & 0xFF),
             static_cast<std::uint8_t>(fps_code >> 8),
             static_cast<std::uint8_t>(config.fap_quant),
             0};
  packet_.reserve(2048);  // the largest frame (68 FAPs, every code escaped) stays well below
  state_.reset();
}

std::span<const std::uint8_t> FapStreamEncoder::encode(const face::FapFrame& frame) {
  std::array<std::int32_t, kCount> symbols{};
  std::bitset<kCount> mask = frame.mask;
  for (std::size_t i = 2; i < kCount; ++i) {
    if (mask[i]) symbols[i] = quantise(frame.values[i], i, config_.fap_quant);
  }
  BitWriter w(packet_);
  const bool intra = since_intra_ < 0 || since_intra_ + 1 >= config_.intra_period;
  const bool same = !intra && mask == mask_ && symbols == symbols_ && (!mask[0] || frame.viseme == viseme_) &&
                    (!mask[1] || frame.expression == expression_);
  if (intra) {
    since_intra_ = 0;
    state_.reset();
    w.bits(kIFrame, 2);
    writeMask(w, mask);
    writeHighLevel(w, frame);
    for (std::size_t i = 2; i < kCount; ++i) {
      if (!mask[i]) continue;
      const int left = kLeftPartner[i];
      const std::int32_t prediction =
          left >= 0 && mask[static_cast<std::size_t>(left)] ? symbols[static_cast<std::size_t>(left)] : 0;
      w.expGolomb(zigzag(symbols[i] - prediction), kIntraOrder);
    }
  } else if (same) {
    ++since_intra_;
    w.bits(kRepeat, 2);
  } else {
    ++since_intra_;
    w.bits(kPFrame, 2);
    const bool mask_changed = mask != mask_;
    w.bit(mask_changed);
    if (mask_changed) writeMask(w, mask);
    writeHighLevel(w, frame);
    std::array<std::int32_t, kCount> errors{};
    for (std::size_t i = 2; i < kCount; ++i) {
      if (!mask[i]) continue;
      errors[i] = symbols[i] - state_.predict(i);
      const int left = kLeftPartner[i];
      const std::int32_t prediction =
          left >= 0 && mask[static_cast<std::size_t>(left)] ? errors[static_cast<std::size_t>(left)] : 0;
      const std::uint32_t value = zigzag(errors[i] - prediction);
      w.rice(value, riceParameter(state_.rice_sum[i], state_.rice_count[i]));
      riceUpdate(state_.rice_sum[i], state_.rice_count[i], value);
    }
  }
  for (std::size_t i = 2; i < kCount; ++i) {
    if (mask[i]) {
      state_.update(i, symbols[i]);
    } else {
      state_.drop(i);
    }
  }
  for (std::size_t i = 0; i < kCount; ++i) symbols_[i] = mask[i] ? symbols[i] : 0;
  mask_ = mask;
  viseme_ = frame.viseme;
  expression_ = frame.expression;
  return packet_;
}

// --- decoder ------------------------------------------------------------------------------------

FapStreamDecoder::FapStreamDecoder() {
  error_.reserve(256);
}

bool FapStreamDecoder::decodeHeader(std::span<const std::uint8_t> packet) {
  const auto bad = [&](std::string_view what, std::string_view expected, std::string_view got) {
    error_ = errorText("agent::FapStreamDecoder::decode",
                       "packet " + std::to_string(packet_index_) + " (header) " + std::string(what), expected,
                       got);
    ++packet_index_;
    return false;
  };
  if (packet.size() != kHeaderSize) return bad("size", "9 bytes", std::to_string(packet.size()));
  if (packet[1] != 'M' || packet[2] != 'F' || packet[3] != 'S') {
    char got[16];
    std::snprintf(got, sizeof got, "%02x %02x %02x", packet[1], packet[2], packet[3]);
    return bad("magic", "\"MFS\" (4d 46 53)", got);
  }
  if (packet[4] != kFapStreamVersion) return bad("version", "1", std::to_string(packet[4]));
  const int fps_code = packet[5] | (packet[6] << 8);
  if (fps_code == 0) return bad("fps", "0.01 to 655.35", "0");
  if (packet[7] < 1 || packet[7] > 31) return bad("fap_quant", "1 to 31", std::to_string(packet[7]));
  if (packet[8] != 0) return bad("flags", "0", std::to_string(packet[8]));
  fps_ = fps_code / 100.0;
  fap_quant_ = packet[7];
  header_seen_ = true;
  synced_ = false;
  last_was_header_ = true;
  frame_ = face::FapFrame{};
  ++packet_index_;
  return true;
}

bool FapStreamDecoder::decode(std::span<const std::uint8_t> packet, face::FapFrame& out) {
  last_was_header_ = false;
  if (packet.empty()) {
    error_ = errorText("agent::FapStreamDecoder::decode", "packet " + std::to_string(packet_index_),
                       "a header or frame packet", "0 bytes");
    ++packet_index_;
    return false;
  }
  if (packet[0] == kHeaderTag) return decodeHeader(packet);
  if (!header_seen_) {
    error_ = errorText("agent::FapStreamDecoder::decode", "packet " + std::to_string(packet_index_),
                       "the stream header first", "a frame");
    ++packet_index_;
    return false;
  }

  BitReader r(packet);
  const std::uint32_t type = r.bits(2);
  static constexpr std::string_view kTypeNames[] = {"P frame", "I frame", "repeat frame", "reserved type 3"};
  // Messages are built only on failure: the good path allocates nothing.
  const auto bad = [&](std::string_view what, std::string_view expected, std::string_view got) {
    std::string at = "packet " + std::to_string(packet_index_) + " (" + std::string(kTypeNames[type]) + ")";
    if (!what.empty()) at += " " + std::string(what);
    error_ = errorText("agent::FapStreamDecoder::decode", at, expected, got);
    ++packet_index_;
    synced_ = false;
    return false;
  };
  const auto truncated = [&] {
    return bad("", "more bits", "the end of the packet at bit " + std::to_string(r.size()));
  };
  if (type == 3) return bad("type", "0 (P), 1 (I) or 2 (repeat)", "3");
  if (type != kIFrame && !synced_)
    return bad("", "an I frame to start from", std::string("a ") + std::string(kTypeNames[type]));

  face::FapFrame next = frame_;
  if (type == kIFrame) state_.reset();
  bool read_mask = type == kIFrame;
  if (type == kPFrame) read_mask = r.bit() == 1;
  if (type != kRepeat) {
    if (read_mask) {
      next.mask.reset();
      for (std::size_t g = 0; g + 1 < kGroupBounds.size(); ++g) {
        const auto begin = static_cast<std::size_t>(kGroupBounds[g]);
        const auto end = static_cast<std::size_t>(kGroupBounds[g + 1]);
        const std::uint32_t kind = r.bits(2);
        if (kind == 2) return bad("mask of group " + std::to_string(g + 1), "type 0, 1 or 3", "2");
        for (std::size_t i = begin; i < end; ++i) next.mask[i] = kind == 3 || (kind == 1 && r.bit());
      }
    }
    if (next.mask[0]) {
      next.viseme.select1 = static_cast<std::uint8_t>(r.bits(4));
      next.viseme.select2 = static_cast<std::uint8_t>(r.bits(4));
      next.viseme.blend = static_cast<std::uint8_t>(r.bits(6));
      next.viseme.def = r.bit();
      if (r.overrun()) return truncated();
      if (next.viseme.select1 > 14)
        return bad("viseme select1", "0 to 14", std::to_string(next.viseme.select1));
      if (next.viseme.select2 > 14)
        return bad("viseme select2", "0 to 14", std::to_string(next.viseme.select2));
    } else {
      next.viseme = {};
    }
    if (next.mask[1]) {
      next.expression.select1 = static_cast<std::uint8_t>(r.bits(3));
      next.expression.intensity1 = static_cast<std::uint8_t>(r.bits(6));
      next.expression.select2 = static_cast<std::uint8_t>(r.bits(3));
      next.expression.intensity2 = static_cast<std::uint8_t>(r.bits(6));
      next.expression.init_face = r.bit();
      next.expression.def = r.bit();
      if (r.overrun()) return truncated();
      if (next.expression.select1 > 6)
        return bad("expression select1", "0 to 6", std::to_string(next.expression.select1));
      if (next.expression.select2 > 6)
        return bad("expression select2", "0 to 6", std::to_string(next.expression.select2));
    } else {
      next.expression = {};
    }
    std::array<std::int64_t, kCount> values{};  // I: symbols; P: prediction errors
    std::array<std::int32_t, kCount> symbols{};
    for (std::size_t i = 2; i < kCount; ++i) {
      if (!next.mask[i]) {
        next.values[i] = 0.0f;
        continue;
      }
      const auto fap = [i] { return "value of FAP " + std::to_string(i + 1); };
      const int left = kLeftPartner[i];
      const std::int64_t partner =
          left >= 0 && next.mask[static_cast<std::size_t>(left)] ? values[static_cast<std::size_t>(left)] : 0;
      std::uint32_t code = 0;
      std::int64_t symbol = 0;
      if (type == kIFrame) {
        if (!r.expGolomb(kIntraOrder, code)) return bad(fap(), "a code of at most 32 bits", "a longer one");
        symbol = values[i] = unzigzag(code) + partner;
      } else {
        if (!r.rice(riceParameter(state_.rice_sum[i], state_.rice_count[i]), code)) {
          return bad(fap(), "a code of at most 32 bits", "a longer one");
        }
        riceUpdate(state_.rice_sum[i], state_.rice_count[i], code);
        values[i] = unzigzag(code) + partner;
        symbol = state_.predict(i) + values[i];
      }
      if (r.overrun()) return truncated();
      if (symbol < -kMaxSymbol || symbol > kMaxSymbol) {
        return bad(fap(), "a symbol within +-16777215", std::to_string(symbol));
      }
      symbols[i] = static_cast<std::int32_t>(symbol);
      next.values[i] = static_cast<float>(static_cast<double>(symbol) * stepOf(i, fap_quant_));
    }
    for (std::size_t i = 2; i < kCount; ++i) {
      if (next.mask[i]) {
        state_.update(i, symbols[i]);
      } else {
        state_.drop(i);
      }
    }
  } else {
    for (std::size_t i = 2; i < kCount; ++i) {
      if (next.mask[i]) state_.update(i, state_.prev1[i]);
    }
  }
  if (r.overrun()) return truncated();
  // Padding: fewer than 8 zero bits up to the end of the packet.
  const std::size_t rest = r.size() - r.position();
  if (rest >= 8) return bad("", "zero padding to the next byte", std::to_string(rest / 8) + " more bytes");
  if (r.bits(static_cast<int>(rest)) != 0)
    return bad("", "zero padding to the next byte", "nonzero padding bits");

  frame_ = next;
  synced_ = true;
  out = frame_;
  ++packet_index_;
  return true;
}

// --- byte streams -------------------------------------------------------------------------------

namespace {

void appendVarint(std::vector<std::uint8_t>& out, std::size_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(value));
}

void appendPacket(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> packet) {
  appendVarint(out, packet.size());
  out.insert(out.end(), packet.begin(), packet.end());
}

}  // namespace

std::vector<std::uint8_t> encodeFapStream(const face::FapSequence& sequence, const FapStreamConfig& config) {
  FapStreamConfig adjusted = config;
  adjusted.fps = sequence.fps;
  FapStreamEncoder encoder(adjusted);
  std::vector<std::uint8_t> out;
  appendPacket(out, encoder.header());
  for (const face::FapFrame& frame : sequence.frames) appendPacket(out, encoder.encode(frame));
  return out;
}

face::FapSequence decodeFapStream(std::span<const std::uint8_t> bytes, std::string_view source) {
  face::FapSequence sequence;
  sequence.name = "mien-stream";
  FapStreamDecoder decoder;
  std::size_t position = 0;
  std::size_t packet = 0;
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(
        std::string(source) + ": " +
        errorText("agent::decodeFapStream",
                  "packet " + std::to_string(packet) + (what.empty() ? "" : " ") + std::string(what),
                  expected, got));
  };
  while (position < bytes.size()) {
    std::size_t length = 0;
    int shift = 0;
    while (true) {
      if (position >= bytes.size()) fail("length", "a complete varint", "the end of the stream");
      const std::uint8_t byte = bytes[position++];
      if (shift > 28) fail("length", "a varint of at most 5 bytes", "a longer one");
      length |= static_cast<std::size_t>(byte & 0x7F) << shift;
      shift += 7;
      if (!(byte & 0x80)) break;
    }
    if (length > bytes.size() - position) {
      fail("length", std::to_string(length) + " bytes",
           std::to_string(bytes.size() - position) + " left in the stream");
    }
    face::FapFrame frame;
    if (!decoder.decode(bytes.subspan(position, length), frame))
      throw InputError(std::string(source) + ": " + decoder.error());
    if (decoder.lastWasHeader()) {
      if (packet != 0) fail("", "one header, at the start", "a second header");
      sequence.fps = decoder.fps();
    } else {
      sequence.frames.push_back(frame);
    }
    position += length;
    ++packet;
  }
  if (!decoder.headerSeen()) fail("", "a stream header", "an empty stream");
  return sequence;
}

}  // namespace mien::agent
