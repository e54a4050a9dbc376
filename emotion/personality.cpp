#include "emotion/personality.h"

#include "config/error.h"
#include "config/paths.h"
#include "emotion/names.h"

namespace mien::emotion {
namespace {
thread_local const Model* t_model = nullptr;

}  // namespace

void PersonalityConfig::describe(config::Schema& s) {
  s.field("name", name, "Personality name.");
  s.field("description", description, "Who this is.");
  s.field("traits", traits, "Trait -> value; every trait of the model, each in its range.");
  if (!s.loading() || !t_model) return;
  names::checkKeys(s, traits, "traits", names::Kind::kTrait);
  std::string missing;
  for (std::size_t t = 0; t < t_model->traitCount(); ++t) {
    bool found = false;
    for (const auto& [key, value] : traits) {
      if (key != t_model->trait_names[t]) continue;
      found = true;
      const double low = t_model->trait_low[t], high = t_model->trait_high[t];
      s.check(value >= low && value <= high, "traits." + key,
              "a value in [" + numberText(low) + ", " + numberText(high) + "]", numberText(value));
    }
    if (!found) missing += (missing.empty() ? "" : ", ") + t_model->trait_names[t];
  }
  s.check(missing.empty(), "traits", "a value for every trait of model " + quote(t_model->name),
          "none for " + missing);
}

std::vector<double> personalityFromText(std::string_view text, std::string_view source, const Model& model) {
  names::Scope scope(model, true);
  const Model* previous = t_model;
  t_model = &model;
  PersonalityConfig config;
  config.traits.clear();
  try {
    config::loadNode(config::parseYaml(text, source), source, "", config);
  } catch (...) {
    t_model = previous;
    throw;
  }
  t_model = previous;
  std::vector<double> values(model.traitCount(), 0.0);
  for (const auto& [key, value] : config.traits)
    values[static_cast<std::size_t>(model.traitIndex(key))] = value;
  return values;
}

std::vector<double> loadPersonality(const std::filesystem::path& file, const Model& model) {
  return personalityFromText(config::readFile(file, "emotion::loadPersonality"), file.string(), model);
}

std::vector<double> findPersonality(const std::string& name_or_path, const Model& model) {
  const std::filesystem::path dir = config::shippedConfigDir() / "emotion" / "personalities";
  const std::filesystem::path shipped = dir / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && std::filesystem::exists(shipped)) {
    return loadPersonality(shipped, model);
  }
  if (std::filesystem::exists(name_or_path)) return loadPersonality(name_or_path, model);
  std::string known;
  std::error_code error;
  std::vector<std::string> stems;
  for (const auto& item : std::filesystem::directory_iterator(dir, error))
    stems.push_back(item.path().stem().string());
  std::sort(stems.begin(), stems.end());
  throw InputError(errorText("emotion::findPersonality", "personality \"" + name_or_path + "\"",  // the whole path
                             "a shipped personality (" + joinNames(stems) + ") or a YAML file", "neither"));
}

}  // namespace mien::emotion
