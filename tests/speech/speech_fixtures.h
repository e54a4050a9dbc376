// Shared by the speech tests: the shipped assets, one espeak-ng engine, the fixed sentence lists.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "emotion/model.h"
#include "speech/espeak_engine.h"
#include "speech/speak.h"
#include "tests/support/shared_data.h"

namespace mien::test {

inline const speech::SpeechAssets& speechAssets() {
  static const speech::SpeechAssets assets = speech::loadShippedSpeechAssets();
  return assets;
}

// Expression `name` of the shipped Ekman model at `intensity`, shaped by the shipped
// articulation styles: what agent/ hands speech/ for `--emotion NAME=INTENSITY`.
inline speech::ExpressionInput ekmanExpression(std::string_view name, double intensity = 1.0) {
  static const emotion::Model model = emotion::findModel("ekman");
  face::FapValues faps{};
  for (std::size_t x = 0; x < model.expressionCount(); ++x) {
    if (model.expression_names[x] != name) continue;
    for (std::size_t k = 0; k < faps.size(); ++k) faps[k] = static_cast<float>(intensity) * model.expression_faps[x][k];
  }
  const speech::ExpressionWeight weight{name, intensity};
  return speech::speakingExpression(faps, speechAssets().articulation, {&weight, 1});
}

// Two expressions at once: FAPs add, articulation styles add (tension capped at 1).
inline speech::ExpressionInput combined(const speech::ExpressionInput& a, const speech::ExpressionInput& b) {
  speech::ExpressionInput sum = a;
  for (std::size_t k = 0; k < sum.faps.size(); ++k) sum.faps[k] += b.faps[k];
  sum.jaw_scale += b.jaw_scale;
  sum.lip_tension = std::min(1.0, sum.lip_tension + b.lip_tension);
  return sum;
}

inline speech::EspeakEngine& espeak() {
  static speech::EspeakEngine engine;
  return engine;
}

// The fixed sentences of tests/data/speech/sentences-LANG.txt.
inline std::vector<std::string> sentences(const std::string& language) {
  std::ifstream stream(testData("speech/sentences-" + language + ".txt"));
  std::vector<std::string> out;
  for (std::string line; std::getline(stream, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

inline bool isBilabial(const std::string& p) {
  return p == "p" || p == "b" || p == "m";
}

inline double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// RMS loudness of `pcm` in a window of `window` samples centred on `centre`.
inline double rmsAround(const std::vector<std::int16_t>& pcm, double centre, double window) {
  const auto begin = static_cast<std::ptrdiff_t>(std::max(0.0, centre - window / 2));
  const auto end =
      std::min(static_cast<std::ptrdiff_t>(pcm.size()), static_cast<std::ptrdiff_t>(centre + window / 2));
  double sum = 0;
  for (std::ptrdiff_t i = begin; i < end; ++i)
    sum += double(pcm[static_cast<std::size_t>(i)]) * pcm[static_cast<std::size_t>(i)];
  return end > begin ? std::sqrt(sum / static_cast<double>(end - begin)) : 0.0;
}

}  // namespace mien::test
