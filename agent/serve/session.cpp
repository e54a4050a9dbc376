#include "agent/serve/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "emotion/state_json.h"

namespace mien::agent::serve {
namespace {

using Json = nlohmann::ordered_json;
constexpr std::string_view kWhere = "agent::Session::handle";
constexpr int kProtocolVersion = 1;

// A bad message: becomes {"type":"error", ...}.
struct BadMessage {
  std::string text;
};

[[noreturn]] void bad(std::string_view what, std::string_view expected, std::string_view got) {
  throw BadMessage{errorText(kWhere, what, expected, got)};
}

std::string describe(const nlohmann::json& value) {
  if (value.is_null()) return "null";
  if (value.is_string()) return quote(value.get<std::string>());
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number()) return value.dump();
  return value.is_object() ? "an object" : "an array";
}

std::string numberText(double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%g", value);
  return std::string(buffer, static_cast<std::size_t>(std::max(n, 0)));
}

double number(const nlohmann::json& message, const char* key, double lo, double hi) {
  const auto& value = message.at(key);
  const std::string expected = "a number in [" + numberText(lo) + ", " + numberText(hi) + "]";
  if (!value.is_number()) bad(key, expected, describe(value));
  const double x = value.get<double>();
  if (!(x >= lo && x <= hi)) bad(key, expected, value.dump());
  return x;
}

std::string text(const nlohmann::json& message, const char* key) {
  if (!message.contains(key)) bad(key, "a string", "nothing");
  const auto& value = message.at(key);
  if (!value.is_string()) bad(key, "a string", describe(value));
  return value.get<std::string>();
}

void onlyKeys(const nlohmann::json& message, std::initializer_list<std::string_view> keys) {
  for (const auto& [key, value] : message.items()) {
    bool known = key == "type" || key == "id";
    for (std::string_view allowed : keys) known = known || key == allowed;
    if (known) continue;
    std::string expected = "one of: type, id";
    for (std::string_view allowed : keys) expected += ", " + std::string(allowed);
    bad("unknown key " + key, expected, quote(key));
  }
}

// Seconds on the session clock, rounded to 0.1 ms for the wire.
double wireTime(double seconds) {
  return std::round(seconds * 10000.0) / 10000.0;
}

std::string base64(const std::uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t a = data[i];
    const std::uint32_t b = i + 1 < size ? data[i + 1] : 0u;
    const std::uint32_t c = i + 2 < size ? data[i + 2] : 0u;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

void putLe32(std::string& out, std::size_t at, std::uint32_t value) {
  for (int b = 0; b < 4; ++b)
    out[at + static_cast<std::size_t>(b)] = static_cast<char>((value >> (8 * b)) & 0xFF);
}

Json scriptJson(const ScriptRunner::State& state) {
  Json variables = Json::object();
  for (const auto& [name, value] : state.variables) variables[name] = value;
  return {{"scene", state.scene}, {"variables", variables}};
}

}  // namespace

// What the session plays: one synthesised utterance and how far its audio and events have gone.
struct Session::Playback {
  struct TimedMark {
    std::int64_t sample;  // where the word it stands before starts
    std::size_t emotion;
    float intensity;
  };
  std::uint32_t utterance = 0;
  std::vector<TimedMark> marks;  // sorted by sample
  std::size_t next_mark = 0;
  std::shared_ptr<const speech::Speech> speech;
  std::unique_ptr<FapSequenceSpeech> port;
  std::int64_t start_frame = 0;  // session frame of the utterance's sample 0
  double start_time = 0.0;       // seconds, session clock
  std::int64_t sent_samples = 0;
  std::size_t next_phoneme = 0, next_word = 0;
};

// The session's hands for its script: the same speech and emotion paths as the client messages.
class Session::ScriptBridge final : public ScriptHost {
 public:
  explicit ScriptBridge(Session& session) : session_(session) {}
  double say(const MarkedText& utterance) override {
    try {
      if (session_.speak(utterance, session_.config_.voice) == 0) return 0.0;
    } catch (const BadMessage& error) {
      session_.scriptError(error.text);
      return 0.0;
    }
    session_.script_speaking_ = true;
    return ScriptRunner::kUntilEnded;  // tick() ends the wait once the utterance is over
  }
  void event(const NamedEvent& event) override {
    if (!session_.engine_) return;
    CompiledAppraisal compiled;
    try {
      compileAppraisal(event, "none", "none", "", session_.engine_->model(), session_.goals_,
                       "agent::Session::script", compiled);
    } catch (const InputError& error) {
      session_.scriptError(error.what());
      return;
    }
    session_.engine_->appraise(compiled.event);
  }
  void expression(const ExpressionSpec& expression) override {
    if (!session_.engine_) return;
    const int emotion = session_.engine_->model().emotionIndex(expression.name);
    if (emotion < 0) {
      std::string known;
      for (const std::string& name : session_.engine_->model().emotion_names)
        known += (known.empty() ? "" : ", ") + name;
      session_.scriptError(
          errorText("agent::Session::script", "expression " + quote(expression.name),
                    "an emotion of model " + session_.engine_->model().name + " (" + known + ")",
                    quote(expression.name)));
      return;
    }
    session_.impulse(static_cast<std::size_t>(emotion), static_cast<float>(expression.intensity));
  }
  void gesture(Gesture gesture) override { session_.timeline_.behaviour().trigger(gesture); }

