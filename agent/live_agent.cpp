#include "agent/live_agent.h"

#include "agent/emotion_port.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "config/error.h"
#include "emotion/personality.h"
#include "speech/espeak_engine.h"

namespace mien::agent {
namespace {

int firstMoodAxis(const emotion::Model& model, std::initializer_list<std::string_view> names) {
  for (std::string_view name : names) {
    if (const int index = model.moodIndex(name); index >= 0) return index;
  }
  return -1;
}

}  // namespace

std::size_t wordAt(std::string_view text, std::size_t offset) {
  std::size_t words = 0;
  bool in_word = false;
  for (std::size_t i = 0; i < text.size() && i < offset; ++i) {
    const bool space = text[i] == ' ';
    if (!space && !in_word) ++words;
    in_word = !space;
  }
  // A mark inside a word belongs to that word, one at a word boundary to the next one.
  return in_word && offset < text.size() && text[offset] != ' ' ? words - 1 : words;
}

std::optional<std::string> ssmlWithBreaks(const MarkedText& utterance) {
  if (std::none_of(utterance.marks.begin(), utterance.marks.end(),
                   [](const Mark& mark) { return mark.kind == Mark::Kind::kPause; })) {
    return std::nullopt;
  }
  std::string out = "<speak>";
  std::size_t next = 0;
  const auto escaped = [&out](std::string_view text) {
    for (char c : text) {
      if (c == '&') out += "&amp;";
      else if (c == '<') out += "&lt;";
      else if (c == '>') out += "&gt;";
      else out += c;
    }
  };
  for (const Mark& mark : utterance.marks) {
    if (mark.kind != Mark::Kind::kPause) continue;
    const std::size_t offset = std::min(mark.offset, utterance.text.size());
    escaped(std::string_view(utterance.text).substr(next, offset - next));
    out += "<break time=\"" + std::to_string(std::lround(mark.value * 1000)) + "ms\"/>";
    next = offset;
  }
  escaped(std::string_view(utterance.text).substr(next));
  return out + "</speak>";
}

// ---- EngineEmotion ----------------------------------------------------------------------------

EngineEmotion::EngineEmotion(emotion::Engine& engine)
    : engine_(engine),
      valence_(firstMoodAxis(engine.model(), {"pleasure", "good_bad"})),
      arousal_(firstMoodAxis(engine.model(), {"arousal"})) {}

void EngineEmotion::advance(double dt) {
  engine_.advance(dt);
  if (held_seconds_) {
    *held_seconds_ -= dt;
    if (*held_seconds_ <= 0.0) held_seconds_.reset();
  }
}

void EngineEmotion::expression(LayerFrame& out) const {
  engine_.expressionFaps(faps_);
  for (int k = 3; k <= face::kFapCount; ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    const float value = faps_[i] + (held_seconds_ ? held_[i] : 0.0f);
    if (value != 0.0f) out.set(k, value);
  }
}

void EngineEmotion::hold(const emotion::FapVector& faps, double seconds) {
  held_ = faps;
  held_seconds_ = seconds > 0.0 ? seconds : std::numeric_limits<double>::infinity();
}

float EngineEmotion::axis(int index) const {
  return index < 0 ? 0.0f : static_cast<float>(engine_.mood()[static_cast<std::size_t>(index)]);
}

// ---- impulses ---------------------------------------------------------------------------------

namespace {

// Reads "NAME=I,NAME=I" (or "NAME" for intensity 1) where each NAME is one of `names`, an
// intensity in [0, 1]; calls each(index into names, intensity). `kind` says what the names are
// ("an emotion", "an expression") in errors.
template <class Each>
void forEachIntensity(std::string_view argument, const std::vector<std::string>& names, std::string_view kind,
                      const emotion::Model& model, std::string_view where, Each each) {
  std::string_view rest = argument;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const std::size_t equals = item.find('=');
    const std::string_view name = item.substr(0, equals);
    const auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end()) {
      throw InputError(errorText(where, "--emotion " + std::string(item),
                                 std::string(kind) + " of model " + model.name + " (" + joinNames(names) + ")",
                                 quote(name)));
    }
    double intensity = 1.0;
    if (equals != std::string_view::npos) {
      const std::string_view text = item.substr(equals + 1);
      const auto result = std::from_chars(text.data(), text.data() + text.size(), intensity);
      if (result.ec != std::errc() || result.ptr != text.data() + text.size() || !(intensity >= 0 && intensity <= 1)) {
        throw InputError(errorText(where, "--emotion " + std::string(item), "an intensity in [0, 1]", quote(text)));
      }
    }
    each(static_cast<std::size_t>(found - names.begin()), intensity);
  }
}

}  // namespace

std::vector<float> parseImpulses(const std::vector<std::string>& arguments, const emotion::Model& model,
                                 std::string_view where) {
  std::vector<float> impulses(model.emotionCount(), 0.0f);
  for (const std::string& argument : arguments) {
    forEachIntensity(argument, model.emotion_names, "an emotion", model, where,
                     [&](std::size_t emotion, double intensity) { impulses[emotion] += static_cast<float>(intensity); });
  }
  return impulses;
}

// ---- expressions for speech -------------------------------------------------------------------

speech::ExpressionInput expressionOfModel(const emotion::Model& model, std::string_view argument,
                                          const speech::ArticulationConfig& styles, std::string_view where) {
  face::FapValues faps{};
  std::vector<speech::ExpressionWeight> weights;
  forEachIntensity(argument, model.expression_names, "an expression", model, where,
                   [&](std::size_t expression, double intensity) {
                     for (std::size_t k = 0; k < faps.size(); ++k) {
                       faps[k] += static_cast<float>(intensity) * model.expression_faps[expression][k];
                     }
                     weights.push_back({model.expression_names[expression], intensity});
                   });
  return speech::speakingExpression(faps, styles, weights);
}

