#include "agent/serve/session.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include <nlohmann/json.hpp>

#include "agent/serve/session_internal.h"
#include "config/error.h"
#include "speech/speech_config.h"

namespace mien::agent::serve {

using detail::bad;
using detail::BadMessage;
using detail::Json;
using detail::wireTime;

namespace {

constexpr int kProtocolVersion = 1;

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

}  // namespace

// What the session plays: one synthesised utterance (its mouth track and emotion marks in
// SpeechPlayback) and how far its audio and events have gone.
struct Session::Playback {
  std::uint32_t utterance = 0;
  std::shared_ptr<const speech::Speech> speech;
  std::optional<SpeechPlayback> play;
  double start_time = 0.0;  // seconds, session clock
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
  s.field("state_store", state_store,
          "redis://HOST:PORT: sessions snapshot their state in that Redis server, shared by every instance "
          "that names it, instead of state_dir; empty: none.");
  s.field("snapshot_period", snapshot_period,
          "Seconds between snapshots of a session (and after each change).", {.min = 0.1, .max = 3600.0});
  s.field("script", script,
          "Dialogue script every session runs (agent/docs/dialogue-scripts.md), reloaded when it changes; "
          "empty: none.");
  s.field("max_step_cpu", max_step_cpu,
          "CPU seconds one call into a session (a message, a frame) may take; a session over it is told so "
          "and closed (1011), so that it cannot delay the other sessions' frames again.",
          {.min = 0.001, .max = 60.0});
  s.field(
      "stop_grace", stop_grace,
      "Seconds a stop (SIGINT, SIGTERM) waits for the server loop; past them the process exits with code 1.",
      {.min = 0.1, .max = 60.0});
  s.field("stall_limit", stall_limit,
          "Seconds one call into a session may hold the server loop; past them the process exits with code 1 "
          "(a restarted server resumes the sessions from their snapshots); 0: wait forever.",
          {.min = 0.0, .max = 3600.0});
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
           {"format", frameFormatName(format_)}};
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

constexpr std::string_view kFrameFormatNames[] = {"compact", "json", "arkit", "oculus"};

}  // namespace

std::string_view Session::frameFormatName(FrameFormat format) {
  return kFrameFormatNames[static_cast<std::size_t>(format)];
}

Session::FrameFormat Session::frameFormatOf(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kFrameFormatNames); ++i)
    if (kFrameFormatNames[i] == name) return static_cast<FrameFormat>(i);
  return FrameFormat::kCompact;
}

namespace {

// The ICT scans lower the tongue in the mouth as the jaw opens (jawOpen's row: raise_tongue_tip
// -593 MNS relative to the jaw, open_jaw 1391), while mien's speech leaves the tongue FAPs near 0:
// with them in the solve, every spoken frame's still tongue would read as a closed jaw.
face::ArkitFapRows withoutTongue(face::ArkitFapRows rows) {
  for (face::FapValues& row : rows)
    for (int k = 43; k <= 47; ++k) row[static_cast<std::size_t>(k - 1)] = 0.0f;
  return rows;
}

// The viseme targets restricted to the speech FAPs: a viseme says nothing of the brows or the head.
std::array<face::FapValues, face::kOculusVisemeCount> speechVisemes(
    std::span<const face::FapValues, face::kOculusVisemeCount> viseme_targets) {
  std::array<face::FapValues, face::kOculusVisemeCount> visemes{};
  for (std::size_t v = 0; v < face::kOculusVisemeCount; ++v)
    for (int k : speech::speechFaps())
      visemes[v][static_cast<std::size_t>(k - 1)] = viseme_targets[v][static_cast<std::size_t>(k - 1)];
  return visemes;
}

}  // namespace

WeightMaps::WeightMaps(const face::ArkitFapRows& rows,
                       std::span<const face::FapValues, face::kOculusVisemeCount> viseme_targets)
    : arkit(withoutTongue(rows)), visemes(speechVisemes(viseme_targets)) {}