 private:
  Session& session_;
};

void checkScriptForModel(const Script& script, const emotion::Model* model) {
  if (!model) return;
  constexpr std::string_view kCheck = "agent::checkScriptForModel";
  std::string emotions;
  for (const std::string& name : model->emotion_names) emotions += (emotions.empty() ? "" : ", ") + name;
  std::vector<std::string> goals;
  const auto check = [&](const Reaction& reaction) {
    const auto fail = [&](const std::string& what, std::string_view got) {
      throw InputError(reaction.place.text(
          errorText(kCheck, what, "an emotion of model " + model->name + " (" + emotions + ")", got)));
    };
    if (reaction.kind == Reaction::Kind::kSay) {
      for (const Mark& mark : reaction.say.marks)
        if (mark.kind == Mark::Kind::kEmotion && model->emotionIndex(mark.name) < 0)
          fail("say: mark [" + mark.name + "]", quote(mark.name));
    } else if (reaction.kind == Reaction::Kind::kExpression &&
               model->emotionIndex(reaction.expression.name) < 0) {
      fail("expression", quote(reaction.expression.name));
    } else if (reaction.kind == Reaction::Kind::kEvent) {
      CompiledAppraisal compiled;
      try {
        compileAppraisal(reaction.event, "none", "none", "", *model, goals, kCheck, compiled);
      } catch (const InputError& error) {
        throw InputError(reaction.place.text(error.what()));
      }
    }
  };
  for (const Scene& scene : script.scenes) {
    for (const Reaction& reaction : scene.on_enter) check(reaction);
    for (const Trigger& trigger : scene.triggers)
      for (const Reaction& reaction : trigger.actions) check(reaction);
  }
}

void ServeConfig::describe(config::Schema& s) {
  s.field("host", host, "Bind address. Anything but loopback requires a token.");
  s.field("port", port, "TCP port; 0 picks a free one.", {.min = 0.0, .max = 65535.0});
  s.field("token", token, "Clients must send it (Authorization: Bearer TOKEN, or ?token=TOKEN).");
  s.field("fps", fps, "Frames per second: 25, 30 or 60.", {.min = 25.0, .max = 60.0});
  s.field("max_message_bytes", max_message_bytes, "Largest client message; larger ones close the connection.",
          {.min = 256.0, .max = 16777216.0});
  s.field("max_messages_per_second", max_messages_per_second,
          "Messages per second per client (burst: twice).", {.min = 0.1, .max = 10000.0});
  s.field("max_buffered_bytes", max_buffered_bytes, "Unsent bytes per client before its frames are dropped.",
          {.min = 1024.0, .max = 1073741824.0});
  s.field("max_sessions", max_sessions, "Concurrent clients.", {.min = 1.0, .max = 50000.0});
  s.field("voice", voice, "espeak-ng voice of `say` when the message names none.");
  s.field("emotion_model", emotion_model,
          "Emotion model of every session (shipped name or YAML file); none: plain arousal and valence.");
  s.field("personality", personality, "Personality of every session (shipped name or YAML file).");
  s.field("audio_lead", audio_lead, "Seconds of audio sent ahead of the frames.", {.min = 0.0, .max = 10.0});
  s.field("state_period", state_period, "Seconds between pushed state messages; 0: none.",
          {.min = 0.0, .max = 3600.0});
  s.field("state_dir", state_dir, "Directory where sessions snapshot their state; empty: no persistence.");
  s.field("snapshot_period", snapshot_period,
          "Seconds between snapshots of a session (and after each change).", {.min = 0.1, .max = 3600.0});
  s.field("script", script,
          "Dialogue script every session runs (agent/docs/dialogue-scripts.md), reloaded when it changes; "
          "empty: none.");
  s.field("behaviour", behaviour, "Non-verbal behaviour of every session (seed + session id).");
}

Session::Session(const ServeConfig& config, std::uint64_t id, SessionHooks* hooks,
                 std::shared_ptr<const Script> script)
    : config_(config),
      id_(id),
      hooks_(hooks),
      timeline_([&] {
        TimelineConfig timeline{.fps = config.fps, .behaviour = config.behaviour};
        timeline.behaviour.seed = config.behaviour.seed + id;
        return timeline;
      }()),
      encoder_({.fps = static_cast<double>(config.fps)}) {
  const emotion::Model* model = hooks ? hooks->emotionModel() : nullptr;
  if (model) {
    engine_ = std::make_unique<emotion::Engine>(*model, hooks->personality());
    engine_port_ = std::make_unique<EngineEmotion>(*engine_);
    timeline_.attachEmotion(engine_port_.get());
    // The axes EngineEmotion reads arousal and valence from (live_agent.h).
    arousal_axis_ = model->moodIndex("arousal");
    valence_axis_ =
        model->moodIndex("pleasure") >= 0 ? model->moodIndex("pleasure") : model->moodIndex("good_bad");
  } else {
    timeline_.attachEmotion(&affect_);
  }
  state_every_ =
      config.state_period > 0 ? std::max<std::int64_t>(1, std::llround(config.state_period * config.fps)) : 0;
  speech_done_ = [this](SpeechResult result) { startSpeech(std::move(result)); };
  if (script) {
    script_host_ = std::make_unique<ScriptBridge>(*this);
    runner_ = std::make_unique<ScriptRunner>(std::move(script), *script_host_);
  }
}

void Session::replaceScript(std::shared_ptr<const Script> script) {
  if (!runner_ || !script) return;
  script_speaking_ = false;  // replace() drops the old script's queue, and its wait with it
  runner_->replace(std::move(script));
  script_started_ = true;
  dirty_ = true;
}

void Session::scriptError(std::string text) {
  queueText(Json{{"type", "script_error"},
                 {"scene", runner_ ? runner_->scene() : std::string()},
                 {"error", std::move(text)}}
                .dump());
}

Session::~Session() {
  timeline_.attachSpeech(nullptr);
}

std::string Session::welcome() const {
  Json out{{"type", "welcome"},
           {"protocol", kProtocolVersion},
           {"session", id_},
           {"fps", config_.fps},
           {"format", compact_ ? "compact" : "json"}};
  return out.dump();
}

std::string Session::jsonFrame(const face::FapFrame& frame) const {
  Json faps = Json::array();
  Json values = Json::array();
  for (int k = 3; k <= face::kFapCount; ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    if (!frame.mask[i]) continue;
    faps.push_back(k);
    values.push_back(std::round(static_cast<double>(frame.values[i]) * 100.0) / 100.0);
  }
  return Json{{"type", "fap"}, {"frame", timeline_.frameIndex() - 1}, {"faps", faps}, {"values", values}}
      .dump();
}

namespace {

const char* audioName(int format) {
  return format == 0 ? "binary" : format == 1 ? "base64" : "off";
}

Json namedValues(const std::vector<std::string>& names, std::span<const double> values) {
  Json out = Json::object();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    out[names[i]] = std::round(values[i] * 10000.0) / 10000.0;
  }
  return out;
}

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

}  // namespace

