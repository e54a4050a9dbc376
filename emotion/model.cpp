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

// ---- defaults ---------------------------------------------------------------------------------

std::vector<TraitConfig> oceanPersonality() {
  return {
      {"openness", -1, 1, "Open to new experience (O)."},
      {"conscientiousness", -1, 1, "Organised, dependable (C)."},
      {"extraversion", -1, 1, "Outgoing, energetic (E)."},
      {"agreeableness", -1, 1, "Friendly, compassionate (A)."},
      {"neuroticism", -1, 1, "Prone to negative emotion (N); -N is emotional stability."},
  };
}

std::vector<MoodAxisConfig> padMood() {
  // Mehrabian 1996 as used by ALMA (Gebhard 2005), ocean_to_pad.csv. Mehrabian's factor was
  // emotional stability S = -N, so N enters with the opposite sign of ALMA's literal table:
  // a neurotic agent's default mood is less pleasant and more aroused.
  return {
      {"pleasure",
       -1,
       1,
       0.0,
       {{"extraversion", 0.21}, {"agreeableness", 0.59}, {"neuroticism", -0.19}},
       120.0,
       {}},
      {"arousal",
       -1,
       1,
       0.0,
       {{"openness", 0.15}, {"agreeableness", 0.30}, {"neuroticism", 0.57}},
       120.0,
       {}},
      {"dominance",
       -1,
       1,
       0.0,
       {{"openness", 0.25}, {"conscientiousness", 0.17}, {"extraversion", 0.60}, {"agreeableness", -0.32}},
       120.0,
       {}},
  };
}

std::vector<ExpressionConfig> ekmanExpressions() {
  // Directions from the FACS prototypes (expressions_fap.csv), and the MPEG-4 texts of FAP 2
  // where FACS says nothing of the lips (joy: "the mouth is open"; surprise: jaw and lips open).
  // Magnitudes (FAPU) were chosen by eye on the default head and on Song (Crystal TTVS), rendered
  // by the real deformer, and cross-checked against the profiles Xface's authors posed for Song
  // (crystal-ttvs/Expression/7_basic_emotion.fap), which reach 350 FAPU at the lip corners.
  // Anger squeezes the brows by 120 ES each (7.5 mm on the default head, whose inner brows are
  // 27 mm apart): at 200 the skin between them had to shrink by 93 % and turned over. Joy lifts
  // the cheeks by 120 ENS: at 200 the lifted skin bunched into a ridge below the eyes.
  return {
      {"joy",
       1,
       {{"4", -80},
        {"5", -40},
        {"6", 120},
        {"7", 120},
        {"8", -100},
        {"9", -100},
        {"12", 330},
        {"13", 330},
        {"21", 150},
        {"22", 150},
        {"41", 120},
        {"42", 120},
        {"51", -80},
        {"52", -40},
        {"53", 120},
        {"54", 120},
        {"55", -100},
        {"56", -100},
        {"59", 330},
        {"60", 330}},
       0,
       {},
       {}},
      {"sadness",
       2,
       {{"5", 60},
        {"12", -200},
        {"13", -200},
        {"19", 120},
        {"20", 120},
        {"31", 200},
        {"32", 200},
        {"33", -80},
        {"34", -80},
        {"35", -60},
        {"36", -60},
        {"37", 80},
        {"38", 80},
        {"52", 60},
        {"59", -200},
        {"60", -200}},
       0,
       {},
       {}},
      {"anger",
       3,
       {{"6", -80},
        {"7", -80},
        {"12", -80},
        {"13", -80},
        {"19", -150},
        {"20", -150},
        {"21", 150},
        {"22", 150},
        {"31", -200},
        {"32", -200},
        {"33", -150},
        {"34", -150},
        {"35", -60},
        {"36", -60},
        {"37", 120},
        {"38", 120},
        {"53", -80},
        {"54", -80},
        {"59", -80},
        {"60", -80}},
       0,
       {},
       {}},
      {"fear",
       4,
       {{"3", 200},
        {"6", 100},
        {"7", 100},
        {"19", -200},
        {"20", -200},
        {"31", 200},
        {"32", 200},
        {"33", 80},
        {"34", 80},
        {"35", 150},
        {"36", 150},
        {"37", 100},
        {"38", 100},
        {"53", 100},
        {"54", 100}},
       0,
       {},
       {}},
      {"disgust",
       5,
       {{"4", -80},
        {"5", -150},
        {"8", -120},
        {"9", -120},
        {"10", -150},
        {"11", -150},
        {"12", -100},
        {"13", -100},
        {"21", 120},
        {"22", 120},
        {"33", -80},
        {"34", -80},
        {"51", -80},
        {"52", -150},
        {"55", -120},
        {"56", -120},
        {"59", -100},
        {"60", -100},
        {"61", 100},
        {"62", 100},
        {"63", 150}},
       0,
       {},
       {}},
      {"surprise",
       6,
       {{"3", 300},
        {"4", -80},
        {"5", -150},
        {"19", -250},
        {"20", -250},
        {"31", 250},
        {"32", 250},
        {"33", 250},
        {"34", 250},
        {"35", 250},
        {"36", 250},
        {"51", -80},
        {"52", -150}},
       0,
       {},
       {}},
  };
}

