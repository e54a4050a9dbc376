#include "agent/serve/live_audio.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "agent/serve/session_internal.h"
#include "config/error.h"

namespace mien::agent::serve {
namespace {

std::uint32_t le32(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int b = 3; b >= 0; --b)
    value = (value << 8) | static_cast<std::uint8_t>(bytes[at + static_cast<std::size_t>(b)]);
  return value;
}

std::string hexBytes(std::string_view bytes) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : bytes) {
    const auto b = static_cast<std::uint8_t>(c);
    if (!out.empty()) out += ' ';
    out += kDigits[b >> 4];
    out += kDigits[b & 15];
  }
  return out;
}

std::string chunkError(std::string_view what, std::string_view expected, std::string_view got) {
  return errorText(detail::kHandleWhere, what, expected, got);
}

}  // namespace

LiveAudioSpeech::LiveAudioSpeech(std::uint32_t utterance, LiveAudioFormat format,
                                 const speech::SpeechAssets& assets, const speech::VisemeModel& model,
                                 double max_seconds, std::string_view transcript_language)
    : utterance_(utterance),
      format_(format),
      stream_(model, assets.lipsync, assets.table(transcript_language.empty() ? "en" : transcript_language),
              format.sample_rate, {.max_seconds = max_seconds}) {
  awaits_transcript_ = !transcript_language.empty();
}

void LiveAudioSpeech::setTranscript(const speech::Utterance& rendering) {
  stream_.setTranscript(rendering);
  awaits_transcript_ = false;
  const speech::Utterance* transcript = &rendering;
  for (const speech::PhonemeEvent& p : transcript->phonemes) phonemes_.push_back(p.phoneme);
  // A word's phonemes: those whose middle lies within it.
  for (const speech::TextSpan& span : transcript->words) {
    Word word{span.text, -1, -1};
    for (std::size_t i = 0; i < transcript->phonemes.size(); ++i) {
      const speech::PhonemeEvent& p = transcript->phonemes[i];
      const std::int64_t middle = p.start + p.duration / 2;
      if (middle < span.start || middle >= span.end) continue;
      if (word.first < 0) word.first = static_cast<int>(i);
      word.last = static_cast<int>(i);
    }
    if (word.first >= 0) words_.push_back(std::move(word));
  }
  events_.reserve(words_.size() + phonemes_.size());
}

std::optional<std::string> LiveAudioSpeech::binaryChunk(std::string_view message) {
  if (message.size() < kLiveAudioHeaderBytes) {
    return chunkError("audio chunk", "a 16-byte header then samples",
                      std::to_string(message.size()) + " bytes");
  }
  if (message.substr(0, 4) != std::string_view("\xFF"
                                               "MAI",
                                               4)) {
    return chunkError("audio chunk bytes 0-3", "FF 4D 41 49 (\"MAI\")", hexBytes(message.substr(0, 4)));
  }
  const std::uint32_t rate = le32(message, 12);
  if (rate != static_cast<std::uint32_t>(format_.sample_rate)) {
    return chunkError("audio chunk sample_rate", std::to_string(format_.sample_rate) + " (say_audio's)",
                      std::to_string(rate));
  }
  return chunk(le32(message, 4), le32(message, 8), message.substr(kLiveAudioHeaderBytes), "audio chunk");
}

std::optional<std::string> LiveAudioSpeech::chunk(std::uint32_t utterance, std::int64_t first_sample,
                                                  std::string_view bytes, std::string_view what) {
  const std::string field(what);
  if (utterance != utterance_) {
    return chunkError(field + " utterance", std::to_string(utterance_) + " (the open say_audio)",
                      std::to_string(utterance));
  }
  if (stream_.finished()) {
    return chunkError(field, "audio before say_audio_end", "a chunk after it");
  }
  if (first_sample != stream_.samples()) {
    return chunkError(field + " sample", std::to_string(stream_.samples()) + " (the samples received so far)",
                      std::to_string(first_sample));
  }
  const std::size_t frame_bytes = format_.bytesPerFrame();
  if (bytes.empty() || bytes.size() % frame_bytes != 0) {
    return chunkError(field + " samples",
                      "a positive multiple of " + std::to_string(frame_bytes) + " bytes (" +
                          std::to_string(format_.channels) + " channel" + (format_.channels > 1 ? "s" : "") +
                          " of " + format_.name() + ")",
                      std::to_string(bytes.size()) + " bytes");
  }
  const std::size_t frames = bytes.size() / frame_bytes;
  mono_.resize(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    double sum = 0;
    for (int c = 0; c < format_.channels; ++c) {
      const std::size_t at = i * frame_bytes + static_cast<std::size_t>(c) * (format_.float32 ? 4 : 2);
      if (format_.float32) {
        const std::uint32_t word = le32(bytes, at);
        float value = 0;
        std::memcpy(&value, &word, sizeof value);
        if (!std::isfinite(value)) {
          return chunkError(field + " samples", "finite f32le samples",
                            std::string(std::isnan(value) ? "NaN" : "infinity") + " at sample " +
                                std::to_string(stream_.samples() + static_cast<std::int64_t>(i)));
        }
        sum += std::clamp(static_cast<double>(value), -1.0, 1.0) * 32767.0;
      } else {
        const auto low = static_cast<std::uint8_t>(bytes[at]);
        const auto high = static_cast<std::uint8_t>(bytes[at + 1]);
        sum += static_cast<std::int16_t>(static_cast<std::uint16_t>(low | (high << 8)));
      }
    }
    mono_[i] = static_cast<std::int16_t>(std::lround(sum / format_.channels));
  }
  if (!stream_.push(mono_)) {
    return chunkError(field,
                      "at most " + std::to_string(static_cast<int>(stream_.options().max_seconds)) +
                          " s of audio per say_audio",
                      "more");
  }
  return std::nullopt;
}

