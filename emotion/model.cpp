#include "emotion/model.h"

#include <algorithm>
#include <charconv>

#include "config/error.h"
#include "config/paths.h"
#include "emotion/names.h"

namespace mien::emotion {
namespace {

constexpr std::string_view kValences[] = {"positive", "negative", "neutral"};
constexpr std::string_view kSaturations[] = {"clip", "soft"};
constexpr std::string_view kAgents[] = {"any", "none", "self", "other"};

template <class Item>
std::vector<std::string> namesOf(const std::vector<Item>& items) {
  std::vector<std::string> names;
  for (const Item& item : items) names.push_back(item.name);
  return names;
}

void checkUniqueNames(config::Schema& s, const std::vector<std::string>& names, std::string_view what) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      s.check(names[i] != names[j], std::string(what) + "[" + std::to_string(i) + "].name", "unique names",
              "a second " + quote(names[i]));
    }
  }
}

// Default entries that name traits, axes or emotions the file replaced are dropped, so that the
// defaults follow the declared dimensions; what the file itself writes is checked strictly.
void prune(config::OrderedMap<double>& map, const std::vector<std::string>& names) {
  std::erase_if(map, [&](const auto& entry) {
    return std::find(names.begin(), names.end(), entry.first) == names.end();
  });
}

}  // namespace

void TraitConfig::describe(config::Schema& s) {
  s.field("name", name, "Trait name, used as a key in personality files.", {.required = true});
  s.field("low", low, "Lowest trait value (unitless).");
  s.field("high", high, "Highest trait value (unitless).");
  s.field("doc", doc, "What the trait means.");
  s.check(low < high, "range", "low < high", std::to_string(low) + " >= " + std::to_string(high));
}

void MoodAxisConfig::describe(config::Schema& s) {
  s.field("name", name, "Mood axis name.", {.required = true});
  s.field("low", low, "Lowest mood value.");
  s.field("high", high, "Highest mood value.");
  s.field("bias", bias, "Default mood when every trait is 0 (m̄ = bias + D·p).");
  s.field("from_personality", from_personality, "Default mood coefficients D, trait -> coefficient.");
  s.field("half_life", half_life, "Seconds for the mood's distance to its default to halve.", {.min = 1e-3});
  s.field("half_life_traits", half_life_traits,
          "Half-life = half_life * exp(Σ coefficient * trait), trait -> coefficient.");
  s.check(low < high, "range", "low < high", std::to_string(low) + " >= " + std::to_string(high));
  names::checkKeys(s, from_personality, "from_personality", names::Kind::kTrait);
  names::checkKeys(s, half_life_traits, "half_life_traits", names::Kind::kTrait);
}

void EmotionConfig::describe(config::Schema& s) {
  s.field("name", name, "Emotion name, used in rules, impulses and CSV columns.", {.required = true});
  s.field("low", low, "Lowest intensity.");
  s.field("high", high, "Highest intensity (saturation).");
  s.field("valence", valence, "Valence, for opposite-valence inhibition.", {.choices = kValences});
  s.field("baseline", baseline,
          "Baseline bias: intensity it decays to when every trait is 0 (ē = baseline + B·p).");
  s.field("baseline_traits", baseline_traits, "Baseline coefficients B, trait -> coefficient.");
  s.field("half_life", half_life, "Seconds for the distance to the baseline to halve.", {.min = 1e-3});
  s.field("half_life_traits", half_life_traits,
          "Half-life = half_life * exp(Σ coefficient * trait), trait -> coefficient.");
  s.field("traits", traits, "Personality sensitivity P: gain = 1 + P·p + Q·m, trait -> coefficient.");
  s.field("mood_congruence", mood_congruence, "Mood congruence Q, mood axis -> coefficient.");
  s.field("mood", mood,
          "Direction this emotion pushes the mood (M column; ALMA PAD for OCC), axis -> value.");
  s.check(low < high, "range", "low < high", std::to_string(low) + " >= " + std::to_string(high));
  names::checkKeys(s, baseline_traits, "baseline_traits", names::Kind::kTrait);
  names::checkKeys(s, half_life_traits, "half_life_traits", names::Kind::kTrait);
  names::checkKeys(s, traits, "traits", names::Kind::kTrait);
  names::checkKeys(s, mood_congruence, "mood_congruence", names::Kind::kMood);
  names::checkKeys(s, mood, "mood", names::Kind::kMood);
}