std::string Session::state() const {
  Behaviour& behaviour = const_cast<Timeline&>(timeline_).behaviour();
  const LivelinessConfig& live = behaviour.config().liveliness;
  Json liveliness{{"overall", live.overall},
                  {"gaze", behaviour.gazeLiveliness()},
                  {"head", behaviour.headLiveliness()},
                  {"idle", behaviour.idleLiveliness()},
                  {"blink", live.blink}};
  const EmotionPort& port = engine_port_ ? static_cast<const EmotionPort&>(*engine_port_) : affect_;
  Json out{{"type", "state"},
           {"session", id_},
           {"frame", timeline_.frameIndex()},
           {"time", std::round(timeline_.time() * 1000) / 1000},
           {"speaking", timeline_.speaking()},
           {"utterance", playback_ ? Json(playback_->utterance) : Json(nullptr)},
           {"arousal", std::round(port.arousal() * 10000.0) / 10000.0},
           {"valence", std::round(port.valence() * 10000.0) / 10000.0}};
  if (engine_) {
    out["model"] = engine_->model().name;
    out["emotion"] = namedValues(engine_->model().emotion_names, engine_->emotions());
    out["mood"] = namedValues(engine_->model().mood_names, engine_->mood());
  }
  out["liveliness"] = liveliness;
  out["blinks"] = behaviour.blinkCount();
  out["format"] = compact_ ? "compact" : "json";
  out["audio"] = audioName(static_cast<int>(audio_));
  if (runner_) out["script"] = scriptJson(runner_->state());
  return out.dump();
}

// ---- speech playback ----------------------------------------------------------------------------

