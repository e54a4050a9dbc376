#include "speech/align.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "config/error.h"
#include "speech/espeak_engine.h"
#include "speech/mfcc.h"
#include "speech/sphinx.h"

namespace mien::speech {
namespace {

constexpr double kVoicedRange = 35;  // dB below the loudest frame that still counts as speech
constexpr double kMargin = 0.1;      // seconds of context either side of the voiced extent

struct Extent {
  double begin = 0;  // seconds
  double end = 0;    // seconds
};

Extent voicedExtent(std::span<const std::int16_t> pcm, int sample_rate, double step) {
  const std::vector<float> energy = frameLogEnergy(pcm, sample_rate, step);
  const float loudest = *std::max_element(energy.begin(), energy.end());
  std::size_t first = energy.size(), last = 0;
  for (std::size_t k = 0; k < energy.size(); ++k) {
    if (energy[k] >= loudest - kVoicedRange && loudest > -90) {
      first = std::min(first, k);
      last = k;
    }
  }
  if (first > last) return {-1, -1};
  return {static_cast<double>(first) * step, static_cast<double>(last) * step};
}

// MFCCs of [extent.begin − margin, extent.end + margin] and the time of their first frame.
struct Features {
  MfccFrames frames;
  double origin = 0;  // seconds of frame 0
};

Features featuresOf(std::span<const std::int16_t> pcm, int sample_rate, Extent extent, double step) {
  const double begin = std::max(0.0, extent.begin - kMargin);
  const double end = std::min(static_cast<double>(pcm.size()) / sample_rate, extent.end + kMargin);
  const auto first = static_cast<std::size_t>(begin * sample_rate);
  const auto last = std::min(pcm.size(), static_cast<std::size_t>(end * sample_rate));
  return {computeMfcc(pcm.subspan(first, last - first), sample_rate, step),
          static_cast<double>(first) / sample_rate};
}

// For each template frame, the mean audio frame that the DTW path pairs with it.
std::vector<double> warp(const MfccFrames& a, const MfccFrames& b, double band_frames, double penalty) {
  const std::size_t n = a.count(), m = b.count();
  const double slope = n > 1 ? static_cast<double>(m - 1) / static_cast<double>(n - 1) : 0.0;
  const auto width = static_cast<std::ptrdiff_t>(std::ceil(band_frames));
  std::vector<std::size_t> lo(n), hi(n);  // band of row i: [lo, hi]
  for (std::size_t i = 0; i < n; ++i) {
    const auto centre = static_cast<std::ptrdiff_t>(std::llround(static_cast<double>(i) * slope));
    lo[i] = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, centre - width));
    hi[i] = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(m) - 1, centre + width));
  }
  // Rows are kept whole (m costs) two at a time; steps are kept in the band: 0 diagonal, 1 from i−1, 2 from
  // j−1.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> previous(m, kInf), current(m, kInf);
  std::vector<std::size_t> offset(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + (hi[i] - lo[i] + 1);
  std::vector<std::uint8_t> step(offset[n]);
  const auto distance = [&](std::size_t i, std::size_t j) {
    const auto x = a.frame(i), y = b.frame(j);
    double sum = 0;
    for (int c = 0; c < kMfccWidth; ++c) {
      const double d = x[static_cast<std::size_t>(c)] - y[static_cast<std::size_t>(c)];
      sum += d * d;
    }
    return std::sqrt(sum);
  };
  // Cells outside a row's band are infinite (the rows' other entries are stale).
  const auto before = [&](std::size_t i, std::size_t j) {
    return i > 0 && j >= lo[i - 1] && j <= hi[i - 1] ? previous[j] : kInf;
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = lo[i]; j <= hi[i]; ++j) {
      const double d = distance(i, j);
      double best = kInf;
      std::uint8_t from = 0;
      if (i == 0 && j == 0) {
        best = d;
      } else {
        if (j > 0 && before(i, j - 1) + 2 * d < best) best = before(i, j - 1) + 2 * d, from = 0;
        if (before(i, j) + d + penalty < best) best = before(i, j) + d + penalty, from = 1;
        if (j > lo[i] && current[j - 1] + d + penalty < best) best = current[j - 1] + d + penalty, from = 2;
      }
      current[j] = best;
      step[offset[i] + (j - lo[i])] = from;
    }
    std::swap(previous, current);
  }
  std::vector<double> sum(n, 0.0), count(n, 0.0);
  std::size_t i = n - 1, j = m - 1;
  for (;;) {
    sum[i] += static_cast<double>(j);
    count[i] += 1;
    if (i == 0 && j == 0) break;
    const bool inside = j >= lo[i] && j <= hi[i];
    const std::uint8_t from = inside ? step[offset[i] + (j - lo[i])] : (i > 0 ? 1 : 2);
    if (from == 0) {
      --i;
      --j;
    } else if (from == 1) {
      --i;
    } else {
      --j;
    }
  }
  for (std::size_t k = 0; k < n; ++k) sum[k] /= std::max(1.0, count[k]);
  return sum;
}

