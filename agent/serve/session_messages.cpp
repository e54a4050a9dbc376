// The client messages of a session (agent/docs/protocol.md, "Client messages"): one handler per
// message type, each with the description of its fields (json_fields.h). A handler reads its
// fields in the order their errors are reported; every error text is the protocol's.
#include <algorithm>
#include <array>
#include <string>
#include <unordered_set>
#include <vector>

#include "agent/serve/json_fields.h"
#include "agent/serve/session.h"
#include "agent/serve/session_internal.h"
#include "agent/serve/session_live_audio.h"

namespace mien::agent::serve {

using detail::bad;
using detail::BadMessage;
using detail::Json;
using detail::kHandleWhere;

namespace {

constexpr std::string_view kAlwaysAllowed[] = {"type", "id"};
const JsonStyle kMessageStyle{.where = kHandleWhere, .always_allowed = kAlwaysAllowed};

constexpr JsonField kEnvelope[] = {{.name = "type", .type = JsonType::kString, .required = true}};

constexpr JsonField kSay[] = {
    {.name = "text", .type = JsonType::kString, .required = true},
    {.name = "voice", .type = JsonType::kString},
};
constexpr JsonField kEvent[] = {
    {.name = "name", .type = JsonType::kString, .required = true},
    {.name = "values", .type = JsonType::kObject, .expected = "an object of numbers"},
    {.name = "prospect", .type = JsonType::kString},
    {.name = "agent", .type = JsonType::kString},
    {.name = "goal", .type = JsonType::kString},
};
constexpr JsonField kInput[] = {{.name = "text", .type = JsonType::kString, .required = true}};
constexpr JsonField kSetEmotion[] = {
    {.name = "arousal", .type = JsonType::kNumber, .min = -1, .max = 1},
    {.name = "valence", .type = JsonType::kNumber, .min = -1, .max = 1},
    {.name = "emotions", .type = JsonType::kObject, .expected = "an object of numbers"},
    {.name = "mood", .type = JsonType::kObject, .expected = "an object of numbers"},
};
constexpr JsonField kSetLiveliness[] = {
    {.name = "overall", .type = JsonType::kNumber, .min = 0, .max = 1},
    {.name = "gaze", .type = JsonType::kNumber, .nullable = true, .min = 0, .max = 1},
    {.name = "head", .type = JsonType::kNumber, .nullable = true, .min = 0, .max = 1},
    {.name = "idle", .type = JsonType::kNumber, .nullable = true, .min = 0, .max = 1},
    {.name = "blink", .type = JsonType::kNumber, .min = 0, .max = 3},
};
constexpr JsonField kGesture[] = {{.name = "name", .type = JsonType::kString, .required = true}};
constexpr std::string_view kFormats[] = {"compact", "json", "arkit", "oculus"};
constexpr std::string_view kAudioFormats[] = {"binary", "base64", "off"};
constexpr JsonField kSetFormat[] = {
    {.name = "format", .type = JsonType::kString, .choices = kFormats},
    {.name = "audio", .type = JsonType::kString, .choices = kAudioFormats},
};

}  // namespace

// The handlers: each checks its message (unknown keys already rejected) and fills the `ok` reply.
struct Session::Messages {
  using Handler = void (*)(Session&, const JsonReader&, Json& reply);
  struct Type {
    std::string_view name;
    std::span<const JsonField> fields;
    Handler handler;
  };

  static void say(Session& s, const JsonReader& in, Json& reply) {
    MarkedText utterance;
    const std::string text = in.text("text");
    try {
      utterance = parseMarks(text, "text");
    } catch (const InputError& error) {
      throw BadMessage{error.what()};
    }
    const std::string voice = in.text("voice", s.config_.voice);
    const std::uint32_t number = s.speak(utterance, voice);
    const bool spoken = number != 0;
    Json marks = Json::array();
    for (const Mark& mark : utterance.marks) marks.push_back({{"offset", mark.offset}, {"name", mark.name}});
    reply["text"] = utterance.text;
    reply["marks"] = marks;
    reply["speech"] = spoken;  // false without speech hooks or text: marks only
    if (spoken) reply["utterance"] = number;
    s.dirty_ = true;
  }

