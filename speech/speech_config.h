// The speech config kinds: per-language phoneme tables, the viseme targets with their
// co-articulation and legibility parameters, and the expression used by `--emotion` until
// emotion/ hands its own FAP vector. Shipped files: config/speech/*.yaml.
//
// Strict loading through config/schema.h; every default lives here.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "config/schema.h"
#include "face/fap_table.h"

namespace mien::speech {

inline constexpr int kVisemeCount = 15;  // MPEG-4 visemes 0 (neutral) .. 14 (visemes.csv)

// How one espeak-ng mnemonic is shown on the lips.
struct PhonemeRule {
  int viseme = 0;        // MPEG-4 viseme 0..14; 0 has no lip target of its own
  int end_viseme = -1;   // diphthongs: the viseme of the second half; -1 = none
  double amplitude = 1;  // scales the target away from neutral (reduced schwas < 1)
  double dominance =
      1;  // multiplies the viseme's dominance (h, schwa, flaps < 1: they take their neighbours' shape)
  void describe(config::Schema& s);
};

// kind "speech-phonemes": config/speech/phonemes-LANG.yaml
struct PhonemeTable {
  std::string language = "en";               // language code the table serves ("en", "fr" ...)
  config::OrderedMap<PhonemeRule> phonemes;  // espeak-ng mnemonic -> rule
  // Rule for mnemonics missing from the table: none means such a phoneme is an error.
  std::optional<PhonemeRule> fallback;
  void describe(config::Schema& s);
  // The rule for `mnemonic` (exact, then without a trailing digit or '#'), the fallback, or null.
  const PhonemeRule* find(std::string_view mnemonic) const;
};

// Legibility constraints (docs/speech-and-affect.md §6): what a viseme demands of the lips
// whatever the expression.
enum class Constraint { kNone, kBilabial, kLabiodental, kRounded };

struct Viseme {
  std::string name;                 // "PP", "FF" ...
  config::OrderedMap<double> faps;  // FAP name -> target value (FAPU); unlisted speech FAPs are 0
  double dominance = 1;             // Cohen–Massaro magnitude α
  double anticipation = 12;         // θ before the centre, 1/s (smaller = starts earlier)
  double carryover = 14;            // θ after the centre, 1/s
  std::string constraint = "none";  // none | bilabial | labiodental | rounded
  void describe(config::Schema& s);
  Constraint constraintKind() const;
};

struct LegibilityConfig {
  double neutral_lip_gap = 0;  // inner-lip gap 2.2-2.3 of the neutral face, MNS FAPU (MPEG-4: lips touch)
  double jaw_lip_coupling =
      1;  // share of open_jaw (FAP 3) the lower lip follows on the deformer (1 on mien's: its jaw carries it)
  double closure_jaw_max = 30;  // open_jaw allowed during a bilabial closure, MNS FAPU
  double closure_ramp = 0.03;   // seconds over which a constraint fades in and out around its phoneme
  double labiodental_lower_lip =
      -60;  // raise_b_midlip at least this during f/v (lower lip at the upper teeth), MNS FAPU
  double labiodental_jaw_max = 90;  // open_jaw at most this during f/v, MNS FAPU
  double rounding_stretch_max =
      -40;  // stretch_*_cornerlip at most this during o/u (corners drawn in), MW FAPU
  double rounding_protrusion_min = 80;  // push_t_lip / push_b_lip at least this during o/u, MNS FAPU
  double expression_mouth_weight = 1;   // share of the expression's mouth FAPs added to speech
  void describe(config::Schema& s);
};

// The jaw partly driven by the audio's own loudness (speech/loudness.h): after co-articulation,
// open_jaw = (1 − weight) · open_jaw + weight · open_jaw_loud · e(t), e the loudness envelope in
// [0, 1]. After JALI (Edwards, Landreth, Fiume and Singh 2016, "JALI: an animator-centric viseme
// model for expressive lip synchronization", ACM TOG 35(4) §4-5), whose jaw follows the audio's
// intensity: visemes alone give a stop's silent closure more jaw than a loud high vowel.
struct JawLoudnessConfig {
  double weight = 0.5;         // share of open_jaw that follows the loudness; 0: visemes alone
  double open_jaw_loud = 250;  // open_jaw at full loudness (e = 1), MNS FAPU
  double range_db = 24;        // e = 1 + dB re the reference level / range_db, clipped to [0, 1]
  double smoothing = 0.02;     // seconds: σ of the Gaussian that smooths e (the jaw's inertia)
  void describe(config::Schema& s);
};

// kind "speech-visemes": config/speech/visemes.yaml
struct VisemeConfig {
  std::vector<Viseme> visemes;  // exactly 15, in MPEG-4 order 0..14
  double exponent = 1;          // Cohen–Massaro c
  double min_duration = 0.04;   // seconds: shorter segments are widened around their centre
  double pause_edge = 0.08;     // seconds at each end of a pause where it gives way to its neighbours
  LegibilityConfig legibility;
  JawLoudnessConfig jaw_loudness;
  void describe(config::Schema& s);
  // Targets as FAP vectors, index k-1 for FAP k.
  std::array<face::FapValues, kVisemeCount> targets() const;
};

// How one expression of the emotion model shapes articulation at full weight. The expression's
// FAPs themselves come from emotion/ (its model config); speech/ only adds how it speaks.
struct ArticulationStyle {
  double jaw_scale = 0;    // open_jaw of speech *= 1 + jaw_scale * weight (arousal widens the jaw range)
  double lip_tension = 0;  // lip opening and protrusion of speech *= 1 - lip_tension * weight (anger)
  void describe(config::Schema& s);
};

// kind "speech-articulation": config/speech/articulation.yaml
struct ArticulationConfig {
  config::OrderedMap<ArticulationStyle> expressions;  // expression name -> style
  void describe(config::Schema& s);
};

// The FAPs of the mouth that speech drives: jaw and inner lips 3-18, tongue 43-47, outer lips 51-60.
std::span<const int> speechFaps();
bool isSpeechFap(int number);

// FAP name -> number, or InputError naming `path` (a config key path, for messages).
int fapNumberOfName(std::string_view name, std::string_view where, std::string_view path);

// Loaders with a check across the whole record (15 visemes, FAP names ...). Throw InputError.
PhonemeTable loadPhonemeTable(const std::filesystem::path& file);
VisemeConfig loadVisemeConfig(const std::filesystem::path& file);
ArticulationConfig loadArticulationConfig(const std::filesystem::path& file);

// The shipped files: <config dir>/speech/phonemes-LANG.yaml, visemes.yaml, articulation.yaml,
// mouth_pca.json. The phoneme table of a language that has none throws InputError.
std::filesystem::path shippedSpeechDir();
PhonemeTable loadShippedPhonemeTable(std::string_view language);

// The languages shipped in config/speech (phonemes-*.yaml), sorted.
std::vector<std::string> shippedLanguages();

}  // namespace mien::speech
