#include "speech/viseme_recognizer.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/error.h"
#include "config/json_input.h"
#include "config/schema.h"
#include "speech/audio_file.h"
#include "speech/speak.h"
#include "speech/sphinx.h"

namespace mien::speech {
namespace {

constexpr double kSilenceRange = kVisemeSilenceRange;
constexpr double kSilenceFloor = kVisemeSilenceFloor;
constexpr float kVarianceFloor = 0.01f;
constexpr const char* kModelFormat = "mien-viseme-model-2";
// A mixture is split while each Gaussian would keep at least this many frames per projected dimension.
constexpr int kFramesPerDimension = 4;

// The phoneme class (for the projection's scatter) and viseme at sample `at` of `utterance`, by
// its phoneme in `table`; pauses, unknown mnemonics and times outside the phonemes: viseme 0 and
// an empty phoneme.
struct FrameLabel {
  int viseme = 0;
  std::string phoneme;
};

FrameLabel labelAt(const Utterance& utterance, const PhonemeTable& table, std::int64_t at) {
  for (const PhonemeEvent& p : utterance.phonemes) {
    if (at < p.start || at >= p.start + p.duration) continue;
    if (p.phoneme.empty() || p.phoneme[0] == '_') return {};
    const PhonemeRule* rule = table.find(p.phoneme);
    if (!rule) return {};
    const bool second_half = at >= p.start + p.duration / 2 && rule->end_viseme >= 0;
    return {second_half ? rule->end_viseme : rule->viseme, p.phoneme + (second_half ? "/2" : "")};
  }
  return {};
}

int visemeAt(const Utterance& utterance, const PhonemeTable& table, std::int64_t at) {
  return labelAt(utterance, table, at).viseme;
}

// The spliced cepstra of frame k of `features` (frames × kMfccWidth) into `out`.
void splice(int context, std::span<const float> features, std::size_t k, std::span<float> out) {
  const auto count = static_cast<std::ptrdiff_t>(features.size() / kMfccWidth);
  std::size_t at = 0;
  for (int o = -context; o <= context; ++o) {
    const auto j = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(k) + o, 0, count - 1));
    for (std::size_t c = 0; c < kMfccCepstra; ++c) out[at++] = features[j * kMfccWidth + c];
  }
}

void project(const VisemeModel& model, std::span<const float> spliced, std::span<float> y) {
  const auto width = static_cast<Eigen::Index>(model.splicedWidth()),
             dims = static_cast<Eigen::Index>(model.dims);
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                   Eigen::OuterStride<>>
      projection(model.projection[0].data(), dims, width, Eigen::OuterStride<>(kVisemeMaxSpliced));
  const Eigen::Map<const Eigen::VectorXf> x(spliced.data(), width), mean(model.projection_mean.data(), width);
  std::array<float, kVisemeMaxSpliced> centred{};
  Eigen::Map<Eigen::VectorXf> d(centred.data(), width);
  d = x - mean;
  Eigen::Map<Eigen::VectorXf>(y.data(), dims).noalias() = projection * d;
}

// log Σ_m weight_m N(y; mean_m, variance_m) of one class.
double mixtureLogLikelihood(const VisemeModel& model, std::size_t v, std::span<const float> y) {
  std::array<double, kVisemeMaxComponents> terms{};
  double best = -std::numeric_limits<double>::infinity();
  const auto dims = static_cast<std::size_t>(model.dims);
  for (std::size_t m = 0; m < static_cast<std::size_t>(model.components); ++m) {
    const VisemeModel::Component& g = model.mixture[v][m];
    if (g.weight <= 0) {
      terms[m] = -std::numeric_limits<double>::infinity();
      continue;
    }
    double distance = 0;
    for (std::size_t d = 0; d < dims; ++d) {
      const double e = y[d] - g.mean[d];
      distance += e * e / g.variance[d];
    }
    terms[m] = g.log_normaliser - 0.5 * distance;
    best = std::max(best, terms[m]);
  }
  if (!std::isfinite(best)) return best;
  double sum = 0;
  for (std::size_t m = 0; m < static_cast<std::size_t>(model.components); ++m)
    sum += std::exp(terms[m] - best);
  return best + std::log(sum);
}

