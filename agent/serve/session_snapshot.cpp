// A session's persistence (agent/docs/protocol.md, "Persistence"): the snapshot it writes and
// the checked restore of one. The snapshot's fields are described once (json_fields.h) and
// checked in that order; the emotion state is emotion/state_json.h's, the script position the
// runner's (ScriptRunner::restore).
#include <optional>

#include "agent/serve/json_fields.h"
#include "agent/serve/session.h"
#include "agent/serve/session_internal.h"
#include "emotion/state_json.h"

namespace mien::agent::serve {

using detail::Json;

namespace {

Json livelinessJson(const LivelinessConfig& live) {
  const auto optional = [](const std::optional<double>& value) {
    return value ? Json(*value) : Json(nullptr);
  };
  return Json{{"overall", live.overall},
              {"gaze", optional(live.gaze)},
              {"head", optional(live.head)},
              {"idle", optional(live.idle)},
              {"blink", live.blink}};
}

constexpr std::string_view kFormats[] = {"compact", "json", "arkit", "oculus"};
constexpr std::string_view kAudioFormats[] = {"binary", "base64", "off"};
constexpr JsonField kAffect[] = {
    {.name = "arousal", .type = JsonType::kNumber, .required = true},
    {.name = "valence", .type = JsonType::kNumber, .required = true},
};
constexpr JsonField kLiveliness[] = {
    {.name = "overall", .type = JsonType::kNumber, .required = true},
    {.name = "blink", .type = JsonType::kNumber, .required = true},
    {.name = "gaze", .type = JsonType::kNumber, .required = true, .nullable = true},
    {.name = "head", .type = JsonType::kNumber, .required = true, .nullable = true},
    {.name = "idle", .type = JsonType::kNumber, .required = true, .nullable = true},
};
constexpr JsonField kScriptPosition[] = {
    {.name = "scene", .type = JsonType::kString, .required = true},
    {.name = "variables", .type = JsonType::kObject, .required = true},
};
const nlohmann::json kSnapshotVersion = 1;

}  // namespace

std::string Session::snapshot() const {
  const LivelinessConfig& live = const_cast<Timeline&>(timeline_).behaviour().config().liveliness;
  Json out{{"mien_session", 1},
           {"session", id_},
           {"fps", config_.fps},
           {"frame", timeline_.frameIndex()},
           {"format", frameFormatName(format_)},
           {"audio", detail::audioName(static_cast<int>(audio_))},
           {"utterances", last_utterance_},
           {"affect", {{"arousal", affect_.arousal()}, {"valence", affect_.valence()}}},
           {"liveliness", livelinessJson(live)},
           {"goals", goals_}};
  if (engine_) out["emotion"] = Json::parse(emotion::saveState(*engine_));
  if (runner_ && script_started_) out["script"] = detail::scriptJson(runner_->state());
  return out.dump();
}

void Session::restore(std::string_view text, std::string_view source) {
  const JsonStyle style{.where = "agent::Session::restore",
                        .prefix = std::string(source) + ": ",
                        .got_as_json = true,
                        .missing = "a value"};
  const nlohmann::json in = nlohmann::json::parse(text, nullptr, false);
  if (in.is_discarded() || !in.is_object())
    throw InputError(errorText(style.where, style.prefix + "snapshot", "a JSON object", "something else"));

  // The snapshot, in the order its fields are checked. Session and rate must be this server's.
  const nlohmann::json session_id = id_, fps = config_.fps;
  const std::string server_id = std::to_string(id_);
  const std::string server_fps = std::to_string(config_.fps) + " (the server's rate)";
  const std::string emotion_state = engine_ ? "the emotion state of model " + engine_->model().name : "";
  const JsonField fields[] = {
      {.name = "mien_session", .required = true, .equals = &kSnapshotVersion, .expected = "1"},
      {.name = "session",
       .type = JsonType::kCount,
       .required = true,
       .equals = &session_id,
       .expected = server_id},
      {.name = "fps", .type = JsonType::kInteger, .required = true, .equals = &fps, .expected = server_fps},
      {.name = "frame",
       .type = JsonType::kInteger,
       .required = true,
       .min = 0,
       .expected = "a frame count >= 0"},
      {.name = "format",
       .type = JsonType::kString,
       .required = true,
       .choices = kFormats,
       .expected = "compact, json, arkit or oculus"},
      {.name = "audio",
       .type = JsonType::kString,
       .required = true,
       .choices = kAudioFormats,
       .expected = "binary, base64 or off"},
      {.name = "utterances", .type = JsonType::kCount, .required = true, .expected = "a count"},
      {.name = "affect",
       .type = JsonType::kObject,
       .required = true,
       .fields = kAffect,
       .expected = "{\"arousal\": number, \"valence\": number}"},
      {.name = "liveliness",
       .type = JsonType::kObject,
       .required = true,
       .fields = kLiveliness,
       .expected = "overall, gaze, head, idle and blink numbers (gaze, head, idle may be null)"},
      {.name = "goals",
       .type = JsonType::kArray,
       .required = true,
       .element = JsonType::kString,
       .expected = "an array of names"},
      // Without an engine the emotion state is not read.
      {.name = "emotion", .required = engine_ != nullptr, .expected_when_missing = emotion_state},
  };
  const JsonReader snapshot(in, fields, style);
  snapshot.checkAll();
  const FrameFormat format = frameFormatOf(in.at("format").get<std::string>());
  if ((format == FrameFormat::kArkit || format == FrameFormat::kOculus) && !(hooks_ && hooks_->weightMaps()))
    snapshot.fail("format", "compact or json (this server has no ARKit map)", in.at("format").dump());
  if (engine_) emotion::loadState(*engine_, in.at("emotion").dump(), std::string(source) + ": emotion");

  // The script position: checked against the running script, and applied, last (restore() of
  // the runner changes nothing when it throws). Without a script it is dropped.
  std::optional<ScriptRunner::State> script_state;
  if (runner_ && in.contains("script")) {
    const JsonField script_field[] = {{.name = "script",
                                       .type = JsonType::kObject,
                                       .fields = kScriptPosition,
                                       .expected = "{\"scene\": name, \"variables\": {name: text}}"}};
    const nlohmann::json& script = *JsonReader(in, script_field, style).get("script");
    ScriptRunner::State state{script.at("scene").get<std::string>(), {}};
    for (const auto& [name, value] : script.at("variables").items()) {
      if (!value.is_string()) snapshot.fail("script.variables." + name, "a text value", value.dump());
      state.variables.emplace_back(name, value.get<std::string>());
    }
    script_state = std::move(state);
  }
  if (script_state) {
    runner_->restore(*script_state, source);  // the last check: throws before anything changes
    script_started_ = true;
  }

  // All checked: apply.
  const nlohmann::json& affect = in.at("affect");
  const nlohmann::json& liveliness = in.at("liveliness");
  LivelinessConfig live;
  live.overall = liveliness.at("overall").get<double>();
  live.blink = liveliness.at("blink").get<double>();
  for (const auto& [channel, slot] :
       {std::pair{"gaze", &live.gaze}, std::pair{"head", &live.head}, std::pair{"idle", &live.idle}}) {
    if (const nlohmann::json& value = liveliness.at(channel); !value.is_null()) *slot = value.get<double>();
  }
  std::vector<std::string> goal_names;
  for (const nlohmann::json& goal : in.at("goals")) goal_names.push_back(goal.get<std::string>());
  stopSpeech("interrupted");
  timeline_.resumeAt(in.at("frame").get<std::int64_t>());
  format_ = format;
  arkit_state_.reset();
  oculus_weights_.fill(0.0f);
  audio_ = audioFormat(in.at("audio").get<std::string>());
  last_utterance_ = in.at("utterances").get<std::uint32_t>();
  affect_.set(affect.at("arousal").get<float>(), affect.at("valence").get<float>());
  timeline_.behaviour().setLiveliness(live);
  goals_ = std::move(goal_names);
  script_speaking_ = false;
  encoder_.forceIntra();
  outbox_.clear();
  dirty_ = false;
}

}  // namespace mien::agent::serve