bool Session::startSpeech(SpeechResult result) {
  if (result.utterance == 0 || result.utterance != pending_utterance_)
    return false;  // interrupted or replaced
  pending_utterance_ = 0;
  if (!result.speech) {
    pending_marks_.clear();
    queueText(
        Json{{"type", "speech_error"}, {"utterance", result.utterance}, {"error", result.error}}.dump());
    return false;
  }
  if (playback_) stopSpeech("replaced");
  auto playback = std::make_unique<Playback>();
  playback->utterance = result.utterance;
  playback->speech = std::move(result.speech);
  const speech::Utterance& utterance = playback->speech->utterance;
  std::vector<float> audio(utterance.pcm.size());
  for (std::size_t i = 0; i < audio.size(); ++i) audio[i] = static_cast<float>(utterance.pcm[i]) / 32768.0f;
  playback->port = std::make_unique<FapSequenceSpeech>(playback->speech->faps, audio, utterance.sample_rate);
  // Emotion marks fire when the speech reaches the word they stand before (as LiveAgent's do);
  // when espeak-ng's words do not line up with the text's, at the same fraction of the audio.
  for (const Mark& mark : pending_marks_) {
    const std::size_t word = wordAt(pending_text_, mark.offset);
    std::int64_t sample = 0;
    if (word < utterance.words.size()) {
      sample = utterance.words[word].start;
    } else if (!pending_text_.empty()) {
      sample = static_cast<std::int64_t>(static_cast<double>(utterance.pcm.size()) *
                                         static_cast<double>(mark.offset) /
                                         static_cast<double>(pending_text_.size()));
    }
    playback->marks.push_back({sample, static_cast<std::size_t>(engine_->model().emotionIndex(mark.name)),
                               static_cast<float>(mark.value)});
  }
  std::stable_sort(
      playback->marks.begin(), playback->marks.end(),
      [](const Playback::TimedMark& a, const Playback::TimedMark& b) { return a.sample < b.sample; });
  pending_marks_.clear();
  playback->start_frame = timeline_.frameIndex();
  playback->start_time = timeline_.time();
  timeline_.attachSpeech(playback->port.get());
  playback_ = std::move(playback);
  queueText(Json{{"type", "speech_start"},
                 {"utterance", playback_->utterance},
                 {"text", pending_text_},
                 {"time", wireTime(playback_->start_time)},
                 {"frame", playback_->start_frame},
                 {"duration", wireTime(utterance.duration())},
                 {"sample_rate", utterance.sample_rate},
                 {"samples", utterance.pcm.size()},
                 {"words", utterance.words.size()},
                 {"synthesis_ms", std::round(result.synthesis_seconds * 10000.0) / 10.0}}
                .dump());
  return true;
}

void Session::queueAudio(std::int64_t end_sample) {
  Playback& playback = *playback_;
  const speech::Utterance& utterance = playback.speech->utterance;
  end_sample = std::min<std::int64_t>(end_sample, static_cast<std::int64_t>(utterance.pcm.size()));
  if (end_sample <= playback.sent_samples) return;
  const std::int64_t first = playback.sent_samples;
  const auto count = static_cast<std::size_t>(end_sample - first);
  playback.sent_samples = end_sample;
  if (audio_ == AudioFormat::kOff) return;
  std::string bytes(kAudioHeaderBytes + 2 * count, '\0');
  bytes[0] = static_cast<char>(0xFF);
  bytes[1] = 'M';
  bytes[2] = 'A';
  bytes[3] = 'U';
  putLe32(bytes, 4, playback.utterance);
  putLe32(bytes, 8, static_cast<std::uint32_t>(first));
  putLe32(bytes, 12, static_cast<std::uint32_t>(utterance.sample_rate));
  for (std::size_t i = 0; i < count; ++i) {
    const auto sample = static_cast<std::uint16_t>(utterance.pcm[static_cast<std::size_t>(first) + i]);
    bytes[kAudioHeaderBytes + 2 * i] = static_cast<char>(sample & 0xFF);
    bytes[kAudioHeaderBytes + 2 * i + 1] = static_cast<char>(sample >> 8);
  }
  if (audio_ == AudioFormat::kBinary) {
    outbox_.push_back({true, std::move(bytes)});
    return;
  }
  queueText(Json{
      {"type", "audio"},
      {"utterance", playback.utterance},
      {"sample", first},
      {"samples", count},
      {"sample_rate", utterance.sample_rate},
      {"time", wireTime(playback.start_time + utterance.seconds(first))},
      {"pcm", base64(reinterpret_cast<const std::uint8_t*>(bytes.data()) + kAudioHeaderBytes, 2 * count)}}
                .dump());
}

void Session::endPending(std::string_view reason) {
  if (pending_utterance_ != 0) {
    pending_marks_.clear();
    queueText(Json{
        {"type", "speech_end"},
        {"utterance", pending_utterance_},
        {"time", wireTime(timeline_.time())},
        {"reason",
         reason}}.dump());
    pending_utterance_ = 0;
  }
}

void Session::stopSpeech(std::string_view reason) {
  endPending(reason);
  if (!playback_) return;
  const double end =
      reason == "done" ? playback_->start_time + playback_->port->duration() : timeline_.time();
  queueText(Json{
      {"type", "speech_end"},
      {"utterance", playback_->utterance},
      {"time", wireTime(end)},
      {"reason",
       reason}}.dump());
  timeline_.attachSpeech(nullptr);
  playback_.reset();
}