void setLogNormalisers(VisemeModel& model) {
  for (auto& mixture : model.mixture) {
    for (VisemeModel::Component& g : mixture) {
      g.log_normaliser = g.weight > 0 ? std::log(g.weight) : 0.0;
      for (std::size_t d = 0; d < static_cast<std::size_t>(model.dims); ++d)
        g.log_normaliser -= 0.5 * std::log(2 * 3.141592653589793 * g.variance[d]);
    }
  }
}

}  // namespace

void visemeFrameScores(const VisemeModel& model, std::span<const float> features, std::size_t k,
                       std::array<double, kVisemeCount>& scores) {
  std::array<float, kVisemeMaxSpliced> spliced{};
  std::array<float, kVisemeMaxDims> y{};
  splice(model.context, features, k, spliced);
  project(model, spliced, y);
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    scores[v] = model.frames[v] > 0 ? model.log_prior[v] + mixtureLogLikelihood(model, v, y)
                                    : -std::numeric_limits<double>::infinity();
  }
}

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

namespace {

void writeNumbers(std::ostringstream& out, std::span<const float> values) {
  out << "[";
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << "]";
}

}  // namespace

std::string VisemeModel::toJson(const std::vector<std::string>& sources) const {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "{\n  \"format\": \"" << kModelFormat << "\",\n  \"sources\": [";
  for (std::size_t i = 0; i < sources.size(); ++i)
    out << (i ? ", " : "") << nlohmann::json(sources[i]).dump();
  const auto width = static_cast<std::size_t>(splicedWidth()), d = static_cast<std::size_t>(dims);
  out << "],\n  \"step\": " << step << ",\n  \"switch_penalty\": " << switch_penalty
      << ",\n  \"context\": " << context << ",\n  \"dims\": " << dims << ",\n  \"components\": " << components
      << ",\n  \"projection\": {\n    \"mean\": ";
  writeNumbers(out, std::span<const float>(projection_mean).first(width));
  out << ",\n    \"rows\": [\n";
  for (std::size_t r = 0; r < d; ++r) {
    out << "      ";
    writeNumbers(out, std::span<const float>(projection[r]).first(width));
    out << (r + 1 < d ? ",\n" : "\n");
  }
  out << "    ]\n  },\n  \"classes\": [\n";
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    out << "    {\"viseme\": " << v << ", \"frames\": " << frames[v] << ", \"log_prior\": " << log_prior[v]
        << ", \"components\": [";
    std::size_t used = 0;
    for (std::size_t m = 0; m < static_cast<std::size_t>(components); ++m) used += mixture[v][m].weight > 0;
    for (std::size_t m = 0, written = 0; m < static_cast<std::size_t>(components); ++m) {
      const Component& g = mixture[v][m];
      if (g.weight <= 0) continue;
      out << "\n      {\"weight\": " << g.weight << ", \"mean\": ";
      writeNumbers(out, std::span<const float>(g.mean).first(d));
      out << ",\n       \"variance\": ";
      writeNumbers(out, std::span<const float>(g.variance).first(d));
      out << "}" << (++written < used ? "," : "");
    }
    out << "]}" << (v + 1 < kVisemeCount ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  return out.str();
}

namespace {

// The number at `json[key]` (absent: `fallback`), which must lie in [low, high].
double numberField(const JsonInput& input, const nlohmann::json& json, const std::string& path,
                   const char* key, double fallback, double low, double high, std::string_view expected) {
  if (!json.contains(key)) return fallback;
  const auto& value = json[key];
  if (!value.is_number() || value.get<double>() < low || value.get<double>() > high)
    throw input.error(path + key, expected, shown(value));
  return value.get<double>();
}

// `count` numbers of the array at `value` into `out`, each within +-1e30 (they are floats: no
// overflow to infinity, and none past a float's range) and raised to at least `floor`.
void readNumbers(const JsonInput& input, const nlohmann::json* value, const std::string& path,
                 std::size_t count, std::span<float> out, float floor = -std::numeric_limits<float>::max()) {
  constexpr double kMostFloat = 1e30;
  const std::string expected = std::to_string(count) + " numbers";
  if (!value || !value->is_array()) throw input.error(path, expected, value ? shown(*value) : "nothing");
  if (value->size() != count) throw input.error(path, expected, std::to_string(value->size()));
  for (std::size_t i = 0; i < count; ++i) {
    const double number =
        input.number((*value)[i], path + "[" + std::to_string(i) + "]", -kMostFloat, kMostFloat);
    out[i] = std::max(floor, static_cast<float>(number));
  }
}

const nlohmann::json* member(const nlohmann::json& json, const char* key) {
  return json.is_object() && json.contains(key) ? &json[key] : nullptr;
}

}  // namespace

VisemeModel VisemeModel::fromJson(std::string_view text, std::string_view source) {
  const JsonInput input{source, "speech::VisemeModel::fromJson"};
  const nlohmann::json json = input.parse(text);
  if (!json.is_object()) throw input.error("the document", "an object", shown(json));
  const nlohmann::json* format = member(json, "format");
  if (!format || *format != kModelFormat)
    throw input.error("format", quote(kModelFormat), format ? shown(*format) : "nothing");
  VisemeModel model;
  model.step = numberField(input, json, "", "step", model.step, 0.001, 0.1, "0.001 to 0.1 seconds");
  model.switch_penalty =
      numberField(input, json, "", "switch_penalty", model.switch_penalty, 0, 1e6, "0 to 1e6");
  const auto whole = [&](const char* key, int low, int high) {
    const nlohmann::json* value = member(json, key);
    if (!value || !value->is_number_integer() || value->get<int>() < low || value->get<int>() > high)
      throw input.error(key, "a whole number " + std::to_string(low) + " to " + std::to_string(high),
                        value ? shown(*value) : "nothing");
    return value->get<int>();
  };
  model.context = whole("context", 0, kVisemeMaxContext);
  const int width = model.splicedWidth();
  model.dims = whole("dims", 1, std::min(kVisemeMaxDims, width));
  model.components = whole("components", 1, kVisemeMaxComponents);
  const auto w = static_cast<std::size_t>(width), d = static_cast<std::size_t>(model.dims);
  const nlohmann::json* projection = member(json, "projection");
  readNumbers(input, projection ? member(*projection, "mean") : nullptr, "projection.mean", w,
              model.projection_mean);
  const nlohmann::json* rows = projection ? member(*projection, "rows") : nullptr;
  const std::string rows_expected = std::to_string(d) + " rows";
  if (!rows || !rows->is_array())
    throw input.error("projection.rows", rows_expected, rows ? shown(*rows) : "nothing");
  if (rows->size() != d) throw input.error("projection.rows", rows_expected, std::to_string(rows->size()));
  for (std::size_t r = 0; r < d; ++r)
    readNumbers(input, &(*rows)[r], "projection.rows[" + std::to_string(r) + "]", w, model.projection[r]);
  const nlohmann::json* classes = member(json, "classes");
  if (!classes || !classes->is_array())
    throw input.error("classes", "an array of 15 classes", classes ? shown(*classes) : "nothing");
  if (classes->size() != kVisemeCount)
    throw input.error("classes", "15 classes", std::to_string(classes->size()));
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    const auto& item = (*classes)[v];
    const std::string path = "classes[" + std::to_string(v) + "]";
    if (!item.is_object()) throw input.error(path, "an object", shown(item));
    model.frames[v] =
        static_cast<int>(numberField(input, item, path + ".", "frames", 0, 0, 1e9, "0 to 1e9 frames"));
    model.log_prior[v] =
        numberField(input, item, path + ".", "log_prior", -1e9, -1e9, 0, "a number -1e9 to 0");
    const nlohmann::json* mixture = member(item, "components");
    const std::string expected = "1 to " + std::to_string(model.components) + " components";
    if (!mixture || !mixture->is_array())
      throw input.error(path + ".components", expected, mixture ? shown(*mixture) : "nothing");
    if (mixture->empty() || mixture->size() > static_cast<std::size_t>(model.components))
      throw input.error(path + ".components", expected, std::to_string(mixture->size()));
    for (std::size_t m = 0; m < mixture->size(); ++m) {
      const auto& g = (*mixture)[m];
      const std::string at = path + ".components[" + std::to_string(m) + "]";
      Component& out = model.mixture[v][m];
      out.weight = numberField(input, g, at + ".", "weight", -1, 0, 1, "a number 0 to 1");
      if (out.weight < 0) throw input.error(at + ".weight", "a number 0 to 1", "nothing");
      readNumbers(input, member(g, "mean"), at + ".mean", d, out.mean);
      readNumbers(input, member(g, "variance"), at + ".variance", d, out.variance, kVarianceFloor);
    }
  }
  setLogNormalisers(model);
  return model;
}