void UpdateConfig::describe(config::Schema& s) {
  s.field("mood_gain", mood_gain, "K0: how far one unit of influence moves the mood.", {.min = 0.0});
  s.field("mood_gain_traits", mood_gain_traits, "Km = K0 * max(0, 1 + k·p), trait -> coefficient k.");
  s.field("inhibition", inhibition,
          "κ: an influence on one valence lowers the emotions of the opposite valence by κ times its size.",
          {.min = 0.0});
  s.field("saturation", saturation,
          "clip: e + Δ clamped to the range; soft: the remaining headroom shrinks by exp(-Δ/range).",
          {.choices = kSaturations});
  s.field("max_prospects", max_prospects, "Pending prospects (hoped-for or feared goals) tracked at once.",
          {.min = 1, .max = 4096});
  names::checkKeys(s, mood_gain_traits, "mood_gain_traits", names::Kind::kTrait);
}

void RuleConfig::describe(config::Schema& s) {
  static const std::vector<std::string_view> variable_choices(kVariableNames.begin(), kVariableNames.end());
  static const std::vector<std::string_view> prospect_choices = {"any", "none", "pending", "confirmed",
                                                                 "disconfirmed"};
  s.field("emotion", emotion, "Emotion this rule feeds.",
          {.choices = names::choices(names::Kind::kEmotion), .required = true});
  s.field("prospect", prospect, "Prospect states the event must be in.", {.choices = prospect_choices});
  s.field("agent", agent, "Who acted: self, other, none (no agent) or any.", {.choices = kAgents});
  s.field("positive", positive, "Variables that must be present and > 0.", {.choices = variable_choices});
  s.field("negative", negative, "Variables that must be present and < 0.", {.choices = variable_choices});
  s.field("factors", factors, "Intensity = gain * Π |factor| - threshold (factors must be present).",
          {.choices = variable_choices});
  s.field("gain", gain, "Scale of the intensity; negative lowers the emotion (bipolar models).");
  s.field("threshold", threshold, "Potential below which the emotion is not felt (OCC thresholds).",
          {.min = 0.0});
}

void ExpressionConfig::describe(config::Schema& s) {
  s.field("name", name, "Expression name (CSV column weight_NAME).", {.required = true});
  s.field("mpeg4_code", mpeg4_code, "MPEG-4 FAP2 expression_select (1 joy ... 6 surprise; 0 for custom).",
          {.min = 0, .max = 6});
  s.field("faps", faps, "Displacement at weight 1: FAP number (3 to 68) -> value in FAPU.");
  s.field("bias", bias, "Weight when every emotion and mood is 0.");
  s.field("from_emotions", from_emotions, "Weight coefficients E: emotion -> coefficient.");
  s.field("from_mood", from_mood, "Weight coefficients F: mood axis -> coefficient.");
  if (s.loading()) {
    for (const auto& [key, value] : faps) {
      int fap = 0;
      const auto result = std::from_chars(key.data(), key.data() + key.size(), fap);
      const bool ok =
          result.ec == std::errc() && result.ptr == key.data() + key.size() && fap >= 3 && fap <= kFapCount;
      s.check(ok, "faps." + key, "a low-level FAP number from 3 to 68", quote(key));
    }
  }
  names::checkKeys(s, from_emotions, "from_emotions", names::Kind::kEmotion);
  names::checkKeys(s, from_mood, "from_mood", names::Kind::kMood);
}