const face::FapFrame& Session::tick() {
  const std::int64_t index = timeline_.frameIndex();
  if (runner_) {
    if (!script_started_) {
      script_started_ = true;
      runner_->start();
      dirty_ = true;
    } else if (script_speaking_ && pending_utterance_ == 0 && !playback_) {
      script_speaking_ = false;  // its utterance is over (done, interrupted or failed): run on
      runner_->endWait();
    }
    runner_->advance(1.0 / timeline_.fps());
  }
  if (playback_ && engine_) {
    // Marks due within this frame fire before it is mixed.
    const double rate = playback_->speech->utterance.sample_rate;
    const double frame_end = static_cast<double>(index + 1 - playback_->start_frame) / timeline_.fps();
    const auto due = static_cast<std::int64_t>(std::ceil(frame_end * rate - 1e-6));
    while (playback_->next_mark < playback_->marks.size() &&
           playback_->marks[playback_->next_mark].sample < due) {
      const auto& mark = playback_->marks[playback_->next_mark++];
      impulse(mark.emotion, mark.intensity);
    }
  }
  const face::FapFrame& frame = timeline_.step();
  if (compact_) {
    const auto packet = encoder_.encode(frame);
    outbox_.push_back({true, std::string(packet.begin(), packet.end()), true});
  } else {
    outbox_.push_back({false, jsonFrame(frame), true});
  }
  if (playback_) {
    const speech::Utterance& utterance = playback_->speech->utterance;
    const double rate = utterance.sample_rate;
    const bool finished = !timeline_.speaking();
    // Everything whose sample lies before the end of this frame is due (all of it once finished).
    const double frame_end = static_cast<double>(index + 1 - playback_->start_frame) / timeline_.fps();
    const auto due = finished ? std::numeric_limits<std::int64_t>::max()
                              : static_cast<std::int64_t>(std::ceil(frame_end * rate - 1e-6));
    queueAudio(finished
                   ? due
                   : static_cast<std::int64_t>(std::ceil((frame_end + config_.audio_lead) * rate - 1e-6)));
    const auto& visemes = playback_->speech->plan.phoneme_visemes;
    while (playback_->next_phoneme < utterance.phonemes.size() &&
           utterance.phonemes[playback_->next_phoneme].start < due) {
      const std::size_t p = playback_->next_phoneme++;
      const speech::PhonemeEvent& phoneme = utterance.phonemes[p];
      queueText(Json{{"type", "viseme"},
                     {"utterance", playback_->utterance},
                     {"time", wireTime(playback_->start_time + utterance.seconds(phoneme.start))},
                     {"duration", wireTime(utterance.seconds(phoneme.duration))},
                     {"viseme", p < visemes.size() ? visemes[p] : 0},
                     {"phoneme", phoneme.phoneme}}
                    .dump());
    }
    while (playback_->next_word < utterance.words.size() &&
           utterance.words[playback_->next_word].start < due) {
      const std::size_t w = playback_->next_word++;
      const speech::TextSpan& word = utterance.words[w];
      queueText(Json{{"type", "word"},
                     {"utterance", playback_->utterance},
                     {"index", w},
                     {"text", word.text},
                     {"time", wireTime(playback_->start_time + utterance.seconds(word.start))},
                     {"end", wireTime(playback_->start_time + utterance.seconds(word.end))}}
                    .dump());
    }
    if (finished) stopSpeech("done");
  }
  if (state_every_ > 0 && (index + 1) % state_every_ == 0) queueText(state());
  return frame;
}

void Session::impulse(std::size_t emotion, float intensity) {
  std::vector<float> impulses(engine_->model().emotionCount(), 0.0f);
  impulses[emotion] = intensity;
  emotion::AppraisalEvent event;
  event.impulses = impulses;
  engine_->appraise(event);
  dirty_ = true;
}

std::vector<Mark> Session::emotionMarks(const MarkedText& utterance) const {
  std::vector<Mark> out;
  if (!engine_) return out;
  for (const Mark& mark : utterance.marks) {
    if (mark.kind != Mark::Kind::kEmotion) continue;
    if (engine_->model().emotionIndex(mark.name) < 0) {
      std::string known;
      for (const std::string& name : engine_->model().emotion_names)
        known += (known.empty() ? "" : ", ") + name;
      bad("text", "emotion marks of model " + engine_->model().name + " (" + known + ")", quote(mark.name));
    }
    out.push_back(mark);
  }
  return out;
}

// ---- persistence --------------------------------------------------------------------------------

std::string Session::snapshot() const {
  const LivelinessConfig& live = const_cast<Timeline&>(timeline_).behaviour().config().liveliness;
  Json out{{"mien_session", 1},
           {"session", id_},
           {"fps", config_.fps},
           {"frame", timeline_.frameIndex()},
           {"format", compact_ ? "compact" : "json"},
           {"audio", audioName(static_cast<int>(audio_))},
           {"utterances", last_utterance_},
           {"affect", {{"arousal", affect_.arousal()}, {"valence", affect_.valence()}}},
           {"liveliness", livelinessJson(live)},
           {"goals", goals_}};
  if (engine_) out["emotion"] = Json::parse(emotion::saveState(*engine_));
  if (runner_ && script_started_) out["script"] = scriptJson(runner_->state());
  return out.dump();
}

