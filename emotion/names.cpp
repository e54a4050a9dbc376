#include "emotion/names.h"

#include "config/error.h"
#include "emotion/model.h"

namespace mien::emotion::names {
namespace {

thread_local const ModelConfig* t_config = nullptr;
thread_local const Model* t_model = nullptr;
thread_local std::vector<std::string> t_names;
thread_local std::vector<std::string_view> t_views;

std::string_view kindName(Kind kind) {
  switch (kind) {
    case Kind::kTrait:
      return "trait";
    case Kind::kMood:
      return "mood axis";
    case Kind::kEmotion:
      return "emotion";
  }
  return "";
}

template <class Item>
std::vector<std::string> namesOf(const std::vector<Item>& items) {
  std::vector<std::string> out;
  for (const Item& item : items) out.push_back(item.name);
  return out;
}

}  // namespace

Scope::Scope(const ModelConfig& model, bool active)
    : active_(active), previous_config_(t_config), previous_model_(t_model) {
  if (!active_) return;
  t_config = &model;
  t_model = nullptr;
}

Scope::Scope(const Model& model, bool active)
    : active_(active), previous_config_(t_config), previous_model_(t_model) {
  if (!active_) return;
  t_config = nullptr;
  t_model = &model;
}

Scope::~Scope() {
  if (!active_) return;
  t_config = static_cast<const ModelConfig*>(previous_config_);
  t_model = static_cast<const Model*>(previous_model_);
}

std::vector<std::string> current(Kind kind) {
  if (t_config) {
    switch (kind) {
      case Kind::kTrait:
        return namesOf(t_config->personality);
      case Kind::kMood:
        return namesOf(t_config->mood);
      case Kind::kEmotion:
        return namesOf(t_config->emotions);
    }
  }
  if (t_model) {
    switch (kind) {
      case Kind::kTrait:
        return t_model->trait_names;
      case Kind::kMood:
        return t_model->mood_names;
      case Kind::kEmotion:
        return t_model->emotion_names;
    }
  }
  return {};
}

std::span<const std::string_view> choices(Kind kind) {
  t_names = current(kind);
  t_views.assign(t_names.begin(), t_names.end());
  return t_views;
}

void checkKeys(config::Schema& s, const config::OrderedMap<double>& map, std::string_view field, Kind kind) {
  if (!s.loading() || (!t_config && !t_model)) return;
  const std::vector<std::string> known = current(kind);
  for (const auto& [key, value] : map) {
    if (indexOf(known, key) >= 0) continue;
    std::string expected =
        std::string(kind == Kind::kEmotion ? "an " : "a ") + std::string(kindName(kind)) + " of the model (";
    s.check(false, std::string(field) + "." + key, expected + joinNames(known) + ")", quote(key));
  }
}

int indexOf(const std::vector<std::string>& list, std::string_view name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace mien::emotion::names