VisemeModel loadShippedVisemeModel() {
  const auto file = shippedSpeechDir() / "viseme_model.json";
  return VisemeModel::fromJson(config::readFile(file, "speech::loadShippedVisemeModel"), file.string());
}

namespace {

// The mixture of one class over its projected frames (rows of `dims`), grown by splitting.
void trainMixture(VisemeModel& model, std::size_t v, const std::vector<float>& frames,
                  const VisemeTraining& training) {
  const auto dims = static_cast<std::size_t>(model.dims);
  const std::size_t n = frames.size() / dims;
  auto& mixture = model.mixture[v];
  if (n == 0) return;
  // One Gaussian: the class's mean and variance.
  {
    std::vector<double> sum(dims), square(dims);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t d = 0; d < dims; ++d) {
        sum[d] += frames[k * dims + d];
        square[d] += double(frames[k * dims + d]) * frames[k * dims + d];
      }
    mixture[0].weight = 1;
    for (std::size_t d = 0; d < dims; ++d) {
      const double mean = sum[d] / static_cast<double>(n);
      mixture[0].mean[d] = static_cast<float>(mean);
      mixture[0].variance[d] = std::max(
          kVarianceFloor, static_cast<float>(n > 1 ? square[d] / static_cast<double>(n) - mean * mean : 1.0));
    }
  }
  std::size_t used = 1;
  std::vector<double> posterior(static_cast<std::size_t>(kVisemeMaxComponents));
  while (2 * used <= static_cast<std::size_t>(training.components) &&
         n >= 2 * used * dims * static_cast<std::size_t>(kFramesPerDimension)) {
    // Split each Gaussian in two, its means 0.2 standard deviations either side (HHEd's MU).
    for (std::size_t m = 0; m < used; ++m) {
      VisemeModel::Component& a = mixture[m];
      VisemeModel::Component& b = mixture[m + used];
      b = a;
      a.weight = b.weight = a.weight / 2;
      for (std::size_t d = 0; d < dims; ++d) {
        const float offset = 0.2f * std::sqrt(a.variance[d]);
        a.mean[d] -= offset;
        b.mean[d] += offset;
      }
    }
    used *= 2;
    for (int iteration = 0; iteration < training.iterations; ++iteration) {
      setLogNormalisers(model);
      std::vector<double> count(used), sum(used * dims), square(used * dims);
      for (std::size_t k = 0; k < n; ++k) {
        const float* y = frames.data() + k * dims;
        double best = -std::numeric_limits<double>::infinity();
        for (std::size_t m = 0; m < used; ++m) {
          double distance = 0;
          for (std::size_t d = 0; d < dims; ++d) {
            const double e = y[d] - mixture[m].mean[d];
            distance += e * e / mixture[m].variance[d];
          }
          posterior[m] = mixture[m].weight > 0 ? mixture[m].log_normaliser - 0.5 * distance
                                               : -std::numeric_limits<double>::infinity();
          best = std::max(best, posterior[m]);
        }
        double total = 0;
        for (std::size_t m = 0; m < used; ++m) total += posterior[m] = std::exp(posterior[m] - best);
        for (std::size_t m = 0; m < used; ++m) {
          const double g = posterior[m] / total;
          count[m] += g;
          for (std::size_t d = 0; d < dims; ++d) {
            sum[m * dims + d] += g * y[d];
            square[m * dims + d] += g * double(y[d]) * y[d];
          }
        }
      }
      for (std::size_t m = 0; m < used; ++m) {
        VisemeModel::Component& g = mixture[m];
        g.weight = count[m] / static_cast<double>(n);
        // A Gaussian that lost its frames keeps its shape at its small weight.
        if (count[m] < static_cast<double>(dims)) continue;
        for (std::size_t d = 0; d < dims; ++d) {
          const double mean = sum[m * dims + d] / count[m];
          g.mean[d] = static_cast<float>(mean);
          g.variance[d] =
              std::max(kVarianceFloor, static_cast<float>(square[m * dims + d] / count[m] - mean * mean));
        }
      }
    }
  }
}

}  // namespace