  static void event(Session& s, const JsonReader& in, Json& reply) {
    NamedEvent event{in.text("name"), {}};
    if (const nlohmann::json* values = in.get("values")) {
      for (const auto& [key, value] : values->items()) {
        if (!value.is_number()) in.fail("values." + key, "a number", in.got(value));
        event.values.emplace_back(key, value.get<double>());
      }
    }
    const std::string prospect = in.text("prospect", "none");
    const std::string agent = in.text("agent", "none");
    const std::string goal = in.text("goal");
    if (s.engine_) {
      CompiledAppraisal compiled;
      try {
        compileAppraisal(event, prospect, agent, goal, s.engine_->model(), s.goals_, kHandleWhere, compiled);
      } catch (const InputError& error) {
        throw BadMessage{error.what()};
      }
      s.engine_->appraise(compiled.event);
      s.dirty_ = true;
    }
    reply["emotion"] = s.engine_ != nullptr;
    if (s.runner_) {  // the script sees every event name, appraised or not
      s.startScript();
      reply["triggered"] = s.runner_->raise(event.name);
      reply["scene"] = s.runner_->scene();
      s.dirty_ = true;
    }
  }

  static void input(Session& s, const JsonReader& in, Json& reply) {
    const std::string said = in.text("text");
    if (!s.runner_) bad("input", "a dialogue script (mien serve --script FILE)", "none loaded");
    s.startScript();
    reply["matched"] = s.runner_->input(said);
    reply["scene"] = s.runner_->scene();
    s.dirty_ = true;
  }

  static void setEmotion(Session& s, const JsonReader& in, Json&) {
    if (!s.engine_) {
      if (in.has("emotions") || in.has("mood"))
        in.fail(in.has("emotions") ? "emotions" : "mood", "arousal and valence only (no emotion model)",
                "an emotion model setting");
      const double arousal = in.number("arousal", s.affect_.arousal());
      const double valence = in.number("valence", s.affect_.valence());
      s.affect_.set(static_cast<float>(arousal), static_cast<float>(valence));
      s.dirty_ = true;
      return;
    }
    const emotion::Model& model = s.engine_->model();
    emotion::State state = s.engine_->state();
    // Named values of the model, each in its own range.
    const auto setNamed = [&](std::string_view key, const std::vector<std::string>& names,
                              const std::vector<double>& low, const std::vector<double>& high,
                              std::vector<double>& values) {
      const nlohmann::json* object = in.get(key);
      if (!object) return;
      for (const auto& [name, value] : object->items()) {
        const auto found = std::find(names.begin(), names.end(), name);
        const std::string what = std::string(key) + "." + name;
        if (found == names.end()) {
          std::string known;
          for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
          in.fail(what, "one of " + known, quote(name));
        }
        const auto i = static_cast<std::size_t>(found - names.begin());
        const JsonField range{.type = JsonType::kNumber, .min = low[i], .max = high[i]};
        if (!value.is_number()) in.fail(what, expectedText(range), in.got(value));
        const double x = value.get<double>();
        if (!(x >= low[i] && x <= high[i])) in.fail(what, expectedText(range), value.dump());
        values[i] = x;
      }
    };
    setNamed("emotions", model.emotion_names, model.emotion_low, model.emotion_high, state.emotion);
    setNamed("mood", model.mood_names, model.mood_low, model.mood_high, state.mood);
    for (const auto& [key, axis] :
         {std::pair{"arousal", s.arousal_axis_}, std::pair{"valence", s.valence_axis_}}) {
      if (!in.has(key)) continue;
      if (axis < 0) in.fail(key, "a mood axis for it in model " + model.name, "none");
      const auto a = static_cast<std::size_t>(axis);
      state.mood[a] = std::clamp(in.number(key), model.mood_low[a], model.mood_high[a]);
    }
    s.engine_->restore(state);
    s.dirty_ = true;
  }

  static void setLiveliness(Session& s, const JsonReader& in, Json&) {
    LivelinessConfig live = s.timeline_.behaviour().config().liveliness;
    live.overall = in.number("overall", live.overall);
    for (const auto& [channel, slot] :
         {std::pair{"gaze", &live.gaze}, std::pair{"head", &live.head}, std::pair{"idle", &live.idle}}) {
      const nlohmann::json* value = in.get(channel);
      if (!value) continue;
      if (value->is_null()) {
        slot->reset();
      } else {
        *slot = value->get<double>();
      }
    }
    live.blink = in.number("blink", live.blink);
    s.timeline_.behaviour().setLiveliness(live);
    s.dirty_ = true;
  }

  static void gesture(Session& s, const JsonReader& in, Json&) {
    const std::string name = in.text("name");
    const auto gesture = findGesture(name);
    if (!gesture) in.fail("name", "a gesture (" + std::string(gestureNames()) + ")", quote(name));
    s.timeline_.behaviour().trigger(*gesture);
  }

  static void interrupt(Session& s, const JsonReader&, Json& reply) {
    const std::uint32_t current = s.currentUtterance();
    reply["utterance"] = current != 0 ? Json(current) : Json(nullptr);
    s.stopSpeech("interrupted");
  }

