#include "speech/viseme_recognizer.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/error.h"
#include "config/schema.h"
#include "speech/audio_file.h"
#include "config/json_input.h"
#include "speech/speak.h"
#include "speech/sphinx.h"

namespace mien::speech {
namespace {

constexpr double kSilenceRange = kVisemeSilenceRange;
constexpr double kSilenceFloor = kVisemeSilenceFloor;
constexpr float kVarianceFloor = 0.01f;

// The viseme at sample `at` of `utterance`, by its phoneme in `table` (0 outside phonemes, pauses
// and unknown mnemonics).
int visemeAt(const Utterance& utterance, const PhonemeTable& table, std::int64_t at) {
  for (const PhonemeEvent& p : utterance.phonemes) {
    if (at < p.start || at >= p.start + p.duration) continue;
    if (p.phoneme.empty() || p.phoneme[0] == '_') return 0;
    const PhonemeRule* rule = table.find(p.phoneme);
    if (!rule) return 0;
    const bool second_half = at >= p.start + p.duration / 2;
    return second_half && rule->end_viseme >= 0 ? rule->end_viseme : rule->viseme;
  }
  return 0;
}

double logLikelihood(const VisemeModel& model, int v, std::span<const float> x) {
  const auto vi = static_cast<std::size_t>(v);
  double distance = 0;
  for (std::size_t c = 0; c < kMfccWidth; ++c) {
    const double d = x[c] - model.mean[vi][c];
    distance += d * d / model.variance[vi][c];
  }
  return model.log_prior[vi] - 0.5 * (distance + model.log_normaliser[vi]);
}

void setLogNormalisers(VisemeModel& model) {
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    model.log_normaliser[v] = 0;
    for (std::size_t c = 0; c < kMfccWidth; ++c)
      model.log_normaliser[v] += std::log(2 * 3.141592653589793 * model.variance[v][c]);
  }
}

}  // namespace

std::vector<int> timedVisemeFrames(const Utterance& utterance, const PhonemeTable& table, double step) {
  const auto count = static_cast<std::size_t>(std::floor(utterance.duration() / step)) + 1;
  std::vector<int> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    const auto at =
        static_cast<std::int64_t>(std::llround(static_cast<double>(k) * step * utterance.sample_rate));
    out[k] = visemeAt(utterance, table, at);
  }
  return out;
}