VisemeModel trainVisemeModel(TtsEngine& engine, std::string_view corpus,
                             const std::vector<PhonemeTable>& tables, const VisemeTraining& training) {
  const std::string_view where = "speech::trainVisemeModel";
  if (training.context < 0 || training.context > kVisemeMaxContext)
    throw InputError(errorText(where, "training.context", "0 to " + std::to_string(kVisemeMaxContext),
                               std::to_string(training.context)));
  VisemeModel model;
  model.context = training.context;
  const int width = model.splicedWidth();
  if (training.dims < 1 || training.dims > std::min(kVisemeMaxDims, width))
    throw InputError(errorText(where, "training.dims",
                               "1 to " + std::to_string(kVisemeMaxDims) + " and at most the spliced width",
                               std::to_string(training.dims)));
  if (training.components < 1 || training.components > kVisemeMaxComponents)
    throw InputError(errorText(where, "training.components", "1 to " + std::to_string(kVisemeMaxComponents),
                               std::to_string(training.components)));
  model.dims = training.dims;
  model.components = training.components;
  const auto w = static_cast<Eigen::Index>(width);
  // The spliced frames louder than silence, their visemes and phoneme classes.
  std::vector<float> spliced;
  std::vector<int> visemes, phonemes;
  std::map<std::string, int> phoneme_ids;
  forEachCorpusUtterance(
      engine, corpus, tables, where, [&](const Utterance& utterance, const PhonemeTable& table) {
        const MfccFrames features = computeMfcc(utterance.pcm, utterance.sample_rate, model.step);
        const std::vector<float> energy = frameLogEnergy(utterance.pcm, utterance.sample_rate, model.step);
        const float loudest = *std::max_element(energy.begin(), energy.end());
        const std::size_t count = std::min(features.count(), energy.size());
        const std::span<const float> rows = std::span<const float>(features.rows).first(count * kMfccWidth);
        for (std::size_t k = 0; k < count; ++k) {
          // Silence is decided by energy.
          if (energy[k] < std::max(loudest - kSilenceRange, kSilenceFloor)) continue;
          const auto at = static_cast<std::int64_t>(
              std::llround(static_cast<double>(k) * model.step * utterance.sample_rate));
          const FrameLabel label = labelAt(utterance, table, at);
          const auto id = phoneme_ids.try_emplace(utterance.language + " " + label.phoneme,
                                                  static_cast<int>(phoneme_ids.size()));
          visemes.push_back(label.viseme);
          phonemes.push_back(id.first->second);
          spliced.resize(spliced.size() + static_cast<std::size_t>(width));
          splice(model.context, rows, k, std::span<float>(spliced).last(static_cast<std::size_t>(width)));
        }
      });
  const std::size_t n = visemes.size();
  if (n == 0) throw InputError(errorText(where, "corpus", "speech louder than silence", "none"));
  // Fisher's discriminant over the phoneme classes: S_b v = λ S_w v, the eigenvectors of the
  // largest λ, scaled so that vᵀ S_w v = 1 (Eigen's GeneralizedSelfAdjointEigenSolver).
  const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> x(
      spliced.data(), static_cast<Eigen::Index>(n), w);
  const std::size_t classes = phoneme_ids.size();
  Eigen::MatrixXd class_sum = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(classes), w);
  Eigen::VectorXd class_count = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(classes));
  Eigen::MatrixXd total = Eigen::MatrixXd::Zero(w, w);
  constexpr Eigen::Index kBlock = 4096;
  for (Eigen::Index begin = 0; begin < static_cast<Eigen::Index>(n); begin += kBlock) {
    const Eigen::Index rows = std::min<Eigen::Index>(kBlock, static_cast<Eigen::Index>(n) - begin);
    const Eigen::MatrixXd block = x.middleRows(begin, rows).cast<double>();
    total.noalias() += block.transpose() * block;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto p = static_cast<Eigen::Index>(phonemes[k]);
    class_sum.row(p) += x.row(static_cast<Eigen::Index>(k)).cast<double>();
    class_count(p) += 1;
  }
  const Eigen::RowVectorXd mean = class_sum.colwise().sum() / static_cast<double>(n);
  Eigen::MatrixXd between = Eigen::MatrixXd::Zero(w, w);
  for (Eigen::Index p = 0; p < static_cast<Eigen::Index>(classes); ++p) {
    const Eigen::RowVectorXd centre = class_sum.row(p) / class_count(p) - mean;
    between += class_count(p) * centre.transpose() * centre;
  }
  const double frames = static_cast<double>(n);
  Eigen::MatrixXd within = (total - frames * mean.transpose() * mean - between) / frames;
  between /= frames;
  within.diagonal().array() += 1e-6 * within.trace() / static_cast<double>(w);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(between, within);
  if (solver.info() != Eigen::Success)
    throw RuntimeError(errorText(where, "the within-phoneme scatter of the corpus's frames"));
  for (int d = 0; d < model.dims; ++d) {
    Eigen::VectorXd axis = solver.eigenvectors().col(w - 1 - d);
    // One sign for each axis: its largest entry positive.
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0) axis = -axis;
    for (Eigen::Index i = 0; i < w; ++i)
      model.projection[static_cast<std::size_t>(d)][static_cast<std::size_t>(i)] =
          static_cast<float>(axis(i));
  }
  for (Eigen::Index i = 0; i < w; ++i)
    model.projection_mean[static_cast<std::size_t>(i)] = static_cast<float>(mean(i));
  // Each class's mixture over its projected frames.
  std::array<std::vector<float>, kVisemeCount> projected;
  std::array<float, kVisemeMaxDims> y{};
  for (std::size_t k = 0; k < n; ++k) {
    project(model,
            std::span<const float>(spliced).subspan(k * static_cast<std::size_t>(width),
                                                    static_cast<std::size_t>(width)),
            y);
    auto& into = projected[static_cast<std::size_t>(visemes[k])];
    into.insert(into.end(), y.begin(), y.begin() + model.dims);
  }
  for (std::size_t v = 0; v < kVisemeCount; ++v) {
    model.frames[v] = static_cast<int>(projected[v].size() / static_cast<std::size_t>(model.dims));
    model.log_prior[v] = model.frames[v] > 0 ? std::log(model.frames[v] / frames) : -1e9;
    trainMixture(model, v, projected[v], training);
  }
  setLogNormalisers(model);
  return model;
}