speech::ExpressionInput speakingExpressionOf(const emotion::Engine& engine, const speech::ArticulationConfig& styles) {
  const emotion::Model& model = engine.model();
  std::vector<float> weights(model.expressionCount());
  engine.expressionWeights(weights);
  std::vector<speech::ExpressionWeight> named;
  for (std::size_t x = 0; x < weights.size(); ++x) named.push_back({model.expression_names[x], weights[x]});
  face::FapValues faps{};
  const emotion::FapVector now = engine.expressionFaps();
  std::copy(now.begin(), now.end(), faps.begin());
  return speech::speakingExpression(faps, styles, named);
}

// ---- LiveAgent --------------------------------------------------------------------------------

LiveAgent::LiveAgent(const LiveAgentConfig& config)
    : config_(config),
      model_(emotion::findModel(config.emotion_model)),
      engine_(model_, emotion::findPersonality(config.personality, model_)),
      assets_(speech::loadShippedSpeechAssets()),
      tts_(std::make_unique<speech::EspeakEngine>()),
      timeline_(TimelineConfig{.fps = config.fps, .behaviour = config.behaviour}),
      emotion_port_(engine_),
      impulses_(model_.emotionCount(), 0.0f) {
  timeline_.attachEmotion(&emotion_port_);
}

LiveAgent::~LiveAgent() = default;

const SpokenUtterance& LiveAgent::say(const MarkedText& utterance) {
  speech::TtsRequest request{.text = utterance.text, .voice = config_.voice};
  if (std::optional<std::string> ssml = ssmlWithBreaks(utterance)) {
    request.text = std::move(*ssml);
    request.ssml = true;
  }
  speech::Speech spoken =
      speech::speak(*tts_, request, assets_, speakingExpressionOf(engine_, assets_.articulation), config_.fps);

  // Marks first, so that a bad one leaves the agent as it was.
  std::vector<EmotionCue> cues;
  for (const Mark& mark : utterance.marks) {
    if (mark.kind != Mark::Kind::kEmotion) continue;
    const int emotion = model_.emotionIndex(mark.name);
    if (emotion < 0) {
      throw InputError(errorText("agent::LiveAgent::say", "mark [" + mark.name + "]",
                                 "an emotion of model " + model_.name + " (" + joinNames(model_.emotion_names) + ")",
                                 quote(mark.name)));
    }
    cues.push_back({mark.offset, static_cast<std::size_t>(emotion), static_cast<float>(mark.value)});
  }

  interrupt();
  const std::int64_t start = timeline_.frameIndex();
  playback_.emplace(spoken, utterance.text, cues, config_.fps, start);
  for (const Mark& mark : utterance.marks) {
    if (mark.kind == Mark::Kind::kGesture) gesture(mark.gesture);
  }
  timeline_.attachSpeech(&playback_->port());
  spoken_ = SpokenUtterance{start, std::move(spoken)};
  return *spoken_;
}

void LiveAgent::impulse(std::string_view emotion, double intensity) {
  const int index = model_.emotionIndex(emotion);
  if (index < 0) {
    throw InputError(errorText("agent::LiveAgent::impulse", "emotion",
                               "an emotion of model " + model_.name + " (" + joinNames(model_.emotion_names) + ")",
                               quote(emotion)));
  }
  if (!(intensity >= 0.0 && intensity <= 1.0)) {
    throw InputError(errorText("agent::LiveAgent::impulse", "intensity of " + std::string(emotion),
                               "a number in [0, 1]", std::to_string(intensity)));
  }
  std::fill(impulses_.begin(), impulses_.end(), 0.0f);
  impulses_[static_cast<std::size_t>(index)] = static_cast<float>(intensity);
  emotion::AppraisalEvent event;
  event.impulses = impulses_;
  engine_.appraise(event);
}

void LiveAgent::appraise(const NamedEvent& event) {
  // The same translation, and the same errors, as the `event` message of `mien serve`.
  compileAppraisal(event, "none", "none", "", model_, goals_, "agent::LiveAgent::appraise", appraisal_);
  engine_.appraise(appraisal_.event);
}

void LiveAgent::express(const ExpressionSpec& expression) {
  const auto found = std::find(model_.expression_names.begin(), model_.expression_names.end(), expression.name);
  if (found == model_.expression_names.end()) {
    throw InputError(errorText("agent::LiveAgent::express", "expression",
                               "an expression of model " + model_.name + " (" + joinNames(model_.expression_names) + ")",
                               quote(expression.name)));
  }
  emotion::FapVector faps = model_.expression_faps[static_cast<std::size_t>(found - model_.expression_names.begin())];
  for (float& value : faps) value *= static_cast<float>(std::clamp(expression.intensity, 0.0, 1.0));
  emotion_port_.hold(faps, expression.duration);
}

void LiveAgent::interrupt() {
  timeline_.attachSpeech(nullptr);
  playback_.reset();
}

const face::FapFrame& LiveAgent::step() {
  if (playback_) {
    playback_->fireDue(timeline_.frameIndex(), [this](std::size_t emotion, float intensity) {
      impulse(model_.emotion_names[emotion], std::clamp(intensity, 0.0f, 1.0f));
    });
  }
  return timeline_.step();
}

}  // namespace mien::agent