namespace {

struct OccRow {
  const char* name;
  const char* valence;
  double p, a, d;  // ALMA PAD (occ_pad.csv)
  double half_life;
};

// ALMA's 24 types with their PAD (Gebhard 2005, Table 2). Half-lives are ours [U]: prospect and
// attraction emotions last longer than momentary well-being reactions.
constexpr OccRow kOcc[] = {
    {"joy", "positive", 0.4, 0.2, 0.1, 5},           {"distress", "negative", -0.4, -0.2, -0.5, 5},
    {"hope", "positive", 0.2, 0.2, -0.1, 10},        {"fear", "negative", -0.64, 0.6, -0.43, 10},
    {"satisfaction", "positive", 0.3, -0.2, 0.4, 6}, {"fears_confirmed", "negative", -0.5, -0.3, -0.7, 6},
    {"relief", "positive", 0.2, -0.3, 0.4, 6},       {"disappointment", "negative", -0.3, 0.1, -0.4, 6},
    {"happy_for", "positive", 0.4, 0.2, 0.2, 5},     {"pity", "negative", -0.4, -0.2, -0.5, 5},
    {"gloating", "positive", 0.3, -0.3, -0.1, 5},    {"resentment", "negative", -0.2, -0.3, -0.2, 5},
    {"pride", "positive", 0.4, 0.3, 0.3, 8},         {"shame", "negative", -0.3, 0.1, -0.6, 8},
    {"admiration", "positive", 0.5, 0.3, -0.2, 8},   {"reproach", "negative", -0.3, -0.1, 0.4, 8},
    {"gratification", "positive", 0.6, 0.5, 0.4, 8}, {"remorse", "negative", -0.3, 0.1, -0.6, 8},
    {"gratitude", "positive", 0.4, 0.2, -0.3, 8},    {"anger", "negative", -0.51, 0.59, 0.25, 8},
    {"love", "positive", 0.3, 0.1, 0.2, 15},         {"hate", "negative", -0.6, 0.6, 0.3, 15},
    {"liking", "positive", 0.4, 0.16, -0.24, 10},    {"disliking", "negative", -0.4, 0.2, 0.1, 10},
};

RuleConfig rule(std::string emotion, std::vector<std::string> prospect, std::string agent,
                std::vector<std::string> positive, std::vector<std::string> negative,
                std::vector<std::string> factors, double threshold = 0.0) {
  return {std::move(emotion),
          std::move(prospect),
          std::move(agent),
          std::move(positive),
          std::move(negative),
          std::move(factors),
          1.0,
          threshold};
}

std::vector<RuleConfig> occRules() {
  const std::vector<std::string> any{"any"}, well_being{"none", "confirmed"}, pending{"pending"},
      confirmed{"confirmed"}, disconfirmed{"disconfirmed"};
  const std::string d = "desirability", o = "desirability_for_other", l = "likelihood", w = "importance",
                    pr = "praiseworthiness", ap = "appealingness", li = "liking";
  return {
      // Well-being: pleased or displeased about an event (also when a prospect comes true).
      rule("joy", well_being, "any", {d}, {}, {d, w}),
      rule("distress", well_being, "any", {}, {d}, {d, w}),
      // Prospect-based: the prospect of an event, then its confirmation or disconfirmation. On
      // resolution `likelihood` is the prospect's last likelihood (how strongly it was expected).
      rule("hope", pending, "any", {d}, {}, {d, l, w}),
      rule("fear", pending, "any", {}, {d}, {d, l, w}),
      rule("satisfaction", confirmed, "any", {d}, {}, {d, l, w}),
      rule("fears_confirmed", confirmed, "any", {}, {d}, {d, l, w}),
      rule("relief", disconfirmed, "any", {}, {d}, {d, l, w}),
      rule("disappointment", disconfirmed, "any", {d}, {}, {d, l, w}),
      // Fortunes of others.
      rule("happy_for", any, "any", {o, li}, {}, {o, li, w}),
      rule("pity", any, "any", {li}, {o}, {o, li, w}),
      rule("gloating", any, "any", {}, {o, li}, {o, li, w}),
      rule("resentment", any, "any", {o}, {li}, {o, li, w}),
      // Attribution: actions of agents.
      rule("pride", any, "self", {pr}, {}, {pr}),
      rule("shame", any, "self", {}, {pr}, {pr}),
      rule("admiration", any, "other", {pr}, {}, {pr}),
      rule("reproach", any, "other", {}, {pr}, {pr}),
      // Compounds: attribution and well-being.
      rule("gratification", any, "self", {pr, d}, {}, {pr, d, w}),
      rule("remorse", any, "self", {}, {pr, d}, {pr, d, w}),
      rule("gratitude", any, "other", {pr, d}, {}, {pr, d, w}),
      rule("anger", any, "other", {}, {pr, d}, {pr, d, w}),
      // Attraction: aspects of objects. Love and hate are the strong forms of liking and disliking.
      rule("love", any, "any", {ap}, {}, {ap}, 0.4),
      rule("hate", any, "any", {}, {ap}, {ap}, 0.4),
      rule("liking", any, "any", {ap}, {}, {ap}),
      rule("disliking", any, "any", {}, {ap}, {ap}),
  };
}

}  // namespace

