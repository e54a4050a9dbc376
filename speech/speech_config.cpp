#include "speech/speech_config.h"

#include <algorithm>
#include <array>

#include "config/error.h"
#include "config/paths.h"

namespace mien::speech {
namespace {

constexpr std::array<int, 31> kSpeechFaps = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18,
                                             43, 44, 45, 46, 47, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60};
constexpr std::array<std::string_view, 4> kConstraints = {"none", "bilabial", "labiodental", "rounded"};

// Checks that every key of `faps` names a FAP (a speech FAP when `speech_only`).
void checkFapNames(config::Schema& s, const config::OrderedMap<double>& faps, bool speech_only) {
  if (!s.loading()) return;
  for (const auto& [name, value] : faps) {
    const auto number = face::findFap(name);
    const bool ok = number && *number >= 3 && (!speech_only || isSpeechFap(*number));
    s.check(ok, "faps." + name,
            speech_only ? "the name of a speech FAP (3-18, 43-47, 51-60) such as open_jaw"
                        : "a low-level FAP name such as open_jaw",
            quote(name));
  }
}

}  // namespace

std::span<const int> speechFaps() {
  return kSpeechFaps;
}

bool isSpeechFap(int number) {
  return std::binary_search(kSpeechFaps.begin(), kSpeechFaps.end(), number);
}

int fapNumberOfName(std::string_view name, std::string_view where, std::string_view path) {
  const auto number = face::findFap(name);
  if (!number)
    throw InputError(errorText(where, std::string(path), "a FAP name such as open_jaw", quote(name)));
  return *number;
}

void PhonemeRule::describe(config::Schema& s) {
  s.field("viseme", viseme, "MPEG-4 viseme 0-14 (0: no lip target of its own)",
          {.min = 0, .max = 14, .required = true});
  s.field("end_viseme", end_viseme, "Viseme of the second half (diphthongs), -1 for none",
          {.min = -1, .max = 14});
  s.field("amplitude", amplitude, "Scale of the target away from neutral (reduced vowels < 1)",
          {.min = 0, .max = 2});
  s.field("dominance", dominance, "Factor on the viseme's dominance (< 1: takes the neighbours' shape)",
          {.min = 0.001, .max = 100});
}

void PhonemeTable::describe(config::Schema& s) {
  s.field("language", language, "Language code the table serves, as in voice names (en, fr, de, es)",
          {.required = true});
  s.field("phonemes", phonemes, "espeak-ng mnemonic (Kirshenbaum, as in phoneme events) -> its lip rule",
          {.required = true});
  s.field("fallback", fallback, "Rule for mnemonics missing from the table; null makes them an error");
}

const PhonemeRule* PhonemeTable::find(std::string_view mnemonic) const {
  const auto lookup = [this](std::string_view key) -> const PhonemeRule* {
    for (const auto& [name, rule] : phonemes) {
      if (name == key) return &rule;
    }
    return nullptr;
  };
  if (const PhonemeRule* rule = lookup(mnemonic)) return rule;
  // Language variants of a phoneme (t2, d#, r/ ...) share its shape.
  std::string_view base = mnemonic;
  while (base.size() > 1 && (std::isdigit(static_cast<unsigned char>(base.back())) || base.back() == '#' ||
                             base.back() == '/' || base.back() == '-' || base.back() == '^')) {
    base.remove_suffix(1);
    if (const PhonemeRule* rule = lookup(base)) return rule;
  }
  return fallback ? &*fallback : nullptr;
}

void Viseme::describe(config::Schema& s) {
  s.field("name", name, "Viseme name (visemes.csv)", {.required = true});
  s.field("faps", faps, "Target shape: speech FAP name -> value in FAPU; unlisted speech FAPs are 0");
  s.field("dominance", dominance, "Cohen-Massaro magnitude of dominance alpha", {.min = 0.001, .max = 1000});
  s.field("anticipation", anticipation,
          "Cohen-Massaro decay rate before the centre, 1/s (smaller starts earlier)",
          {.min = 0.1, .max = 1000});
  s.field("carryover", carryover, "Cohen-Massaro decay rate after the centre, 1/s",
          {.min = 0.1, .max = 1000});
  s.field("constraint", constraint, "Legibility constraint kept under any expression",
          {.choices = kConstraints});
  checkFapNames(s, faps, true);
}

Constraint Viseme::constraintKind() const {
  if (constraint == "bilabial") return Constraint::kBilabial;
  if (constraint == "labiodental") return Constraint::kLabiodental;
  if (constraint == "rounded") return Constraint::kRounded;
  return Constraint::kNone;
}