SpeechSample LiveAudioSpeech::sample(double t, double, LayerFrame& mouth) {
  SpeechSample sample;
  sampled_ = t;
  if (!stream_.frame(t, expression_, frame_)) return sample;
  for (int k = 3; k <= face::kFapCount; ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    if (frame_.mask[i] && isMouthFap(k)) mouth.set(k, frame_.values[i]);
  }
  sample.speaking = true;
  sample.loudness = static_cast<float>(stream_.loudness(t));
  return sample;
}

std::span<const LiveAudioEvent> LiveAudioSpeech::takeEvents(bool all) {
  events_.clear();
  if (all) stream_.refresh();
  const std::span<const int> classes = stream_.decodedClasses();
  const std::span<const int> phonemes = stream_.decodedPhonemes();
  const std::size_t first = stream_.decodedFirstFrame();
  const std::size_t decoded = first + classes.size();
  const double step = stream_.step();
  // Frames up to the one the last frame showed (all decoded ones at the end), in the last decode.
  std::size_t upto =
      all ? decoded
          : std::min(decoded, static_cast<std::size_t>(std::max(0.0, std::floor(sampled_ / step))) + 1);
  for (std::size_t k = std::max(committed_, first); k < upto; ++k) {
    const std::size_t j = k - first;
    int key = classes[j];
    if (stream_.transcribed()) {
      // Ordinals along the transcript: 0 the silence before it, i + 1 phoneme i, then the silence
      // after; a later decode never takes a run back.
      const int phoneme = phonemes[j];
      key = phoneme >= 0 ? phoneme + 1 : run_key_ > 0 ? static_cast<int>(phonemes_.size()) + 1 : 0;
      key = std::max(key, run_key_);
    }
    if (k == committed_ && committed_ == 0) {
      run_key_ = key;
      run_viseme_ = classes[j];
    } else if (key != run_key_) {
      closeRun(k);
      run_key_ = key;
      run_viseme_ = classes[j];
      run_start_ = k;
    }
  }
  committed_ = std::max(committed_, upto);
  if (all && committed_ > run_start_) {
    closeRun(committed_);
    run_start_ = committed_;
    for (; next_word_ < words_.size() && word_start_ >= 0; ++next_word_) {  // a word cut short
      const double end = std::min(stream_.received(), (static_cast<double>(committed_) - 0.5) * step);
      events_.push_back({.word = true,
                         .start = word_start_,
                         .end = end,
                         .name = words_[next_word_].text,
                         .index = next_word_});
      word_start_ = -1;
    }
  }
  return events_;
}

void LiveAudioSpeech::closeRun(std::size_t end) {
  const double step = stream_.step();
  const double start = std::max(0.0, (static_cast<double>(run_start_) - 0.5) * step);
  const double stop = std::min(stream_.received(), (static_cast<double>(end) - 0.5) * step);
  if (stop <= start) return;
  if (!stream_.transcribed()) {
    events_.push_back({.start = start,
                       .end = stop,
                       .viseme = run_viseme_,
                       .name = speech::kVisemeMnemonics[static_cast<std::size_t>(run_viseme_)]});
    return;
  }
  const int phoneme = run_key_ - 1;
  if (phoneme < 0 || phoneme >= static_cast<int>(phonemes_.size())) return;  // the silences around it
  events_.push_back({.start = start,
                     .end = stop,
                     .viseme = run_viseme_,
                     .name = phonemes_[static_cast<std::size_t>(phoneme)]});
  for (; next_word_ < words_.size() && words_[next_word_].first <= phoneme; ++next_word_) {
    const Word& word = words_[next_word_];
    if (word_start_ < 0) word_start_ = start;
    if (phoneme < word.last) break;  // the word goes on
    events_.push_back({.word = true,
                       .start = word_start_,
                       .end = phoneme == word.last ? stop : start,
                       .name = word.text,
                       .index = next_word_});
    word_start_ = -1;
  }
}

bool decodeBase64(std::string_view text, std::string& out, std::size_t& bad_at) {
  out.clear();
  std::uint32_t bits = 0;
  int count = 0;
  std::size_t padding = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    int value = -1;
    if (c >= 'A' && c <= 'Z')
      value = c - 'A';
    else if (c >= 'a' && c <= 'z')
      value = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      value = c - '0' + 52;
    else if (c == '+')
      value = 62;
    else if (c == '/')
      value = 63;
    else if (c == '=' && i + 2 >= text.size() && text.size() % 4 == 0) {
      ++padding;
      value = 0;
    }
    if (value < 0 || (padding > 0 && c != '=')) {
      bad_at = i;
      return false;
    }
    bits = (bits << 6) | static_cast<std::uint32_t>(value);
    if (++count == 4) {
      out += static_cast<char>((bits >> 16) & 0xFF);
      out += static_cast<char>((bits >> 8) & 0xFF);
      out += static_cast<char>(bits & 0xFF);
      bits = 0;
      count = 0;
    }
  }
  if (count != 0) {
    bad_at = text.size();
    return false;
  }
  out.resize(out.size() - padding);
  return true;
}

}  // namespace mien::agent::serve