std::string VisemeModel::toJson(const std::vector<std::string>& sources) const {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "{\n  \"format\": \"mien-viseme-model-1\",\n  \"sources\": [";
  for (std::size_t i = 0; i < sources.size(); ++i)
    out << (i ? ", " : "") << nlohmann::json(sources[i]).dump();
  out << "],\n  \"step\": " << step << ",\n  \"switch_penalty\": " << switch_penalty
      << ",\n  \"classes\": [\n";
  for (int v = 0; v < kVisemeCount; ++v) {
    const auto vi = static_cast<std::size_t>(v);
    out << "    {\"viseme\": " << v << ", \"frames\": " << frames[vi] << ", \"log_prior\": " << log_prior[vi]
        << ",\n     \"mean\": [";
    for (std::size_t c = 0; c < kMfccWidth; ++c) out << (c ? ", " : "") << mean[vi][c];
    out << "],\n     \"variance\": [";
    for (std::size_t c = 0; c < kMfccWidth; ++c) out << (c ? ", " : "") << variance[vi][c];
    out << "]}" << (v + 1 < kVisemeCount ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  return out.str();
}

VisemeModel VisemeModel::fromJson(std::string_view text, std::string_view source) {
  const JsonInput input{source, "speech::VisemeModel::fromJson"};
  const nlohmann::json json = input.parse(text);
  if (!json.is_object() || !json.contains("classes") || !json["classes"].is_array()) {
    throw input.error("classes", "an array of 15 classes", json.is_object() ? "nothing" : json.type_name());
  }
  const auto& classes = json["classes"];
  if (classes.size() != kVisemeCount) {
    throw input.error("classes", "15 classes", std::to_string(classes.size()));
  }
  VisemeModel model;
  if (json.contains("step")) model.step = input.number(json["step"], "step", 1e-4, 1);
  if (json.contains("switch_penalty"))
    model.switch_penalty = input.number(json["switch_penalty"], "switch_penalty", 0, 1e9);
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    const auto& item = classes[v];
    for (const char* key : {"mean", "variance"}) {
      if (!item.contains(key) || !item[key].is_array() || item[key].size() != kMfccWidth) {
        throw input.error(std::string(key) + "[" + std::to_string(v) + "]", "26 numbers",
                          item.contains(key) ? std::to_string(item[key].size()) : "nothing");
      }
    }
    const std::string at = "classes[" + std::to_string(v) + "].";
    if (item.contains("frames")) {
      const double frames = input.number(item["frames"], at + "frames", 0, 2147483647);
      if (frames != std::floor(frames))
        throw input.error(at + "frames", "a whole number", shown(item["frames"]));
      model.frames[v] = static_cast<int>(frames);
    }
    model.log_prior[v] =
        item.contains("log_prior") ? input.number(item["log_prior"], at + "log_prior", -1e12, 0) : -1e9;
    constexpr double kMostFloat = 1e30;  // features and variances are floats: no overflow to infinity
    for (std::size_t c = 0; c < kMfccWidth; ++c) {
      const std::string index = "[" + std::to_string(c) + "]";
      model.mean[v][c] =
          static_cast<float>(input.number(item["mean"][c], at + "mean" + index, -kMostFloat, kMostFloat));
      model.variance[v][c] = std::max(
          kVarianceFloor,
          static_cast<float>(input.number(item["variance"][c], at + "variance" + index, 0, kMostFloat)));
    }
  }
  setLogNormalisers(model);
  return model;
}

VisemeModel loadShippedVisemeModel() {
  const auto file = shippedSpeechDir() / "viseme_model.json";
  return VisemeModel::fromJson(config::readFile(file, "speech::loadShippedVisemeModel"), file.string());
}

VisemeModel trainVisemeModel(TtsEngine& engine, std::string_view corpus,
                             const std::vector<PhonemeTable>& tables) {
  VisemeModel model;
  std::array<std::array<double, kMfccWidth>, kVisemeCount> sum{}, square{};
  forEachCorpusUtterance(
      engine, corpus, tables, "speech::trainVisemeModel",
      [&](const Utterance& utterance, const PhonemeTable& table) {
        const MfccFrames features = computeMfcc(utterance.pcm, utterance.sample_rate, model.step);
        const std::vector<float> energy = frameLogEnergy(utterance.pcm, utterance.sample_rate, model.step);
        const float loudest = *std::max_element(energy.begin(), energy.end());
        for (std::size_t k = 0; k < features.count(); ++k) {
          // Silence is decided by energy.
          if (energy[k] < std::max(loudest - kSilenceRange, kSilenceFloor)) continue;
          const auto at = static_cast<std::int64_t>(
              std::llround(static_cast<double>(k) * model.step * utterance.sample_rate));
          const auto v = static_cast<std::size_t>(visemeAt(utterance, table, at));
          const auto x = features.frame(k);
          for (std::size_t c = 0; c < kMfccWidth; ++c) {
            sum[v][c] += x[c];
            square[v][c] += double(x[c]) * x[c];
          }
          ++model.frames[v];
        }
      });
  int total = 0;
  for (int n : model.frames) total += n;
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    const double n = model.frames[v];
    model.log_prior[v] = n > 0 ? std::log(n / std::max(1, total)) : -1e9;
    for (std::size_t c = 0; c < kMfccWidth; ++c) {
      const double mean = n > 0 ? sum[v][c] / n : 0.0;
      model.mean[v][c] = static_cast<float>(mean);
      model.variance[v][c] =
          std::max(kVarianceFloor, static_cast<float>(n > 1 ? square[v][c] / n - mean * mean : 1.0));
    }
  }
  setLogNormalisers(model);
  return model;
}

namespace {

// The Viterbi path of decodeVisemeFrames, each class's log-likelihood scaled by `gaussian_weight`
// and, where `hint` (one class per frame, or empty) names a class other than silence, every other
// class charged `disagreement`.
void decodeHinted(const VisemeModel& model, std::span<const float> features, std::span<const float> energy,
                  double silence_db, std::span<const int> hint, double gaussian_weight, double disagreement,
                  double switch_penalty, std::span<std::array<std::uint8_t, kVisemeCount>> back,
                  std::span<int> classes) {
  const std::size_t count = energy.size();
  // Viterbi: score[v] is the best path ending in class v; back[k][v] the class before it.
  std::array<double, kVisemeCount> score{}, next{};
  constexpr double kForbidden = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < count; ++k) {
    const bool silent = energy[k] < silence_db;
    const int hinted = hint.empty() ? 0 : hint[k];
    std::size_t best_previous = 0;
    for (std::size_t v = 1; v < kVisemeCount; ++v) {
      if (score[v] > score[best_previous]) best_previous = v;
    }
    for (std::size_t v = 0; v < kVisemeCount; ++v) {
      double emission = kForbidden;
      if (silent) {
        // A hinted class holds through quiet frames (the closure of a stop), silence the rest.
        if (v == 0) emission = hinted > 0 ? -disagreement : 0.0;
        if (hinted > 0 && static_cast<int>(v) == hinted) emission = 0.0;
      } else if (model.frames[v] > 0) {
        emission = gaussian_weight *
                   logLikelihood(model, static_cast<int>(v), features.subspan(k * kMfccWidth, kMfccWidth));
        if (hinted > 0 && static_cast<int>(v) != hinted) emission -= disagreement;
      }
      const double stay = score[v], change = score[best_previous] - switch_penalty;
      const bool from_other = k > 0 && change > stay;
      next[v] = (k == 0 ? 0.0 : std::max(stay, change)) + emission;
      back[k][v] = static_cast<std::uint8_t>(from_other ? best_previous : v);
    }
    score = next;
  }
  if (count == 0) return;
  std::size_t v = static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  for (std::size_t k = count; k-- > 0;) {
    classes[k] = static_cast<int>(v);
    v = back[k][v];
  }
}