void Session::restore(std::string_view text, std::string_view source) {
  const std::string where = "agent::Session::restore";
  const auto fail = [&](std::string_view field, std::string_view expected, std::string_view got) {
    throw InputError(errorText(where, std::string(source) + ": " + std::string(field), expected, got));
  };
  const nlohmann::json in = nlohmann::json::parse(text, nullptr, false);
  if (in.is_discarded() || !in.is_object()) fail("snapshot", "a JSON object", "something else");
  const auto need = [&](const char* key) -> const nlohmann::json& {
    if (!in.contains(key)) fail(key, "a value", "nothing");
    return in.at(key);
  };
  if (need("mien_session") != 1) fail("mien_session", "1", need("mien_session").dump());
  if (!need("session").is_number_unsigned() || need("session").get<std::uint64_t>() != id_)
    fail("session", std::to_string(id_), need("session").dump());
  if (!need("fps").is_number_integer() || need("fps").get<int>() != config_.fps)
    fail("fps", std::to_string(config_.fps) + " (the server's rate)", need("fps").dump());
  if (!need("frame").is_number_integer() || need("frame").get<std::int64_t>() < 0)
    fail("frame", "a frame count >= 0", need("frame").dump());
  const std::string format = need("format").is_string() ? need("format").get<std::string>() : "";
  if (format != "compact" && format != "json") fail("format", "compact or json", need("format").dump());
  const std::string audio = need("audio").is_string() ? need("audio").get<std::string>() : "";
  if (audio != "binary" && audio != "base64" && audio != "off")
    fail("audio", "binary, base64 or off", need("audio").dump());
  if (!need("utterances").is_number_unsigned()) fail("utterances", "a count", need("utterances").dump());
  const auto& affect = need("affect");
  if (!affect.is_object() || !affect.value("arousal", nlohmann::json()).is_number() ||
      !affect.value("valence", nlohmann::json()).is_number())
    fail("affect", "{\"arousal\": number, \"valence\": number}", affect.dump());
  LivelinessConfig live;
  const auto& liveliness = need("liveliness");
  try {
    live.overall = liveliness.at("overall").get<double>();
    live.blink = liveliness.at("blink").get<double>();
    for (const char* channel : {"gaze", "head", "idle"}) {
      std::optional<double>& slot = channel[0] == 'g' ? live.gaze : channel[0] == 'h' ? live.head : live.idle;
      const auto& value = liveliness.at(channel);
      if (!value.is_null()) slot = value.get<double>();
    }
  } catch (const nlohmann::json::exception&) {
    fail("liveliness", "overall, gaze, head, idle and blink numbers (gaze, head, idle may be null)",
         liveliness.dump());
  }
  const auto& goals = need("goals");
  if (!goals.is_array()) fail("goals", "an array of names", goals.dump());
  std::vector<std::string> goal_names;
  for (const auto& goal : goals) {
    if (!goal.is_string()) fail("goals", "an array of names", goals.dump());
    goal_names.push_back(goal.get<std::string>());
  }
  if (engine_) {
    if (!in.contains("emotion"))
      fail("emotion", "the emotion state of model " + engine_->model().name, "nothing");
    emotion::loadState(*engine_, in.at("emotion").dump(), std::string(source) + ": emotion");
  }
  // The script position: checked against the running script, and applied, last (restore() of
  // the runner changes nothing when it throws). Without a script it is dropped.
  std::optional<ScriptRunner::State> script_state;
  if (runner_ && in.contains("script")) {
    const auto& script = in.at("script");
    const std::string expected = "{\"scene\": name, \"variables\": {name: text}}";
    if (!script.is_object() || !script.value("scene", nlohmann::json()).is_string() ||
        !script.value("variables", nlohmann::json()).is_object())
      fail("script", expected, script.dump());
    ScriptRunner::State state{script.at("scene").get<std::string>(), {}};
    for (const auto& [name, value] : script.at("variables").items()) {
      if (!value.is_string()) fail("script.variables." + name, "a text value", value.dump());
      state.variables.emplace_back(name, value.get<std::string>());
    }
    script_state = std::move(state);
  }
  if (script_state) {
    runner_->restore(*script_state, source);  // the last check: throws before anything changes
    script_started_ = true;
  }
  // All checked: apply.
  stopSpeech("interrupted");
  timeline_.resumeAt(in.at("frame").get<std::int64_t>());
  compact_ = format == "compact";
  audio_ = audio == "binary"   ? AudioFormat::kBinary
           : audio == "base64" ? AudioFormat::kBase64
                               : AudioFormat::kOff;
  last_utterance_ = in.at("utterances").get<std::uint32_t>();
  affect_.set(affect.at("arousal").get<float>(), affect.at("valence").get<float>());
  timeline_.behaviour().setLiveliness(live);
  goals_ = std::move(goal_names);
  script_speaking_ = false;
  encoder_.forceIntra();
  outbox_.clear();
  dirty_ = false;
}