// A frame as weights. ARKit: the bounded least-squares solve of face/arkit.h, warm-started from the
// session's last frame. Oculus (viseme i is MPEG-4 viseme i): the visemes o_1..o_14 in [0, 1] whose
// targets come closest to the frame's mouth over the speech FAPs (face::VisemeBlendFit,
// warm-started), and sil the rest: 1 - the sum of the others, at least 0. No allocation but the message's one
// string.
void Session::queueWeights(const face::FapFrame& frame) {
  const WeightMaps& maps = *hooks_->weightMaps();
  std::span<const float> weights = arkit_weights_;
  char kind = 'A';
  if (format_ == FrameFormat::kArkit) {
    maps.arkit.fapsToWeights(frame.values, arkit_weights_, arkit_state_);
  } else {
    kind = 'O';
    maps.visemes.solve(frame.values, oculus_weights_);
    float spoken = 0;
    for (std::size_t a = 1; a < face::kOculusVisemeCount; ++a) spoken += oculus_weights_[a];
    oculus_weights_[0] = std::max(0.0f, 1.0f - spoken);
    weights = oculus_weights_;
  }
  std::string bytes(kWeightHeaderBytes + 4 * weights.size(), '\0');
  bytes[0] = static_cast<char>(0xFF);
  bytes[1] = 'M';
  bytes[2] = 'W';
  bytes[3] = kind;
  putLe32(bytes, 4, static_cast<std::uint32_t>(timeline_.frameIndex() - 1));
  putLe32(bytes, 8, static_cast<std::uint32_t>(weights.size()));
  for (std::size_t i = 0; i < weights.size(); ++i) {
    std::uint32_t word = 0;
    std::memcpy(&word, &weights[i], 4);
    putLe32(bytes, kWeightHeaderBytes + 4 * i, word);
  }
  outbox_.push_back({true, std::move(bytes), true});
}

namespace {

Json namedValues(const std::vector<std::string>& names, std::span<const double> values) {
  Json out = Json::object();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    out[names[i]] = std::round(values[i] * 10000.0) / 10000.0;
  }
  return out;
}

}  // namespace

std::string Session::stats() const {
  return Json{{"type", "stats"},
              {"session", id_},
              {"frames", frames_made_},
              {"frames_sent", frames_made_ - frames_not_sent_},
              {"dropped_frames", frames_not_sent_ + ticks_skipped_},
              {"ticks_skipped", ticks_skipped_},
              {"lateness_p99_ms", std::round(lateness_.quantile(0.99) * 1e4) / 10.0},
              {"lateness_max_ms", std::round(lateness_.max() * 1e4) / 10.0}}
      .dump();
}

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
           {"utterance", live_       ? Json(live_->utterance())
                         : playback_ ? Json(playback_->utterance)
                                     : Json(nullptr)},
           {"arousal", std::round(port.arousal() * 10000.0) / 10000.0},
           {"valence", std::round(port.valence() * 10000.0) / 10000.0}};
  if (engine_) {
    out["model"] = engine_->model().name;
    out["emotion"] = namedValues(engine_->model().emotion_names, engine_->emotions());
    out["mood"] = namedValues(engine_->model().mood_names, engine_->mood());
  }
  out["liveliness"] = liveliness;
  out["blinks"] = behaviour.blinkCount();
  out["format"] = frameFormatName(format_);
  out["audio"] = detail::audioName(static_cast<int>(audio_));
  if (runner_) out["script"] = detail::scriptJson(runner_->state());
  return out.dump();
}

// ---- speech playback ----------------------------------------------------------------------------