void LegibilityConfig::describe(config::Schema& s) {
  s.field("neutral_lip_gap", neutral_lip_gap, "Inner-lip gap FDP 2.2-2.3 of the neutral face, MNS FAPU",
          {.min = 0});
  s.field("jaw_lip_coupling", jaw_lip_coupling,
          "Share of open_jaw that the lower lip follows on the deformer", {.min = 0, .max = 1});
  s.field("closure_jaw_max", closure_jaw_max, "open_jaw allowed during p/b/m, MNS FAPU", {.min = 0});
  s.field("closure_ramp", closure_ramp, "Seconds over which a constraint fades in and out around its phoneme",
          {.min = 0.001, .max = 0.5});
  s.field("labiodental_lower_lip", labiodental_lower_lip,
          "raise_b_midlip at least this during f/v (lower lip up to the upper teeth), MNS FAPU");
  s.field("labiodental_jaw_max", labiodental_jaw_max, "open_jaw at most this during f/v, MNS FAPU",
          {.min = 0});
  s.field("rounding_stretch_max", rounding_stretch_max,
          "stretch_l/r_cornerlip(_o) at most this during rounded vowels (corners drawn in), MW FAPU");
  s.field("rounding_protrusion_min", rounding_protrusion_min,
          "push_t_lip and push_b_lip at least this during rounded vowels, MNS FAPU");
  s.field("expression_mouth_weight", expression_mouth_weight,
          "Share of the expression's mouth FAPs added to speech", {.min = 0, .max = 1});
}

void JawLoudnessConfig::describe(config::Schema& s) {
  s.field("weight", weight, "Share of open_jaw that follows the audio's loudness envelope; 0: visemes alone",
          {.min = 0, .max = 1});
  s.field("open_jaw_loud", open_jaw_loud, "open_jaw at full loudness, MNS FAPU", {.min = 0, .max = 1000});
  s.field("range_db", range_db, "dB below the reference level at which the envelope reaches 0",
          {.min = 1, .max = 120});
  s.field("smoothing", smoothing, "Seconds: sigma of the Gaussian that smooths the envelope",
          {.min = 0, .max = 0.2});
}

void VisemeConfig::describe(config::Schema& s) {
  s.field("visemes", visemes, "The 15 MPEG-4 visemes 0-14 in order (visemes.csv), each a target FAP vector",
          {.required = true});
  s.field("exponent", exponent, "Cohen-Massaro exponent c of the dominance functions",
          {.min = 0.5, .max = 3});
  s.field("min_duration", min_duration, "Seconds; shorter segments are widened around their centre",
          {.min = 0, .max = 0.5});
  s.field("pause_edge", pause_edge,
          "Seconds at each end of a pause over which it gives way to its neighbours; inside it the mouth is "
          "neutral",
          {.min = 0, .max = 1});
  s.field("legibility", legibility, "Constraints that keep speech legible under any expression");
  s.field("jaw_loudness", jaw_loudness, "The jaw partly driven by the audio's loudness envelope");
  s.check(!s.loading() || visemes.size() == kVisemeCount, "visemes", "15 visemes (0-14)",
          std::to_string(visemes.size()));
}

std::array<face::FapValues, kVisemeCount> VisemeConfig::targets() const {
  std::array<face::FapValues, kVisemeCount> out{};
  for (std::size_t v = 0; v < visemes.size() && v < out.size(); ++v) {
    for (const auto& [name, value] : visemes[v].faps) {
      if (const auto number = face::findFap(name))
        out[v][static_cast<std::size_t>(*number - 1)] = static_cast<float>(value);
    }
  }
  return out;
}

void ArticulationStyle::describe(config::Schema& s) {
  s.field("jaw_scale", jaw_scale, "Speech open_jaw *= 1 + jaw_scale * weight (arousal)",
          {.min = -1, .max = 2});
  s.field("lip_tension", lip_tension, "Lip opening and protrusion of speech *= 1 - lip_tension * weight",
          {.min = 0, .max = 1});
}

void ArticulationConfig::describe(config::Schema& s) {
  s.field("expressions", expressions,
          "Expression name (as the emotion model names it) -> how it shapes articulation; expressions not "
          "listed leave articulation alone",
          {.required = true});
}

PhonemeTable loadPhonemeTable(const std::filesystem::path& file) {
  return config::load<PhonemeTable>(file);
}
VisemeConfig loadVisemeConfig(const std::filesystem::path& file) {
  return config::load<VisemeConfig>(file);
}
ArticulationConfig loadArticulationConfig(const std::filesystem::path& file) {
  return config::load<ArticulationConfig>(file);
}

std::filesystem::path shippedSpeechDir() {
  return config::shippedConfigDir() / "speech";
}

std::vector<std::string> shippedLanguages() {
  std::vector<std::string> out;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(shippedSpeechDir(), error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("phonemes-", 0) == 0 && entry.path().extension() == ".yaml") {
      out.push_back(name.substr(9, name.size() - 9 - 5));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

PhonemeTable loadShippedPhonemeTable(std::string_view language) {
  const auto file = shippedSpeechDir() / ("phonemes-" + std::string(language) + ".yaml");
  if (!std::filesystem::exists(file)) {
    const std::string known = joinNames(shippedLanguages());
    throw InputError(errorText("speech::loadShippedPhonemeTable", "language",
                               "one with a phoneme table in " + shippedSpeechDir().string() + ": " + known,
                               quote(language)));
  }
  return loadPhonemeTable(file);
}

}  // namespace mien::speech