void ModelConfig::describe(config::Schema& s) {
  names::Scope scope(*this, s.loading());
  s.field("name", name, "Model name, as listed by `mien emotion models`.");
  s.field("description", description, "One line on what the model is and where it comes from.");
  s.field("personality", personality, "Personality traits p (constant per agent).");
  if (s.loading()) {
    checkUniqueNames(s, namesOf(personality), "personality");
    const auto traits = namesOf(personality);
    for (MoodAxisConfig& axis : mood) {
      prune(axis.from_personality, traits);
      prune(axis.half_life_traits, traits);
    }
  }
  s.field("mood", mood, "Mood axes m (PAD by default; one good/bad axis or any set works).");
  if (s.loading()) {
    checkUniqueNames(s, namesOf(mood), "mood");
    const auto traits = namesOf(personality);
    const auto axes = namesOf(mood);
    for (EmotionConfig& emotion : emotions) {
      for (auto* map : {&emotion.baseline_traits, &emotion.half_life_traits, &emotion.traits})
        prune(*map, traits);
      prune(emotion.mood_congruence, axes);
      prune(emotion.mood, axes);
    }
    prune(update.mood_gain_traits, traits);
  }
  s.field("emotions", emotions, "Emotion dimensions e, each in its range.");
  s.check(!emotions.empty(), "emotions", "at least one emotion", "none");
  if (s.loading()) {
    checkUniqueNames(s, namesOf(emotions), "emotions");
    const auto known = namesOf(emotions);
    std::erase_if(appraisal, [&](const RuleConfig& rule) {
      return std::find(known.begin(), known.end(), rule.emotion) == known.end();
    });
    const auto axes = namesOf(mood);
    for (ExpressionConfig& expression : expressions) {
      prune(expression.from_emotions, known);
      prune(expression.from_mood, axes);
    }
  }
  s.field("update", update, "How influences move emotions and mood (equations in emotion/engine.h).");
  s.field("appraisal", appraisal, "OCC appraisal rules: event variables -> emotion influence.");
  s.field("expressions", expressions,
          "Expression profiles and the map from emotion and mood to their weights.");
  s.field("expression_max_total", expression_max_total,
          "Weights are scaled down so that they sum to at most this.", {.min = 0.0});
  if (s.loading()) checkUniqueNames(s, namesOf(expressions), "expressions");
}

// ---- compile ---------------------------------------------------------------------------------

int Model::emotionIndex(std::string_view key) const {
  return names::indexOf(emotion_names, key);
}
int Model::moodIndex(std::string_view key) const {
  return names::indexOf(mood_names, key);
}
int Model::traitIndex(std::string_view key) const {
  return names::indexOf(trait_names, key);
}

namespace {

void fillRow(const config::OrderedMap<double>& map, const std::vector<std::string>& columns, double* row) {
  for (const auto& [key, value] : map) {
    const int column = names::indexOf(columns, key);
    if (column >= 0) row[column] = value;
  }
}

std::uint8_t variableMask(const std::vector<std::string>& variables) {
  std::uint8_t mask = 0;
  for (const std::string& variable : variables) {
    for (int v = 0; v < kVariableCount; ++v) {
      if (kVariableNames[static_cast<std::size_t>(v)] == variable)
        mask = static_cast<std::uint8_t>(mask | (1u << v));
    }
  }
  return mask;
}

}  // namespace

