#include "speech/speak.h"

#include <algorithm>
#include <charconv>
#include <sstream>

#include "config/error.h"
#include "speech/espeak_engine.h"

namespace mien::speech {

const PhonemeTable& SpeechAssets::table(std::string_view language) const {
  for (const auto& t : tables) {
    if (t.language == language) return t;
  }
  throw InputError(errorText("speech::SpeechAssets::table", "language",
                             "one with a phoneme table: " + joinNames(tables, &PhonemeTable::language),
                             quote(language)));
}

SpeechAssets loadSpeechAssets(const std::filesystem::path& dir) {
  std::vector<PhonemeTable> tables;
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("phonemes-", 0) == 0 && entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) tables.push_back(loadPhonemeTable(file));
  if (tables.empty()) {
    throw InputError(errorText("speech::loadSpeechAssets", "phoneme tables",
                               "phonemes-LANG.yaml files in " + dir.string(), "none"));
  }
  return SpeechAssets{
      std::move(tables), loadArticulationConfig(dir / "articulation.yaml"),
      LipSync(loadVisemeConfig(dir / "visemes.yaml"), MouthPca::load(dir / "mouth_pca.json"))};
}

SpeechAssets loadShippedSpeechAssets() {
  return loadSpeechAssets(shippedSpeechDir());
}

ExpressionInput expressionFromFaps(const face::FapValues& faps) {
  ExpressionInput input;
  input.faps = faps;
  return input;
}

ExpressionInput speakingExpression(const face::FapValues& faps, const ArticulationConfig& styles,
                                   std::span<const ExpressionWeight> weights) {
  ExpressionInput input;
  input.faps = faps;
  for (const ExpressionWeight& weight : weights) {
    for (const auto& [name, style] : styles.expressions) {
      if (name != weight.name) continue;
      input.jaw_scale += style.jaw_scale * weight.weight;
      input.lip_tension += style.lip_tension * weight.weight;
    }
  }
  input.lip_tension = std::min(1.0, input.lip_tension);
  return input;
}

Speech animateUtterance(Utterance utterance, const SpeechAssets& assets, const ExpressionInput& expression,
                        double fps) {
  if (!(fps >= 1 && fps <= 1000)) {
    throw InputError(
        errorText("speech::animateUtterance", "fps", "frames per second in [1, 1000]", std::to_string(fps)));
  }
  Speech out;
  out.plan = assets.lipsync.plan(utterance, assets.table(utterance.language));
  out.faps = assets.lipsync.animate(out.plan, expression, fps,
                                    static_cast<std::int64_t>(utterance.pcm.size()), utterance.sample_rate);
  out.utterance = std::move(utterance);
  return out;
}

Speech speak(TtsEngine& engine, const TtsRequest& request, const SpeechAssets& assets,
             const ExpressionInput& expression, double fps) {
  const std::string language = languageOfVoice(request.voice);
  assets.table(language);  // a language without a table fails before synthesis
  return animateUtterance(engine.synthesize(request), assets, expression, fps);
}

void forEachCorpusUtterance(TtsEngine& engine, std::string_view corpus,
                            const std::vector<PhonemeTable>& tables, std::string_view where,
                            const std::function<void(const Utterance&, const PhonemeTable&)>& use) {
  TtsRequest request;
  std::istringstream lines{std::string(corpus)};
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto value = [&](std::size_t skip) {
      std::string out = line.substr(skip);
      out.erase(0, out.find_first_not_of(' '));
      return out;
    };
    if (line.rfind("voice:", 0) == 0) {
      request.voice = value(6);
      continue;
    }
    const bool rate = line.rfind("rate:", 0) == 0;
    if (rate || line.rfind("pitch:", 0) == 0) {
      const std::string text = value(rate ? 5 : 6);
      int parsed = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
      if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
        throw InputError(errorText(where, "line " + std::to_string(number) + (rate ? " rate" : " pitch"),
                                   "a whole number", quote(text)));
      }
      (rate ? request.rate : request.pitch) = parsed;
      continue;
    }
    request.text = line;
    const Utterance utterance = engine.synthesize(request);
    const PhonemeTable* table = nullptr;
    for (const auto& t : tables) {
      if (t.language == utterance.language) table = &t;
    }
    if (!table)
      throw InputError(errorText(where, "voice", "a language with a phoneme table", quote(request.voice)));
    use(utterance, *table);
  }
}

std::vector<double> corpusTrainingFrames(TtsEngine& engine, std::string_view corpus,
                                         const VisemeConfig& visemes, const std::vector<PhonemeTable>& tables,
                                         double fps) {
  // Co-articulation needs at most kMaxComponents dimensions; the speech FAPs number 31, so the
  // FAP-space trajectory is built in two halves of the FAP list.
  const auto spec = speechFaps();
  const auto dims = static_cast<Eigen::Index>(spec.size());
  std::vector<LipSync> halves;
  for (Eigen::Index begin = 0; begin < dims; begin += kMaxComponents) {
    const Eigen::Index count = std::min<Eigen::Index>(kMaxComponents, dims - begin);
    Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(dims, count);
    for (Eigen::Index k = 0; k < count; ++k) basis(begin + k, k) = 1;
    halves.emplace_back(
        visemes, MouthPca(std::vector<int>(spec.begin(), spec.end()), Eigen::VectorXd::Zero(dims), basis,
                          std::vector<double>(static_cast<std::size_t>(count), 0.0)));
  }
  std::vector<double> rows;
  forEachCorpusUtterance(
      engine, corpus, tables, "speech::corpusTrainingFrames",
      [&](const Utterance& utterance, const PhonemeTable& table) {
        std::vector<SpeechPlan> plans;
        for (const auto& half : halves) plans.push_back(half.plan(utterance, table));
        const auto frames = static_cast<std::size_t>(std::ceil(utterance.duration() * fps));
        std::array<double, kMaxComponents> coordinates{};
        for (std::size_t f = 0; f < frames; ++f) {
          const double t = static_cast<double>(f) / fps;
          face::FapValues values{};
          for (std::size_t h = 0; h < halves.size(); ++h) {
            halves[h].evaluate(plans[h], t, coordinates);
            face::FapValues part{};
            halves[h].model().backProject(coordinates, part);
            const Eigen::Index begin = static_cast<Eigen::Index>(h) * kMaxComponents;
            const Eigen::Index count = halves[h].model().components();
            for (Eigen::Index k = 0; k < count; ++k) {
              const auto fap = static_cast<std::size_t>(spec[static_cast<std::size_t>(begin + k)] - 1);
              values[fap] = part[fap];
            }
          }
          for (int fap : spec) rows.push_back(values[static_cast<std::size_t>(fap - 1)]);
        }
      });
  return rows;
}

}  // namespace mien::speech