// Silent stretches of at least kMinPause seconds strictly inside `extent`, in seconds.
constexpr double kMinPause = 0.12;
std::vector<Extent> pausesWithin(std::span<const std::int16_t> pcm, int sample_rate, Extent extent,
                                 double step) {
  const std::vector<float> energy = frameLogEnergy(pcm, sample_rate, step);
  const float loudest = *std::max_element(energy.begin(), energy.end());
  std::vector<Extent> out;
  std::size_t k = static_cast<std::size_t>(extent.begin / step);
  const auto last = std::min(energy.size(), static_cast<std::size_t>(extent.end / step));
  while (k < last) {
    if (energy[k] >= loudest - kVoicedRange) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end < last && energy[end] < loudest - kVoicedRange) ++end;
    if (end < last && static_cast<double>(end - k) * step >= kMinPause)
      out.push_back({static_cast<double>(k) * step, static_cast<double>(end) * step});
    k = end;
  }
  return out;
}

std::string escapeXml(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// `text` as SSML with a break of `breaks[k]` seconds after word k (0: none); words are found in
// order as they appear in `text`.
std::string withBreaks(std::string_view text, const std::vector<TextSpan>& words,
                       const std::vector<double>& breaks) {
  std::string out = "<speak>";
  std::size_t cursor = 0;
  for (std::size_t k = 0; k < words.size(); ++k) {
    const std::size_t at = text.find(words[k].text, cursor);
    if (at == std::string_view::npos) continue;
    const std::size_t end = at + words[k].text.size();
    out += escapeXml(text.substr(cursor, end - cursor));
    cursor = end;
    if (breaks[k] > 0) out += "<break time=\"" + std::to_string(std::lround(breaks[k] * 1000)) + "ms\"/>";
  }
  out += escapeXml(text.substr(cursor));
  return out + "</speak>";
}

Utterance alignByTemplate(EspeakEngine& espeak, const Audio& audio, Extent target, std::string_view text,
                          const std::string& voice, const AlignmentOptions& options) {
  const double step = options.step;
  TtsRequest request{.text = std::string(text), .voice = voice, .rate = options.template_rate};
  Utterance spoken = espeak.synthesize(request);
  Extent model = voicedExtent(spoken.pcm, spoken.sample_rate, step);
  if (model.begin < 0) {
    throw InputError(errorText("speech::alignText", "text", "words espeak-ng speaks", quote(text)));
  }
  const double ratio = (model.end - model.begin) / std::max(step, target.end - target.begin);
  const int rate = std::clamp(static_cast<int>(std::lround(options.template_rate * ratio)), 80, 450);
  if (std::abs(rate - options.template_rate) > options.template_rate / 20) {
    request.rate = rate;
    spoken = espeak.synthesize(request);
    model = voicedExtent(spoken.pcm, spoken.sample_rate, step);
  }
  const Features b = featuresOf(audio.pcm, audio.sample_rate, target, step);
  Features a = featuresOf(spoken.pcm, spoken.sample_rate, model, step);
  const auto band = [&] {
    const double longer = static_cast<double>(std::max(a.frames.count(), b.frames.count()));
    return std::min(options.band_fixed / step + options.band_share * longer, options.band_max / step);
  };
  std::vector<double> path = warp(a.frames, b.frames, band(), options.step_penalty);
  // Pauses of the speaker's that the template lacks: a break after the template word whose end the
  // first warp maps nearest to the pause, then a second warp.
  const std::vector<Extent> pauses = pausesWithin(audio.pcm, audio.sample_rate, target, step);
  if (!pauses.empty() && !spoken.words.empty()) {
    std::vector<double> breaks(spoken.words.size(), 0.0);
    for (const Extent& pause : pauses) {
      const double audio_frame = (pause.begin - b.origin) / step;
      std::size_t nearest_frame = 0;
      for (std::size_t i = 0; i < path.size(); ++i) {
        if (std::abs(path[i] - audio_frame) < std::abs(path[nearest_frame] - audio_frame)) nearest_frame = i;
      }
      const double template_time = a.origin + static_cast<double>(nearest_frame) * step;
      const auto distance = [&](std::size_t w) {
        return std::abs(spoken.seconds(spoken.words[w].end) - template_time);
      };
      std::size_t word = 0;
      for (std::size_t k = 0; k < spoken.words.size(); ++k) {
        if (distance(k) < distance(word)) word = k;
      }
      if (word + 1 < spoken.words.size()) breaks[word] += pause.end - pause.begin;
    }
    if (std::any_of(breaks.begin(), breaks.end(), [](double seconds) { return seconds > 0; })) {
      request.text = withBreaks(text, spoken.words, breaks);
      request.ssml = true;
      spoken = espeak.synthesize(request);
      model = voicedExtent(spoken.pcm, spoken.sample_rate, step);
      a = featuresOf(spoken.pcm, spoken.sample_rate, model, step);
      path = warp(a.frames, b.frames, band(), options.step_penalty);
    }
  }

  const double audio_seconds = static_cast<double>(audio.pcm.size()) / audio.sample_rate;
  const double first = a.origin, last = a.origin + static_cast<double>(path.size() - 1) * step;
  const auto mapTime = [&](double t) {
    double mapped = 0;
    if (t <= first) {
      mapped = b.origin + path.front() * step - (first - t);
    } else if (t >= last) {
      mapped = b.origin + path.back() * step + (t - last);
    } else {
      const double x = (t - first) / step;
      const auto k = static_cast<std::size_t>(x);
      const double f = x - static_cast<double>(k);
      mapped = b.origin + ((1 - f) * path[k] + f * path[std::min(k + 1, path.size() - 1)]) * step;
    }
    return std::clamp(mapped, 0.0, audio_seconds);
  };
  const auto toSample = [&](double template_sample) {
    return static_cast<std::int64_t>(
        std::llround(mapTime(template_sample / spoken.sample_rate) * audio.sample_rate));
  };

  Utterance out;
  out.sample_rate = audio.sample_rate;
  out.pcm = audio.pcm;
  out.language = spoken.language;
  std::int64_t previous = 0;
  for (const PhonemeEvent& p : spoken.phonemes) {
    const std::int64_t start = std::max(previous, toSample(static_cast<double>(p.start)));
    const std::int64_t end = std::max(start, toSample(static_cast<double>(p.start + p.duration)));
    out.phonemes.push_back({p.phoneme, start, end - start});
    previous = end;
  }
  for (const auto* spans : {&spoken.words, &spoken.sentences}) {
    auto& into = spans == &spoken.words ? out.words : out.sentences;
    for (const TextSpan& s : *spans) {
      const std::int64_t start = toSample(static_cast<double>(s.start));
      into.push_back({s.text, start, std::max(start, toSample(static_cast<double>(s.end)))});
    }
  }
  return out;
}

// The words of `text` with their pronunciations: the CMU dictionary's, else espeak-ng's phonemes of
// the word in ARPAbet; words of neither (punctuation alone) are left out.
struct SpokenWord {
  std::string text;
  Pronunciations pronunciations;
};

std::vector<SpokenWord> spokenWords(EspeakEngine& espeak, std::string_view text, const std::string& voice) {
  std::vector<std::string> tokens;
  const auto inWord = [](unsigned char c) { return std::isalnum(c) || c == '\'' || c >= 0x80; };
  for (std::size_t k = 0; k < text.size();) {
    if (!inWord(static_cast<unsigned char>(text[k]))) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end < text.size() && inWord(static_cast<unsigned char>(text[end]))) ++end;
    tokens.emplace_back(text.substr(k, end - k));
    k = end;
  }
  std::vector<Pronunciations> known = cmuPronunciations(tokens);
  std::vector<SpokenWord> out;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    SpokenWord word{tokens[k], std::move(known[k])};
    if (word.pronunciations.empty()) {
      std::vector<std::string> phones;
      std::istringstream mnemonics(espeak.phonemize(word.text, voice));
      for (std::string mnemonic; mnemonics >> mnemonic;) {
        for (std::string& phone : arpabetOfEspeak(mnemonic)) phones.push_back(std::move(phone));
      }
      if (phones.empty()) continue;
      word.pronunciations.push_back(std::move(phones));
    }
    out.push_back(std::move(word));
  }
  return out;
}
// PocketSphinx's alignment of `words` as an utterance of `audio`; none when it finds no path.
std::optional<Utterance> alignByAcousticModel(const Audio& audio, std::string_view text,
                                              const std::vector<SpokenWord>& words) {
  std::vector<Pronunciations> pronunciations;
  for (const SpokenWord& word : words) pronunciations.push_back(word.pronunciations);
  const std::vector<SphinxPhone> phones = sphinxAlign(audio, pronunciations);
  if (phones.empty()) return std::nullopt;
  std::vector<std::size_t> kept;
  Utterance out = utteranceOfSphinxPhones(audio, phones, &kept);
  for (std::size_t k = 0; k < out.phonemes.size(); ++k) {
    const SphinxPhone& phone = phones[kept[k]];
    if (phone.phone == "SIL") continue;
    const std::int64_t start = out.phonemes[k].start, end = start + out.phonemes[k].duration;
    if (out.words.size() <= phone.word) {
      out.words.resize(phone.word + 1, {"", start, end});
      out.words.back() = {words[phone.word].text, start, end};
    }
    out.words[phone.word].end = end;
  }
  const auto total = static_cast<std::int64_t>(audio.pcm.size());
  // The decoder's last frame may end short of the audio's last sample.
  if (!out.phonemes.empty()) out.phonemes.back().duration = total - out.phonemes.back().start;
  if (!out.words.empty())
    out.sentences.push_back({std::string(text), out.words.front().start, out.words.back().end});
  return out;
}

}  // namespace

Utterance alignText(EspeakEngine& espeak, const Audio& audio, std::string_view text, const std::string& voice,
                    const AlignmentOptions& options) {
  const Extent target =
      audio.pcm.empty() ? Extent{-1, -1} : voicedExtent(audio.pcm, audio.sample_rate, options.step);
  if (target.begin < 0) {
    throw InputError(
        errorText("speech::alignText", "audio", "speech (a frame within 35 dB of the loudest)", "silence"));
  }
  const AlignmentMethod method = options.method != AlignmentMethod::kByLanguage ? options.method
                                 : languageOfVoice(voice) == "en" ? AlignmentMethod::kAcousticModel
                                                                  : AlignmentMethod::kTemplateWarp;
  if (method == AlignmentMethod::kAcousticModel) {
    requireUtf8(text, "speech::alignText");
    const std::vector<SpokenWord> words = spokenWords(espeak, text, voice);
    if (words.empty()) {
      throw InputError(errorText("speech::alignText", "text", "words espeak-ng speaks", quote(text)));
    }
    if (std::optional<Utterance> aligned = alignByAcousticModel(audio, text, words))
      return std::move(*aligned);
  }
  return alignByTemplate(espeak, audio, target, text, voice, options);
}

}  // namespace mien::speech