namespace {

using ClassScores = std::array<double, kVisemeCount>;

// The Viterbi path of decodeVisemeFrames, each class's log-likelihood scaled by `gaussian_weight`
// and, where `hint` (one class per frame, or empty) names a class other than silence, every other
// class charged `disagreement`. `known` (empty, or one per frame): the frames' scores already
// computed (visemeFrameScores; only those of frames louder than `silence_db` are read).
void decodeHinted(const VisemeModel& model, std::span<const float> features, std::span<const float> energy,
                  double silence_db, std::span<const int> hint, double gaussian_weight, double disagreement,
                  double switch_penalty, std::span<const ClassScores> known,
                  std::span<std::array<std::uint8_t, kVisemeCount>> back, std::span<int> classes) {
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
    ClassScores scores{};
    if (!silent && known.empty()) visemeFrameScores(model, features, k, scores);
    if (!silent && !known.empty()) scores = known[k];
    for (std::size_t v = 0; v < kVisemeCount; ++v) {
      double emission = kForbidden;
      if (silent) {
        // A hinted class holds through quiet frames (the closure of a stop), silence the rest.
        if (v == 0) emission = hinted > 0 ? -disagreement : 0.0;
        if (hinted > 0 && static_cast<int>(v) == hinted) emission = 0.0;
      } else if (model.frames[v] > 0) {
        emission = gaussian_weight * scores[v];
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

// The frames of audio at kMfccRate: features, energies and the silence line; `scores` (filled by
// scoreFrames) those of the frames louder than it.
struct MeasuredFrames {
  MfccFrames features;
  std::vector<float> energy;
  std::size_t count = 0;
  double silence = 0;
  std::vector<ClassScores> scores;
  std::span<const float> rows() const {
    return std::span<const float>(features.rows).first(count * kMfccWidth);
  }
};

MeasuredFrames measureFrames(const VisemeModel& model, const Audio& audio) {
  MeasuredFrames out;
  if (audio.pcm.empty()) return out;
  out.features = computeMfcc(audio.pcm, audio.sample_rate, model.step);
  out.energy = frameLogEnergy(audio.pcm, audio.sample_rate, model.step);
  out.count = std::min(out.features.count(), out.energy.size());
  const float loudest = *std::max_element(out.energy.begin(), out.energy.end());
  out.silence = std::max(loudest - kSilenceRange, kSilenceFloor);
  return out;
}

void scoreFrames(const VisemeModel& model, MeasuredFrames& frames) {
  frames.scores.assign(frames.count, ClassScores{});
  for (std::size_t k = 0; k < frames.count; ++k)
    if (frames.energy[k] >= frames.silence) visemeFrameScores(model, frames.rows(), k, frames.scores[k]);
}

// visemeModelFit over frames already scored.
double fitOf(const MeasuredFrames& frames) {
  double sum = 0;
  std::size_t speech = 0;
  for (std::size_t k = 0; k < frames.count; ++k) {
    if (frames.energy[k] < frames.silence) continue;
    sum += *std::max_element(frames.scores[k].begin(), frames.scores[k].end());
    ++speech;
  }
  return speech > 0 ? sum / static_cast<double>(speech) : -std::numeric_limits<double>::infinity();
}

// The classes of measured frames by decodeHinted (their scores computed on the way unless `frames`
// has them).
std::vector<int> hintedClasses(const VisemeModel& model, const MeasuredFrames& frames,
                               std::span<const int> hint, double gaussian_weight, double disagreement,
                               double switch_penalty) {
  std::size_t count = frames.count;
  if (!hint.empty()) count = std::min(count, hint.size());
  std::vector<std::array<std::uint8_t, kVisemeCount>> back(count);
  std::vector<int> classes(count);
  decodeHinted(model, frames.rows().first(count * kMfccWidth),
               std::span<const float>(frames.energy).first(count), frames.silence,
               hint.empty() ? hint : hint.first(count), gaussian_weight, disagreement, switch_penalty,
               frames.scores.empty() ? std::span<const ClassScores>() : std::span(frames.scores).first(count),
               back, classes);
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
  decodeHinted(model, features, energy, silence_db, {}, 1.0, 0.0, model.switch_penalty, {}, back, classes);
}

std::vector<int> recognizeVisemeFrames(const VisemeModel& model, const Audio& audio) {
  return hintedClasses(model,
                       measureFrames(model, resampleAudio(audio, kMfccRate, ResampleQuality::kFastest)), {},
                       1.0, 0.0, model.switch_penalty);
}

Utterance recognizeVisemes(const VisemeModel& model, const Audio& audio) {
  return utteranceOfClasses(audio, recognizeVisemeFrames(model, audio), model.step);
}

Utterance recognizeEnglishPhonemes(const Audio& audio) {
  return utteranceOfSphinxPhones(audio, sphinxRecognizePhones(audio));
}

double visemeModelFit(const VisemeModel& model, const Audio& audio) {
  MeasuredFrames frames = measureFrames(model, audio);
  scoreFrames(model, frames);
  return fitOf(frames);
}

Utterance recognizeSpeech(const VisemeModel& model, const PhonemeTable& english, const Audio& audio,
                          std::string_view language) {
  if (language != "en" || audio.pcm.empty()) return recognizeVisemes(model, audio);
  // One resampling for the phones, the features and the energy alike; the frames scored once for
  // the fit and the path.
  const Audio input = resampleAudio(audio, kMfccRate, ResampleQuality::kFastest);
  const std::vector<SphinxPhone> phones = sphinxRecognizePhones(input);
  MeasuredFrames frames = measureFrames(model, input);
  scoreFrames(model, frames);
  if (fitOf(frames) < kEnglishModelFit) return utteranceOfSphinxPhones(audio, phones);
  const std::vector<int> hint =
      timedVisemeFrames(utteranceOfSphinxPhones(input, phones), english, model.step);
  return utteranceOfClasses(
      audio, hintedClasses(model, frames, hint, 1.0, kEnglishDisagreement, kEnglishSwitchPenalty),
      model.step);
}

}  // namespace mien::speech