std::uint32_t Session::speak(const MarkedText& utterance, const std::string& voice) {
  const bool speakable = hooks_ && utterance.text.find_first_not_of(" \t\r\n") != std::string::npos;
  std::vector<Mark> emotion_marks = emotionMarks(utterance);  // validates before anything changes
  for (const Mark& mark : utterance.marks) {
    if (mark.kind == Mark::Kind::kGesture) timeline_.behaviour().trigger(mark.gesture);
  }
  if (!speakable) {  // no speech to time them by: at once
    for (const Mark& mark : emotion_marks)
      impulse(static_cast<std::size_t>(engine_->model().emotionIndex(mark.name)),
              static_cast<float>(mark.value));
    return 0;
  }
  endPending("replaced");  // playback goes on until the new utterance starts
  pending_marks_ = std::move(emotion_marks);
  SpeechRequest request;
  const std::uint32_t number = ++last_utterance_;
  request.session = id_;
  request.utterance = number;
  request.tts.text = utterance.text;
  if (std::optional<std::string> ssml = ssmlWithBreaks(utterance)) {  // pause marks: <break>
    request.tts.text = std::move(*ssml);
    request.tts.ssml = true;
  }
  request.tts.voice = voice;
  request.fps = config_.fps;
  if (engine_) request.expression = hooks_->speakingExpression(*engine_);
  pending_utterance_ = number;
  pending_text_ = utterance.text;
  const bool spoken = hooks_->say(request, speech_done_);
  if (!spoken && pending_utterance_ == number) {
    pending_utterance_ = 0;
    pending_marks_.clear();
  }
  return spoken ? number : 0;
}

// ---- messages -----------------------------------------------------------------------------------