ModelConfig::ModelConfig() {
  description =
      "OCC (Ortony, Clore and Collins 1988) with ALMA's 24 types and PAD (Gebhard 2005), OCEAN personality";
  personality = oceanPersonality();
  mood = padMood();
  for (const OccRow& row : kOcc) {
    EmotionConfig emotion;
    emotion.name = row.name;
    emotion.valence = row.valence;
    emotion.half_life = row.half_life;
    emotion.mood = {{"pleasure", row.p}, {"arousal", row.a}, {"dominance", row.d}};
    const bool positive = emotion.valence == "positive";
    // Ours [U]: extraverts feel positive emotions more, neurotic agents negative ones, and
    // both keep them longer; a good mood favours positive emotions (mood congruence).
    if (positive) {
      emotion.traits = {{"extraversion", 0.3}, {"neuroticism", -0.2}};
      emotion.half_life_traits = {{"extraversion", 0.2}};
      emotion.mood_congruence = {{"pleasure", 0.3}};
    } else {
      emotion.traits = {{"extraversion", -0.1}, {"neuroticism", 0.3}};
      emotion.half_life_traits = {{"neuroticism", 0.3}};
      emotion.mood_congruence = {{"pleasure", -0.3}};
    }
    const std::string type = row.name;
    if (type == "happy_for" || type == "pity" || type == "gratitude")
      emotion.traits.emplace_back("agreeableness", 0.2);
    if (type == "gloating" || type == "resentment") emotion.traits.emplace_back("agreeableness", -0.2);
    if (type == "joy") emotion.baseline_traits = {{"extraversion", 0.05}};
    if (type == "fear" || type == "distress") emotion.baseline_traits = {{"neuroticism", 0.05}};
    emotions.push_back(std::move(emotion));
  }
  update.mood_gain_traits = {{"neuroticism", 0.3}};
  appraisal = occRules();
  expressions = ekmanExpressions();
  auto weights = [&](std::string_view expression, config::OrderedMap<double> from_emotions,
                     config::OrderedMap<double> from_mood) {
    for (ExpressionConfig& item : expressions) {
      if (item.name == expression) {
        item.from_emotions = std::move(from_emotions);
        item.from_mood = std::move(from_mood);
      }
    }
  };
  // Bartneck 2002: the positive OCC types share the smile; the negative ones map to anger,
  // sadness, disgust and fear. Surprise marks outcomes that broke an expectation.
  weights("joy",
          {{"joy", 1.0},
           {"hope", 0.4},
           {"satisfaction", 0.8},
           {"relief", 0.6},
           {"happy_for", 0.8},
           {"gloating", 0.6},
           {"pride", 0.7},
           {"admiration", 0.6},
           {"gratification", 0.9},
           {"gratitude", 0.8},
           {"love", 0.8},
           {"liking", 0.5}},
          {{"pleasure", 0.3}});
  weights("sadness",
          {{"distress", 1.0},
           {"disappointment", 0.9},
           {"fears_confirmed", 0.6},
           {"pity", 0.8},
           {"shame", 0.7},
           {"remorse", 0.9},
           {"resentment", 0.3}},
          {{"pleasure", -0.3}});
  weights("anger", {{"anger", 1.0}, {"reproach", 0.7}, {"hate", 0.8}, {"resentment", 0.6}}, {});
  weights("fear", {{"fear", 1.0}, {"fears_confirmed", 0.6}}, {});
  weights("disgust", {{"disliking", 0.8}, {"hate", 0.3}, {"reproach", 0.3}}, {});
  weights("surprise", {{"relief", 0.3}, {"disappointment", 0.3}}, {});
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
      "emotion::findModel", "model " + quote(name_or_path),
      "a shipped model (" + joinNames(shippedModels(), &ModelEntry::name) + ") or a YAML file", "neither"));
}

}  // namespace mien::emotion