Model compileModel(const ModelConfig& config) {
  Model model;
  model.name = config.name;
  model.description = config.description;
  model.trait_names = namesOf(config.personality);
  model.mood_names = namesOf(config.mood);
  model.emotion_names = namesOf(config.emotions);
  model.expression_names = namesOf(config.expressions);
  const std::size_t n = model.traitCount(), k = model.moodCount(), m = model.emotionCount(),
                    x = model.expressionCount();
  for (const TraitConfig& trait : config.personality) {
    model.trait_low.push_back(trait.low);
    model.trait_high.push_back(trait.high);
  }
  model.mood_from_personality.assign(k * n, 0.0);
  model.mood_half_life_traits.assign(k * n, 0.0);
  for (std::size_t j = 0; j < k; ++j) {
    const MoodAxisConfig& axis = config.mood[j];
    model.mood_low.push_back(axis.low);
    model.mood_high.push_back(axis.high);
    model.mood_bias.push_back(axis.bias);
    model.mood_half_life.push_back(axis.half_life);
    fillRow(axis.from_personality, model.trait_names, &model.mood_from_personality[j * n]);
    fillRow(axis.half_life_traits, model.trait_names, &model.mood_half_life_traits[j * n]);
  }
  model.emotion_baseline_traits.assign(m * n, 0.0);
  model.emotion_half_life_traits.assign(m * n, 0.0);
  model.emotion_traits.assign(m * n, 0.0);
  model.emotion_mood_congruence.assign(m * k, 0.0);
  model.mood_push.assign(k * m, 0.0);
  std::vector<double> push_column(k);
  for (std::size_t i = 0; i < m; ++i) {
    const EmotionConfig& emotion = config.emotions[i];
    model.emotion_low.push_back(emotion.low);
    model.emotion_high.push_back(emotion.high);
    model.emotion_valence.push_back(emotion.valence == "positive"   ? 1
                                    : emotion.valence == "negative" ? -1
                                                                    : 0);
    model.emotion_baseline.push_back(emotion.baseline);
    model.emotion_half_life.push_back(emotion.half_life);
    fillRow(emotion.baseline_traits, model.trait_names, &model.emotion_baseline_traits[i * n]);
    fillRow(emotion.half_life_traits, model.trait_names, &model.emotion_half_life_traits[i * n]);
    fillRow(emotion.traits, model.trait_names, &model.emotion_traits[i * n]);
    fillRow(emotion.mood_congruence, model.mood_names, &model.emotion_mood_congruence[i * k]);
    std::fill(push_column.begin(), push_column.end(), 0.0);
    fillRow(emotion.mood, model.mood_names, push_column.data());
    for (std::size_t j = 0; j < k; ++j) model.mood_push[j * m + i] = push_column[j];
  }
  model.mood_gain = config.update.mood_gain;
  model.mood_gain_traits.assign(n, 0.0);
  fillRow(config.update.mood_gain_traits, model.trait_names, model.mood_gain_traits.data());
  model.inhibition = config.update.inhibition;
  model.soft_saturation = config.update.saturation == "soft";
  model.max_prospects = config.update.max_prospects;
  for (const RuleConfig& rule : config.appraisal) {
    const int emotion = model.emotionIndex(rule.emotion);
    if (emotion < 0) continue;  // load() rejects these; defaults were pruned
    CompiledRule compiled;
    compiled.emotion = static_cast<std::uint32_t>(emotion);
    for (const std::string& state : rule.prospect) {
      for (std::size_t p = 0; p < kProspectNames.size(); ++p) {
        if (state == "any" || state == kProspectNames[p]) {
          compiled.prospect_mask = static_cast<std::uint8_t>(compiled.prospect_mask | (1u << p));
        }
      }
    }
    for (std::size_t a = 0; a < kAgentNames.size(); ++a) {
      if (rule.agent == "any" || rule.agent == kAgentNames[a]) {
        compiled.agent_mask = static_cast<std::uint8_t>(compiled.agent_mask | (1u << a));
      }
    }
    compiled.positive = variableMask(rule.positive);
    compiled.negative = variableMask(rule.negative);
    compiled.factors = variableMask(rule.factors);
    compiled.required = static_cast<std::uint8_t>(compiled.positive | compiled.negative | compiled.factors);
    compiled.gain = static_cast<float>(rule.gain);
    compiled.threshold = static_cast<float>(rule.threshold);
    model.rules.push_back(compiled);
  }
  model.expression_from_emotions.assign(x * m, 0.0);
  model.expression_from_mood.assign(x * k, 0.0);
  for (std::size_t e = 0; e < x; ++e) {
    const ExpressionConfig& expression = config.expressions[e];
    model.expression_bias.push_back(expression.bias);
    model.expression_codes.push_back(expression.mpeg4_code);
    fillRow(expression.from_emotions, model.emotion_names, &model.expression_from_emotions[e * m]);
    fillRow(expression.from_mood, model.mood_names, &model.expression_from_mood[e * k]);
    FapVector faps{};
    for (const auto& [key, value] : expression.faps) {
      const int fap = std::stoi(key);
      if (fap >= 1 && fap <= kFapCount) faps[static_cast<std::size_t>(fap - 1)] = static_cast<float>(value);
    }
    model.expression_faps.push_back(faps);
  }
  model.expression_max_total = config.expression_max_total;
  return model;
}

Model loadModel(const std::filesystem::path& file) {
  return compileModel(config::load<ModelConfig>(file));
}

std::vector<ModelEntry> shippedModels() {
  std::vector<ModelEntry> entries;
  const std::filesystem::path dir = config::shippedConfigDir() / "emotion";
  std::error_code error;
  for (const auto& item : std::filesystem::directory_iterator(dir, error)) {
    if (item.path().extension() != ".yaml") continue;
    const ModelConfig config = config::load<ModelConfig>(item.path());
    entries.push_back({item.path().stem().string(), item.path(), config.description, config.emotions.size(),
                       config.mood.size(), config.personality.size()});
  }
  std::sort(entries.begin(), entries.end(),
            [](const ModelEntry& a, const ModelEntry& b) { return a.name < b.name; });
  return entries;
}

Model findModel(const std::string& name_or_path) {
  const std::filesystem::path shipped = config::shippedConfigDir() / "emotion" / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && std::filesystem::exists(shipped))
    return loadModel(shipped);
  if (std::filesystem::exists(name_or_path)) return loadModel(name_or_path);
  throw InputError(errorText(
      "emotion::findModel", "model \"" + name_or_path + "\"",  // the whole path, never cut
      "a shipped model (" + joinNames(shippedModels(), &ModelEntry::name) + ") or a YAML file", "neither"));
}

}  // namespace mien::emotion