bool Session::startSpeech(SpeechResult result) {
  if (live_ && live_->awaitsTranscript() && result.utterance == live_->utterance()) {
    liveTranscript(std::move(result));
    return false;
  }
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
  stopLive("replaced");
  auto playback = std::make_unique<Playback>();
  playback->utterance = result.utterance;
  playback->speech = std::move(result.speech);
  const speech::Utterance& utterance = playback->speech->utterance;
  // Emotion marks fire when the speech reaches the word they stand before, by the same rule as
  // LiveAgent's (speech_playback.h).
  playback->play.emplace(*playback->speech, pending_text_, pending_marks_, timeline_.fps(),
                         timeline_.frameIndex());
  pending_marks_.clear();
  playback->start_time = timeline_.time();
  timeline_.attachSpeech(&playback->play->port());
  playback_ = std::move(playback);
  queueText(Json{{"type", "speech_start"},
                 {"utterance", playback_->utterance},
                 {"text", pending_text_},
                 {"time", wireTime(playback_->start_time)},
                 {"frame", playback_->play->startFrame()},
                 {"duration", wireTime(utterance.duration())},
                 {"sample_rate", utterance.sample_rate},
                 {"samples", utterance.pcm.size()},
                 {"words", utterance.words.size()},
                 {"synthesis_ms", std::round(result.synthesis_seconds * 10000.0) / 10.0}}
                .dump());
  return true;
}

std::uint32_t Session::currentUtterance() const {
  if (live_) return live_->utterance();
  return playback_ ? playback_->utterance : pending_utterance_;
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
  stopLive(reason);
  if (!playback_) return;
  const double end =
      reason == "done" ? playback_->start_time + playback_->play->duration() : timeline_.time();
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
  if (playback_ && engine_) {  // marks due at this frame fire before it is mixed
    playback_->play->fireDue(index,
                             [this](std::size_t emotion, float intensity) { impulse(emotion, intensity); });
  }
  liveBeforeFrame();
  const face::FapFrame& frame = timeline_.step();
  ++frames_made_;
  if (format_ == FrameFormat::kCompact) {
    const auto packet = encoder_.encode(frame);
    outbox_.push_back({true, std::string(packet.begin(), packet.end()), true});
  } else if (format_ == FrameFormat::kJson) {
    outbox_.push_back({false, jsonFrame(frame), true});
  } else {
    queueWeights(frame);
  }
  liveAfterFrame();
  if (playback_) {
    const speech::Utterance& utterance = playback_->speech->utterance;
    const double rate = utterance.sample_rate;
    const bool finished = !timeline_.speaking();
    // Everything whose sample lies before the end of this frame is due (all of it once finished).
    const double frame_end = static_cast<double>(index + 1 - playback_->play->startFrame()) / timeline_.fps();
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

std::vector<EmotionCue> Session::emotionMarks(const MarkedText& utterance) const {
  std::vector<EmotionCue> out;
  if (!engine_) return out;
  for (const Mark& mark : utterance.marks) {
    if (mark.kind != Mark::Kind::kEmotion) continue;
    const int emotion = engine_->model().emotionIndex(mark.name);
    if (emotion < 0) {
      std::string known;
      for (const std::string& name : engine_->model().emotion_names)
        known += (known.empty() ? "" : ", ") + name;
      bad("text", "emotion marks of model " + engine_->model().name + " (" + known + ")", quote(mark.name));
    }
    out.push_back({mark.offset, static_cast<std::size_t>(emotion), static_cast<float>(mark.value)});
  }
  return out;
}

std::uint32_t Session::speak(const MarkedText& utterance, const std::string& voice) {
  const bool speakable = hooks_ && utterance.text.find_first_not_of(" \t\r\n") != std::string::npos;
  std::vector<EmotionCue> emotion_marks = emotionMarks(utterance);  // validates before anything changes
  for (const Mark& mark : utterance.marks) {
    if (mark.kind == Mark::Kind::kGesture) timeline_.behaviour().trigger(mark.gesture);
  }
  if (!speakable) {  // no speech to time them by: at once
    for (const EmotionCue& cue : emotion_marks) impulse(cue.emotion, cue.intensity);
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

}  // namespace mien::agent::serve