  static void setFormat(Session& s, const JsonReader& in, Json&) {
    if (const nlohmann::json* format = in.get("format")) {
      const FrameFormat next = frameFormatOf(format->get<std::string>());
      const bool weights = next == FrameFormat::kArkit || next == FrameFormat::kOculus;
      if (weights && !(s.hooks_ && s.hooks_->weightMaps()))
        in.fail("format", "compact or json (this server has no ARKit map)", format->dump());
      if (weights && next != s.format_) {
        s.arkit_state_.reset();
        s.oculus_weights_.fill(0.0f);
      }
      s.format_ = next;
      s.encoder_.forceIntra();
    }
    if (const nlohmann::json* audio = in.get("audio")) s.audio_ = audioFormat(audio->get<std::string>());
    s.dirty_ = true;
  }

  static void getState(Session& s, const JsonReader&, Json& reply) { reply = Json::parse(s.state()); }
  static void getStats(Session& s, const JsonReader&, Json& reply) { reply = Json::parse(s.stats()); }

  static constexpr std::array<Type, 13> kTypes{{
      {"say", kSay, say},
      {"say_audio", kSayAudio, LiveAudio::sayAudio},
      {"say_audio_chunk", kSayAudioChunk, LiveAudio::sayAudioChunk},
      {"say_audio_end", kSayAudioEnd, LiveAudio::sayAudioEnd},
      {"event", kEvent, event},
      {"input", kInput, input},
      {"set_emotion", kSetEmotion, setEmotion},
      {"set_liveliness", kSetLiveliness, setLiveliness},
      {"gesture", kGesture, gesture},
      {"interrupt", {}, interrupt},
      {"set_format", kSetFormat, setFormat},
      {"get_state", {}, getState},
      {"get_stats", {}, getStats},
  }};
};

Session::AudioFormat Session::audioFormat(std::string_view name) {
  return name == "binary"   ? AudioFormat::kBinary
         : name == "base64" ? AudioFormat::kBase64
                            : AudioFormat::kOff;
}

void Session::startScript() {
  if (script_started_) return;
  script_started_ = true;
  runner_->start();
}

std::string Session::handle(std::string_view message) {
  nlohmann::json id;
  const auto replyWith = [&](Json reply) {
    if (!id.is_null()) reply["id"] = id;
    // Texts in a reply are the client's (valid UTF-8, as parsed) or built from them: should one
    // still hold a broken sequence, it is replaced (U+FFFD) rather than thrown.
    return reply.dump(-1, ' ', false, Json::error_handler_t::replace);
  };
  const auto errorReply = [&](std::string text) {
    return replyWith(Json{{"type", "error"}, {"error", std::move(text)}});
  };
  try {
    // nlohmann::json keeps the last of a repeated key without a word: the parse callback sees
    // every key, and the keys of each open object.
    std::vector<std::unordered_set<std::string>> open_objects;
    std::string repeated;
    const auto keys = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& value) {
      using Event = nlohmann::json::parse_event_t;
      if (event == Event::object_start) {
        open_objects.emplace_back();
      } else if (event == Event::object_end) {
        open_objects.pop_back();
      } else if (event == Event::key && !open_objects.back().insert(value.get<std::string>()).second &&
                 repeated.empty()) {
        repeated = value.get<std::string>();
      }
      return true;
    };
    const nlohmann::json parsed = nlohmann::json::parse(message, keys, false);
    if (parsed.is_discarded()) bad("message", "a JSON object", "text that is not JSON");
    if (!repeated.empty()) bad("message", "an object with unique keys", "a second " + quote(repeated));
    if (!parsed.is_object()) bad("message", "a JSON object", describeJson(parsed));
    if (parsed.contains("id")) id = parsed.at("id");
    const std::string type = JsonReader(parsed, kEnvelope, kMessageStyle).text("type");
    const auto found = std::find_if(Messages::kTypes.begin(), Messages::kTypes.end(),
                                    [&](const Messages::Type& t) { return t.name == type; });
    if (found == Messages::kTypes.end()) {
      std::string names;
      for (const Messages::Type& t : Messages::kTypes)
        names += (names.empty() ? "" : ", ") + std::string(t.name);
      bad("type", "one of " + names, quote(type));
    }
    const JsonReader in(parsed, found->fields, kMessageStyle);
    in.rejectUnknownKeys();
    Json reply{{"type", "ok"}, {"to", type}};
    found->handler(*this, in, reply);
    return replyWith(std::move(reply));
  } catch (const BadMessage& error) {
    return errorReply(error.text);
  } catch (const JsonFieldError& error) {
    return errorReply(error.what());
  } catch (const std::exception&) {
    // A library's exception is a mien bug: its text speaks of the library, not of the message.
    return errorReply(errorText(kHandleWhere, "message", "a message mien can handle",
                                "an internal error (please report the message)"));
  }
}

}  // namespace mien::agent::serve
