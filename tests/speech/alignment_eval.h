// Shared by the alignment and recognition tests and benchmarks: the Crystal TTVS English demo's
// reference phonemes, the espeak-ng audio with known timings, and one way to score boundaries.
#pragma once

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "speech/speak.h"
#include "speech/tts.h"
#include "tests/support/shared_data.h"

namespace mien::test {

// The words of demoEnglish.wav, read off its reference phonemes (demoEnglish.txt holds only
// phonemes): g eh t ax ng | m eh r iy d | ax z | s ah m th ax ng | (pause) y uw | d uw | n aa t |
// w aa n t | t ax | t ey k | l ay t l iy.
inline constexpr const char* kDemoEnglishText =
    "Getting married is something you do not want to take lightly.";

struct ReferencePhoneme {
  std::string label;  // the file's own label (ARPAbet-like, lower case)
  double start = 0;   // seconds
  double end = 0;     // seconds
};

// demoEnglish.txt: one phoneme a line, "LABEL PAUSE_BEFORE DURATION ..." in seconds, '#' comments;
// times accumulate from 0.
inline std::vector<ReferencePhoneme> readDemoReference(const std::filesystem::path& file) {
  std::ifstream stream(file);
  std::vector<ReferencePhoneme> out;
  double t = 0;
  for (std::string line; std::getline(stream, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ReferencePhoneme p;
    double pause = 0, duration = 0;
    if (!(fields >> p.label >> pause >> duration)) continue;
    t += pause;
    p.start = t;
    t += duration;
    p.end = t;
    out.push_back(p);
  }
  return out;
}

// The viseme (visemes.csv) of an ARPAbet label, as the shipped English table maps the espeak-ng
// phoneme of the same sound (diphthongs by their first half).
inline int arpabetViseme(const std::string& label) {
  static const std::map<std::string, int> table = {
      {"p", 1},   {"b", 1},   {"m", 1},   {"f", 2},   {"v", 2},   {"th", 3},  {"dh", 3},
      {"t", 4},   {"d", 4},   {"dx", 4},  {"k", 5},   {"g", 5},   {"ng", 5},  {"ch", 6},
      {"jh", 6},  {"sh", 6},  {"zh", 6},  {"s", 7},   {"z", 7},   {"n", 8},   {"l", 8},
      {"r", 9},   {"er", 11}, {"aa", 10}, {"ah", 10}, {"ay", 10}, {"aw", 10}, {"ae", 10},
      {"eh", 11}, {"ey", 11}, {"ax", 11}, {"ih", 12}, {"iy", 12}, {"y", 12},  {"ao", 13},
      {"oy", 13}, {"ow", 13}, {"uh", 14}, {"uw", 14}, {"w", 14},  {"hh", 0}};
  const auto it = table.find(label);
  return it == table.end() ? 0 : it->second;
}

// The viseme of an espeak-ng mnemonic in `table` (0 for pauses and unknowns).
inline int mnemonicViseme(const speech::PhonemeTable& table, const std::string& mnemonic) {
  const speech::PhonemeRule* rule = table.find(mnemonic);
  return rule ? rule->viseme : 0;
}

inline bool isPause(const std::string& mnemonic) {
  return !mnemonic.empty() && mnemonic[0] == '_';
}

// Pairs (i, j) of a minimal edit script between sequences of lengths n and m (Needleman–Wunsch:
// substitution costs `differ(i, j)` (0 or 1), a gap 1), in order.
template <typename Differ>
std::vector<std::pair<std::size_t, std::size_t>> matchSequences(std::size_t n, std::size_t m, Differ differ) {
  std::vector<std::vector<int>> cost(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) cost[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) cost[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      cost[i][j] =
          std::min({cost[i - 1][j - 1] + differ(i - 1, j - 1), cost[i - 1][j] + 1, cost[i][j - 1] + 1});
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = n, j = m; i > 0 && j > 0;) {
    if (cost[i][j] == cost[i - 1][j - 1] + differ(i - 1, j - 1)) {
      pairs.emplace_back(--i, --j);
    } else if (cost[i][j] == cost[i - 1][j] + 1) {
      --i;
    } else {
      --j;
    }
  }
  std::reverse(pairs.begin(), pairs.end());
  return pairs;
}

inline std::vector<const speech::PhonemeEvent*> spokenPhonemes(const speech::Utterance& u) {
  std::vector<const speech::PhonemeEvent*> out;
  for (const auto& p : u.phonemes) {
    if (!isPause(p.phoneme)) out.push_back(&p);
  }
  return out;
}

// Phoneme-boundary errors (seconds) of `aligned` against the demo's reference: the two phoneme
// strings (pauses dropped) are matched by matchSequences (a substitution within one viseme costs
// 0), and each matched pair gives the error of its start; the last pair gives that of its end too.
inline std::vector<double> demoBoundaryErrors(const speech::Utterance& aligned,
                                              const std::vector<ReferencePhoneme>& reference,
                                              const speech::PhonemeTable& table) {
  const auto ours = spokenPhonemes(aligned);
  const auto pairs = matchSequences(ours.size(), reference.size(), [&](std::size_t i, std::size_t j) {
    return mnemonicViseme(table, ours[i]->phoneme) == arpabetViseme(reference[j].label) ? 0 : 1;
  });
  std::vector<double> errors;
  for (const auto& [i, j] : pairs)
    errors.push_back(std::abs(aligned.seconds(ours[i]->start) - reference[j].start));
  if (!pairs.empty()) {
    const auto& [i, j] = pairs.back();
    errors.push_back(std::abs(aligned.seconds(ours[i]->start + ours[i]->duration) - reference[j].end));
  }
  return errors;
}

// Boundary errors (seconds) between two timings of one text (espeak-ng audio whose true timings are
// known; another voice or rate may differ by a phoneme or a pause): the spoken phonemes of both are
// matched by name (matchSequences), and each same-named pair gives the error of its start.
inline std::vector<double> espeakBoundaryErrors(const speech::Utterance& aligned,
                                                const speech::Utterance& truth) {
  const auto ours = spokenPhonemes(aligned), true_ones = spokenPhonemes(truth);
  const auto pairs = matchSequences(ours.size(), true_ones.size(), [&](std::size_t i, std::size_t j) {
    return ours[i]->phoneme == true_ones[j]->phoneme ? 0 : 1;
  });
  std::vector<double> errors;
  for (const auto& [i, j] : pairs) {
    if (ours[i]->phoneme == true_ones[j]->phoneme)
      errors.push_back(std::abs(aligned.seconds(ours[i]->start) - truth.seconds(true_ones[j]->start)));
  }
  return errors;
}

// The q-quantile (0..1) of `values` (nearest rank).
inline double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(values.size()), 0.0, static_cast<double>(values.size() - 1)));
  return values[k];
}

}  // namespace mien::test

