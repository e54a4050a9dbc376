// The default emotion model in code: OCC with ALMA's 24 types and PAD (Gebhard 2005), OCEAN
// personality, PAD mood (Mehrabian 1996) and Ekman's six expressions as FAP profiles. Every default
// of `mien --dump-default-config emotion-model` comes from here.
#include "emotion/model.h"

namespace mien::emotion {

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

}  // namespace mien::emotion