std::string Session::handle(std::string_view message) {
  nlohmann::json id;
  try {
    const nlohmann::json parsed = nlohmann::json::parse(message, nullptr, false);
    if (parsed.is_discarded()) bad("message", "a JSON object", "text that is not JSON");
    if (!parsed.is_object()) bad("message", "a JSON object", describe(parsed));
    if (parsed.contains("id")) id = parsed.at("id");
    const std::string type = text(parsed, "type");
    Json reply{{"type", "ok"}, {"to", type}};
    if (type == "say") {
      onlyKeys(parsed, {"text", "voice"});
      MarkedText utterance;
      try {
        utterance = parseMarks(text(parsed, "text"), "text");
      } catch (const InputError& error) {
        throw BadMessage{error.what()};
      }
      const std::string voice = parsed.contains("voice") ? text(parsed, "voice") : config_.voice;
      const std::uint32_t number = speak(utterance, voice);
      const bool spoken = number != 0;
      Json marks = Json::array();
      for (const Mark& mark : utterance.marks)
        marks.push_back({{"offset", mark.offset}, {"name", mark.name}});
      reply["text"] = utterance.text;
      reply["marks"] = marks;
      reply["speech"] = spoken;  // false without speech hooks or text: marks only
      if (spoken) reply["utterance"] = number;
      dirty_ = true;
    } else if (type == "event") {
      onlyKeys(parsed, {"name", "values", "prospect", "agent", "goal"});
      NamedEvent event{text(parsed, "name"), {}};
      if (parsed.contains("values")) {
        const auto& values = parsed.at("values");
        if (!values.is_object()) bad("values", "an object of numbers", describe(values));
        for (const auto& [key, value] : values.items()) {
          if (!value.is_number()) bad("values." + key, "a number", describe(value));
          event.values.emplace_back(key, value.get<double>());
        }
      }
      const std::string prospect = parsed.contains("prospect") ? text(parsed, "prospect") : "none";
      const std::string agent = parsed.contains("agent") ? text(parsed, "agent") : "none";
      const std::string goal = parsed.contains("goal") ? text(parsed, "goal") : "";
      if (engine_) {
        CompiledAppraisal compiled;
        try {
          compileAppraisal(event, prospect, agent, goal, engine_->model(), goals_, kWhere, compiled);
        } catch (const InputError& error) {
          throw BadMessage{error.what()};
        }
        engine_->appraise(compiled.event);
        dirty_ = true;
      }
      reply["emotion"] = engine_ != nullptr;
      if (runner_) {  // the script sees every event name, appraised or not
        if (!script_started_) {
          script_started_ = true;
          runner_->start();
        }
        reply["triggered"] = runner_->raise(event.name);
        reply["scene"] = runner_->scene();
        dirty_ = true;
      }
    } else if (type == "input") {
      onlyKeys(parsed, {"text"});
      const std::string said = text(parsed, "text");
      if (!runner_) bad("input", "a dialogue script (mien serve --script FILE)", "none loaded");
      if (!script_started_) {
        script_started_ = true;
        runner_->start();
      }
      reply["matched"] = runner_->input(said);
      reply["scene"] = runner_->scene();
      dirty_ = true;
    } else if (type == "set_emotion") {
      onlyKeys(parsed, {"arousal", "valence", "emotions", "mood"});
      if (!engine_) {
        if (parsed.contains("emotions") || parsed.contains("mood"))
          bad(parsed.contains("emotions") ? "emotions" : "mood",
              "arousal and valence only (no emotion model)", "an emotion model setting");
        const double arousal =
            parsed.contains("arousal") ? number(parsed, "arousal", -1, 1) : affect_.arousal();
        const double valence =
            parsed.contains("valence") ? number(parsed, "valence", -1, 1) : affect_.valence();
        affect_.set(static_cast<float>(arousal), static_cast<float>(valence));
      } else {
        const emotion::Model& model = engine_->model();
        emotion::State state = engine_->state();
        const auto setNamed = [&](const char* key, const std::vector<std::string>& names,
                                  const std::vector<double>& low, const std::vector<double>& high,
                                  std::vector<double>& values) {
          if (!parsed.contains(key)) return;
          const auto& object = parsed.at(key);
          if (!object.is_object()) bad(key, "an object of numbers", describe(object));
          for (const auto& [name, value] : object.items()) {
            std::size_t i = 0;
            while (i < names.size() && names[i] != name) ++i;
            if (i == names.size()) {
              std::string known;
              for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
              bad(std::string(key) + "." + name, "one of " + known, quote(name));
            }
            const std::string expected =
                "a number in [" + numberText(low[i]) + ", " + numberText(high[i]) + "]";
            if (!value.is_number()) bad(std::string(key) + "." + name, expected, describe(value));
            const double x = value.get<double>();
            if (!(x >= low[i] && x <= high[i])) bad(std::string(key) + "." + name, expected, value.dump());
            values[i] = x;
          }
        };
        setNamed("emotions", model.emotion_names, model.emotion_low, model.emotion_high, state.emotion);
        setNamed("mood", model.mood_names, model.mood_low, model.mood_high, state.mood);
        for (const auto& [key, axis] :
             {std::pair{"arousal", arousal_axis_}, std::pair{"valence", valence_axis_}}) {
          if (!parsed.contains(key)) continue;
          if (axis < 0) bad(key, "a mood axis for it in model " + model.name, "none");
          const auto a = static_cast<std::size_t>(axis);
          state.mood[a] = std::clamp(number(parsed, key, -1, 1), model.mood_low[a], model.mood_high[a]);
        }
        engine_->restore(state);
      }
      dirty_ = true;
    } else if (type == "set_liveliness") {
      onlyKeys(parsed, {"overall", "gaze", "head", "idle", "blink"});
      LivelinessConfig live = timeline_.behaviour().config().liveliness;
      if (parsed.contains("overall")) live.overall = number(parsed, "overall", 0, 1);
      for (const char* channel : {"gaze", "head", "idle"}) {
        if (!parsed.contains(channel)) continue;
        std::optional<double>& slot = channel[0] == 'g'   ? live.gaze
                                      : channel[0] == 'h' ? live.head
                                                          : live.idle;
        if (parsed.at(channel).is_null()) {
          slot.reset();
        } else {
          slot = number(parsed, channel, 0, 1);
        }
      }
      if (parsed.contains("blink")) live.blink = number(parsed, "blink", 0, 3);
      timeline_.behaviour().setLiveliness(live);
      dirty_ = true;
    } else if (type == "gesture") {
      onlyKeys(parsed, {"name"});
      const std::string name = text(parsed, "name");
      const auto gesture = findGesture(name);
      if (!gesture) bad("name", "a gesture (" + std::string(gestureNames()) + ")", quote(name));
      timeline_.behaviour().trigger(*gesture);
    } else if (type == "interrupt") {
      onlyKeys(parsed, {});
      const std::uint32_t current = playback_ ? playback_->utterance : pending_utterance_;
      reply["utterance"] = current != 0 ? Json(current) : Json(nullptr);
      stopSpeech("interrupted");
    } else if (type == "set_format") {
      onlyKeys(parsed, {"format", "audio"});
      if (parsed.contains("format")) {
        const std::string format = text(parsed, "format");
        if (format != "compact" && format != "json") bad("format", "compact or json", quote(format));
        compact_ = format == "compact";
        encoder_.forceIntra();
      }
      if (parsed.contains("audio")) {
        const std::string audio = text(parsed, "audio");
        if (audio != "binary" && audio != "base64" && audio != "off")
          bad("audio", "binary, base64 or off", quote(audio));
        audio_ = audio == "binary"   ? AudioFormat::kBinary
                 : audio == "base64" ? AudioFormat::kBase64
                                     : AudioFormat::kOff;
      }
      dirty_ = true;
    } else if (type == "get_state") {
      onlyKeys(parsed, {});
      Json state = Json::parse(this->state());
      if (!id.is_null()) state["id"] = id;
      return state.dump();
    } else {
      bad("type",
          "one of say, event, input, set_emotion, set_liveliness, gesture, interrupt, set_format, get_state",
          quote(type));
    }
    if (!id.is_null()) reply["id"] = id;
    return reply.dump();
  } catch (const BadMessage& error) {
    Json reply{{"type", "error"}, {"error", error.text}};
    if (!id.is_null()) reply["id"] = id;
    return reply.dump();
  } catch (const std::exception& error) {
    Json reply{{"type", "error"}, {"error", errorText(kWhere, "message", "a valid message", error.what())}};
    if (!id.is_null()) reply["id"] = id;
    return reply.dump();
  }
}

}  // namespace mien::agent::serve