// The classes of `audio` (at kMfccRate) by decodeHinted.
std::vector<int> hintedClasses(const VisemeModel& model, const Audio& audio, std::span<const int> hint,
                               double gaussian_weight, double disagreement, double switch_penalty) {
  if (audio.pcm.empty()) return {};
  const MfccFrames features = computeMfcc(audio.pcm, audio.sample_rate, model.step);
  const std::vector<float> energy = frameLogEnergy(audio.pcm, audio.sample_rate, model.step);
  const float loudest = *std::max_element(energy.begin(), energy.end());
  std::size_t count = std::min(features.count(), energy.size());
  if (!hint.empty()) count = std::min(count, hint.size());
  std::vector<std::array<std::uint8_t, kVisemeCount>> back(count);
  std::vector<int> classes(count);
  decodeHinted(model, std::span<const float>(features.rows).first(count * kMfccWidth),
               std::span<const float>(energy).first(count), std::max(loudest - kSilenceRange, kSilenceFloor),
               hint.empty() ? hint : hint.first(count), gaussian_weight, disagreement, switch_penalty, back,
               classes);
  return classes;
}

// An utterance of `audio` whose phonemes are the runs of `classes` (frame k covering
// [k − ½, k + ½) · step), named by kVisemeMnemonics.
Utterance utteranceOfClasses(const Audio& audio, const std::vector<int>& classes, double step) {
  Utterance out;
  out.sample_rate = audio.sample_rate;
  out.pcm = audio.pcm;
  out.language = "en";
  const auto total = static_cast<std::int64_t>(audio.pcm.size());
  const auto boundary = [&](std::size_t k) {
    const double t = (static_cast<double>(k) - 0.5) * step;
    return std::clamp<std::int64_t>(std::llround(t * audio.sample_rate), 0, total);
  };
  for (std::size_t k = 0; k < classes.size();) {
    std::size_t end = k;
    while (end < classes.size() && classes[end] == classes[k]) ++end;
    const std::int64_t start = boundary(k), stop = end == classes.size() ? total : boundary(end);
    if (stop > start)
      out.phonemes.push_back({kVisemeMnemonics[static_cast<std::size_t>(classes[k])], start, stop - start});
    k = end;
  }
  return out;
}

}  // namespace

void decodeVisemeFrames(const VisemeModel& model, std::span<const float> features,
                        std::span<const float> energy, double silence_db,
                        std::span<std::array<std::uint8_t, kVisemeCount>> back, std::span<int> classes) {
  decodeHinted(model, features, energy, silence_db, {}, 1.0, 0.0, model.switch_penalty, back, classes);
}

std::vector<int> recognizeVisemeFrames(const VisemeModel& model, const Audio& audio) {
  return hintedClasses(model, resampleAudio(audio, kMfccRate, ResampleQuality::kFastest), {}, 1.0, 0.0,
                       model.switch_penalty);
}

Utterance recognizeVisemes(const VisemeModel& model, const Audio& audio) {
  return utteranceOfClasses(audio, recognizeVisemeFrames(model, audio), model.step);
}

Utterance recognizeEnglishPhonemes(const Audio& audio) {
  return utteranceOfSphinxPhones(audio, sphinxRecognizePhones(audio));
}

Utterance recognizeSpeech(const VisemeModel& model, const PhonemeTable& english, const Audio& audio,
                          std::string_view language) {
  if (language != "en" || audio.pcm.empty()) return recognizeVisemes(model, audio);
  // One resampling for the phones, the features and the energy alike.
  const Audio input = resampleAudio(audio, kMfccRate, ResampleQuality::kFastest);
  const std::vector<int> hint =
      timedVisemeFrames(utteranceOfSphinxPhones(input, sphinxRecognizePhones(input)), english, model.step);
  return utteranceOfClasses(
      audio, hintedClasses(model, input, hint, 1.0, kEnglishDisagreement, kEnglishSwitchPenalty), model.step);
}

}  // namespace mien::speech
