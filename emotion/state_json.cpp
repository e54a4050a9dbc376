#include "emotion/state_json.h"

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "config/json_input.h"

namespace mien::emotion {
namespace {

using Json = nlohmann::ordered_json;
constexpr std::string_view kWhere = "emotion::loadState";

// A value for an error message, as config/json_input.h's shown() (no dumped subtrees).
std::string shown(const Json& value) {
  if (value.is_string()) return quote(value.get_ref<const std::string&>());
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return value.dump();
}

[[noreturn]] void fail(std::string_view source, std::string_view what, std::string_view expected,
                       std::string_view got) {
  throw InputError(std::string(source) + ": " + errorText(kWhere, what, expected, got));
}

const Json& member(const Json& object, const char* key, std::string_view path, std::string_view source) {
  if (!object.is_object() || !object.contains(key))
    fail(source, std::string(path) + key, "a value for it", "nothing");
  return object.at(key);
}

double numberAt(const Json& value, std::string_view path, std::string_view source) {
  if (!value.is_number()) fail(source, path, "a number", shown(value));
  return value.get<double>();
}

Json namedValues(const std::vector<std::string>& names, std::span<const double> values) {
  Json out = Json::object();
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = values[i];
  return out;
}

std::vector<double> readNamed(const Json& object, const std::vector<std::string>& names,
                              const std::string& path, std::string_view source) {
  if (!object.is_object()) fail(source, path, "an object", shown(object));
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const std::string& name : names) known = known || name == key;
    if (!known) fail(source, path + "." + key, "a dimension of the model", quote(key));
  }
  std::vector<double> values;
  for (const std::string& name : names)
    values.push_back(numberAt(member(object, name.c_str(), path + ".", source), path + "." + name, source));
  return values;
}

}  // namespace

std::string saveState(const Engine& engine) {
  const Model& model = engine.model();
  const State& state = engine.state();
  Json out;
  out["model"] = model.name;
  out["personality"] = namedValues(model.trait_names, engine.personality());
  out["time"] = state.time;
  out["emotion"] = namedValues(model.emotion_names, state.emotion);
  out["mood"] = namedValues(model.mood_names, state.mood);
  out["prospects"] = Json::array();
  for (const ProspectRecord& record : state.prospects) {
    out["prospects"].push_back({{"goal", record.goal},
                                {"desirability", record.desirability},
                                {"likelihood", record.likelihood},
                                {"importance", record.importance},
                                {"present", record.present}});
  }
  out["contributions"] = Json::array();
  for (const ProspectContribution& item : state.contributions) {
    out["contributions"].push_back({{"goal", item.goal},
                                    {"emotion", model.emotion_names[item.emotion]},
                                    {"amount", item.amount},
                                    {"time", item.time}});
  }
  return out.dump(2) + "\n";
}

void loadState(Engine& engine, std::string_view text, std::string_view source) {
  const Model& model = engine.model();
  // The one JSON reader: bounded nesting, numbers past a double's range and repeated keys named.
  const Json in = Json(JsonInput{source, kWhere}.parse(text));
  if (!in.is_object()) fail(source, "the document", "an object", shown(in));
  const Json& name = member(in, "model", "", source);
  if (!name.is_string() || name.get<std::string>() != model.name)
    fail(source, "model", quote(model.name), shown(name));
  const std::vector<double> personality =
      readNamed(member(in, "personality", "", source), model.trait_names, "personality", source);
  const auto current = engine.personality();
  if (!std::equal(personality.begin(), personality.end(), current.begin(), current.end())) {
    fail(source, "personality", "the engine's personality", "another one");
  }
  State state;
  state.time = numberAt(member(in, "time", "", source), "time", source);
  state.emotion = readNamed(member(in, "emotion", "", source), model.emotion_names, "emotion", source);
  state.mood = readNamed(member(in, "mood", "", source), model.mood_names, "mood", source);
  const Json& prospects = member(in, "prospects", "", source);
  if (!prospects.is_array()) fail(source, "prospects", "an array", shown(prospects));
  for (std::size_t i = 0; i < prospects.size(); ++i) {
    const std::string path = "prospects[" + std::to_string(i) + "].";
    const Json& item = prospects[i];
    ProspectRecord record;
    record.goal =
        static_cast<std::int32_t>(numberAt(member(item, "goal", path, source), path + "goal", source));
    record.desirability = static_cast<float>(
        numberAt(member(item, "desirability", path, source), path + "desirability", source));
    record.likelihood =
        static_cast<float>(numberAt(member(item, "likelihood", path, source), path + "likelihood", source));
    record.importance =
        static_cast<float>(numberAt(member(item, "importance", path, source), path + "importance", source));
    record.present =
        static_cast<std::uint8_t>(numberAt(member(item, "present", path, source), path + "present", source));
    state.prospects.push_back(record);
  }
  const Json& contributions = member(in, "contributions", "", source);
  if (!contributions.is_array()) fail(source, "contributions", "an array", shown(contributions));
  for (std::size_t i = 0; i < contributions.size(); ++i) {
    const std::string path = "contributions[" + std::to_string(i) + "].";
    const Json& item = contributions[i];
    ProspectContribution contribution;
    contribution.goal =
        static_cast<std::int32_t>(numberAt(member(item, "goal", path, source), path + "goal", source));
    const Json& emotion = member(item, "emotion", path, source);
    const int index = emotion.is_string() ? model.emotionIndex(emotion.get<std::string>()) : -1;
    if (index < 0) fail(source, path + "emotion", "an emotion of the model", shown(emotion));
    contribution.emotion = static_cast<std::uint32_t>(index);
    contribution.amount = numberAt(member(item, "amount", path, source), path + "amount", source);
    contribution.time = numberAt(member(item, "time", path, source), path + "time", source);
    state.contributions.push_back(contribution);
  }
  try {
    engine.restore(state);
  } catch (const InputError& error) {
    throw InputError(std::string(source) + ": " + error.what());
  }
}

}  // namespace mien::emotion
