#include "agent/engine_emotion.h"

#include <charconv>

#include "config/error.h"

namespace mien::agent {

EngineEmotion::EngineEmotion(emotion::Engine& engine)
    : engine_(engine),
      valence_(firstOf(engine.model(), {"pleasure", "good_bad"})),
      arousal_(firstOf(engine.model(), {"arousal"})) {}

void EngineEmotion::expression(LayerFrame& out) const {
  engine_.expressionFaps(faps_);
  for (int k = 3; k <= face::kFapCount; ++k) {
    const float value = faps_[static_cast<std::size_t>(k - 1)];
    if (value != 0.0f) out.set(k, value);
  }
}

int EngineEmotion::firstOf(const emotion::Model& model, std::initializer_list<std::string_view> names) {
  for (std::string_view name : names) {
    if (const int index = model.moodIndex(name); index >= 0) return index;
  }
  return -1;
}

std::vector<float> parseImpulses(const std::vector<std::string>& arguments, const emotion::Model& model,
                                 std::string_view where) {
  std::vector<float> impulses(model.emotionCount(), 0.0f);
  for (const std::string& argument : arguments) {
    std::string_view rest = argument;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      const std::size_t equals = item.find('=');
      const std::string_view name = item.substr(0, equals);
      const int index = model.emotionIndex(name);
      if (index < 0) {
        std::string names;
        for (const std::string& known : model.emotion_names) names += (names.empty() ? "" : ", ") + known;
        throw InputError(errorText(where, "--emotion " + std::string(item),
                                   "an emotion of model " + model.name + " (" + names + ")", quote(name)));
      }
      double intensity = 1.0;
      if (equals != std::string_view::npos) {
        const std::string_view text = item.substr(equals + 1);
        const auto result = std::from_chars(text.data(), text.data() + text.size(), intensity);
        if (result.ec != std::errc() || result.ptr != text.data() + text.size() ||
            !(intensity >= 0 && intensity <= 1)) {
          throw InputError(
              errorText(where, "--emotion " + std::string(item), "an intensity in [0, 1]", quote(text)));
        }
      }
      impulses[static_cast<std::size_t>(index)] += static_cast<float>(intensity);
    }
  }
  return impulses;
}

}  // namespace mien::agent