namespace mien::test {

// The reference viseme of each frame (centred at k · step) of the demo: that of the reference
// phoneme the centre falls in (arpabetViseme), 0 outside them; times shifted by `shift` seconds.
inline std::vector<int> demoVisemeFrames(const std::vector<ReferencePhoneme>& reference, std::size_t count,
                                         double step, double shift = 0) {
  std::vector<int> out(count, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) * step;
    for (const auto& p : reference) {
      if (t >= p.start + shift && t < p.end + shift) out[k] = arpabetViseme(p.label);
    }
  }
  return out;
}

// Share of frames whose classes agree (over the shorter of the two).
inline double agreement(const std::vector<int>& a, const std::vector<int>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  std::size_t same = 0;
  for (std::size_t k = 0; k < n; ++k) same += a[k] == b[k];
  return n ? static_cast<double>(same) / static_cast<double>(n) : 0.0;
}

}  // namespace mien::test

namespace mien::test {

// tests/data/speech/demoEnglish.boundaries.yaml: mien's own phone boundaries of demoEnglish.wav,
// each read off the waveform by the acoustic rule its header documents.
struct AnnotatedBoundary {
  std::size_t phone = 0;  // index into DemoAnnotation::phones
  bool end = false;       // the phone's end (else its start)
  double time = 0;        // seconds
};

struct DemoAnnotation {
  std::vector<std::string> phones;  // ARPAbet labels, lower case, as demoEnglish.txt lists them
  std::vector<AnnotatedBoundary> boundaries;
};

inline DemoAnnotation readDemoAnnotation() {
  const YAML::Node root = YAML::LoadFile(testData("speech/demoEnglish.boundaries.yaml").string());
  DemoAnnotation out;
  for (const auto& phone : root["phones"]) out.phones.push_back(phone.as<std::string>());
  for (const auto& b : root["boundaries"])
    out.boundaries.push_back({b[0].as<std::size_t>(), b[1].as<std::string>() == "end", b[2].as<double>()});
  return out;
}

// Boundary errors (seconds) of `aligned` against the annotation: the aligned spoken phonemes and the
// annotated phones are matched by matchSequences (a substitution within one viseme costs 0); each
// annotated boundary of a matched phone gives the error of the matched phoneme's start (or end).
// `matched` (if given) counts the boundaries scored.
inline std::vector<double> annotatedBoundaryErrors(const speech::Utterance& aligned,
                                                   const DemoAnnotation& annotation,
                                                   const speech::PhonemeTable& table,
                                                   std::size_t* matched = nullptr) {
  const auto ours = spokenPhonemes(aligned);
  const auto pairs = matchSequences(ours.size(), annotation.phones.size(), [&](std::size_t i, std::size_t j) {
    return mnemonicViseme(table, ours[i]->phoneme) == arpabetViseme(annotation.phones[j]) ? 0 : 1;
  });
  std::map<std::size_t, const speech::PhonemeEvent*> of;
  for (const auto& [i, j] : pairs) of[j] = ours[i];
  std::vector<double> errors;
  for (const AnnotatedBoundary& b : annotation.boundaries) {
    const auto it = of.find(b.phone);
    if (it == of.end()) continue;
    const std::int64_t sample = it->second->start + (b.end ? it->second->duration : 0);
    errors.push_back(std::abs(aligned.seconds(sample) - b.time));
  }
  if (matched) *matched = errors.size();
  return errors;
}

// The viseme of an ARPAbet label in the second half of its span: a diphthong's end viseme (as
// speech::timedVisemeFrames labels espeak-ng's diphthongs), else arpabetViseme.
inline int arpabetEndViseme(const std::string& label) {
  static const std::map<std::string, int> ends = {{"ey", 12}, {"ay", 12}, {"oy", 12}, {"aw", 14}, {"ow", 14}};
  const auto it = ends.find(label);
  return it == ends.end() ? arpabetViseme(label) : it->second;
}

// The reference viseme of each frame (centred at k · step) from the annotation, -1 where it is not
// known: frames between two consecutive annotated boundaries take the viseme of the phones between
// them when those phones share one (a diphthong: its end viseme in the second half), 0 inside the
// pause (a phone's end followed by the next phone's start); frames before the first boundary, after
// the last, and between boundaries spanning phones of different visemes are unknown.
inline std::vector<int> annotatedVisemeFrames(const DemoAnnotation& annotation, std::size_t count,
                                              double step) {
  std::vector<int> out(count, -1);
  const auto& b = annotation.boundaries;
  for (std::size_t k = 0; k + 1 < b.size(); ++k) {
    int viseme = -1;
    std::string label;
    if (b[k].end) {
      viseme = 0;  // a pause
    } else {
      const std::size_t first = b[k].phone, last = b[k + 1].end ? b[k + 1].phone : b[k + 1].phone - 1;
      for (std::size_t p = first; p <= last && p < annotation.phones.size(); ++p) {
        const int v = arpabetViseme(annotation.phones[p]);
        viseme = p == first ? v : (v == viseme ? v : -2);
      }
      if (first == last) label = annotation.phones[first];
    }
    if (viseme < 0) continue;
    for (std::size_t f = 0; f < count; ++f) {
      const double t = static_cast<double>(f) * step;
      if (t < b[k].time || t >= b[k + 1].time) continue;
      const bool second_half = t >= (b[k].time + b[k + 1].time) / 2;
      out[f] = second_half && !label.empty() ? arpabetEndViseme(label) : viseme;
    }
  }
  return out;
}

// Share of the frames known in `reference` (not -1) whose classes agree; `known` (if given) counts them.
inline double knownAgreement(const std::vector<int>& recognised, const std::vector<int>& reference,
                             std::size_t* known = nullptr) {
  std::size_t same = 0, total = 0;
  for (std::size_t k = 0; k < std::min(recognised.size(), reference.size()); ++k) {
    if (reference[k] < 0) continue;
    ++total;
    same += recognised[k] == reference[k];
  }
  if (known) *known = total;
  return total ? static_cast<double>(same) / static_cast<double>(total) : 0.0;
}

// Boundary errors (seconds) between two timings of one text whose phoneme names may differ (an
// acoustic model's phones named as espeak-ng's): as espeakBoundaryErrors, but phonemes are matched and
// counted by viseme in `table`.
inline std::vector<double> espeakBoundaryErrorsByViseme(const speech::Utterance& aligned,
                                                        const speech::Utterance& truth,
                                                        const speech::PhonemeTable& table) {
  const auto ours = spokenPhonemes(aligned), true_ones = spokenPhonemes(truth);
  const auto same = [&](std::size_t i, std::size_t j) {
    return mnemonicViseme(table, ours[i]->phoneme) == mnemonicViseme(table, true_ones[j]->phoneme);
  };
  const auto pairs = matchSequences(ours.size(), true_ones.size(),
                                    [&](std::size_t i, std::size_t j) { return same(i, j) ? 0 : 1; });
  std::vector<double> errors;
  for (const auto& [i, j] : pairs) {
    if (same(i, j))
      errors.push_back(std::abs(aligned.seconds(ours[i]->start) - truth.seconds(true_ones[j]->start)));
  }
  return errors;
}

}  // namespace mien::test
