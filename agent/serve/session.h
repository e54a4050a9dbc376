// One chatbot front-end's session of the `mien serve` protocol, independent of the transport:
// the WebSocket server (server.h) and the stdin/stdout JSON-lines mode both drive it.
// Messages, stream and examples: agent/docs/protocol.md.
//
// A session owns a Timeline (behaviour, layers, clock), a FapStreamEncoder and, when its hooks
// provide an emotion model, an emotion::Engine (emotion/engine.h) that `event`, `set_emotion` and
// the emotion marks of `say` drive and whose expression and mood feed the timeline. Without an
// emotion model, `set_emotion` sets plain arousal and valence (FixedAffect). Speech comes from
// SessionHooks::say (agent/serve/agent_services.h connects speech/ and espeak-ng); the session plays
// the result: mouth FAPs through the timeline, audio chunks, viseme and word events.
//
// With a dialogue script, the session runs a ScriptRunner whose say/event/expression/gesture take
// the same paths as those messages; `input` and `event` messages feed it, and snapshots keep its
// scene and variables.
//
// Everything a session sends besides replies goes through its outbox (outbox()), filled by
// tick(), startSpeech() and handle(); the owner drains it after each call, in order.
//
// Live audio (`say_audio`): the client streams its own speech, lip-synced as it arrives
// (live_audio.h) and played through the timeline like synthesised speech. With a transcript,
// SessionHooks::say renders it (SpeechRequest::transcript_only) and startSpeech() hands the
// rendering to the stream, which aligns the audio to it; the stream sends viseme and word events.
//
// Files: session.cpp (construction, speech playback, the frame), session_messages.cpp (handle():
// one handler per message type over the field descriptions of json_fields.h),
// session_live_audio.cpp (live audio: its messages, handleBinary(), its playback) and
// session_snapshot.cpp (snapshot() and restore()).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agent/emotion_port.h"
#include "agent/fap_stream.h"
#include "agent/live_agent.h"
#include "agent/script.h"
#include "agent/serve/lateness_histogram.h"
#include "agent/serve/live_audio.h"
#include "agent/speech_playback.h"
#include "agent/timeline.h"
#include "emotion/engine.h"
#include "face/arkit.h"
#include "speech/speak.h"
#include "speech/viseme_recognizer.h"

namespace mien::agent::serve {

struct ServeConfig {
  std::string host = "127.0.0.1";               // bind address
  int port = 8765;                              // 0 picks a free port
  std::string token;                            // required from clients when set; must be set off loopback
  int fps = 25;                                 // 25, 30 or 60
  std::size_t max_message_bytes = 64 * 1024;    // larger messages close the connection (1009)
  double max_messages_per_second = 20.0;        // per client, burst of twice that
  std::size_t max_buffered_bytes = 256 * 1024;  // per client; frames are dropped beyond it
  std::size_t max_sessions = 1000;
  std::string voice = "en";             // espeak-ng voice of `say` unless the message names one
  std::string emotion_model = "occ";    // shipped name or YAML file; "none": plain arousal/valence
  std::string personality = "average";  // shipped name or YAML file
  double audio_lead = 0.2;              // seconds of audio sent ahead of the frames
  double state_period = 1.0;            // seconds between pushed `state` messages; 0: none
  std::string state_dir;                // where sessions snapshot their state; empty: nowhere
  std::string state_store;              // redis://HOST:PORT: snapshots in Redis (not with state_dir)
  double snapshot_period = 5.0;         // seconds between snapshots of a session (also on change)
  std::string script;                   // dialogue script every session runs; empty: none
  double max_step_cpu = 0.05;           // CPU seconds of one call into a session; over it: closed
  double stop_grace = 1.0;              // seconds stop() waits for the loop, then exit code 1
  double stall_limit = 10.0;            // seconds one call may hold the loop, then exit code 1; 0: never
  BehaviourConfig behaviour;
  void describe(config::Schema& s);
};

// Plain arousal and valence (-1..1) as an emotion port: what `set_emotion` sets without a model.
class FixedAffect final : public EmotionPort {
 public:
  void advance(double) override {}
  void expression(LayerFrame& out) const override { out.weight = 0.0f; }
  float arousal() const override { return arousal_; }
  float valence() const override { return valence_; }
  void set(float arousal, float valence) {
    arousal_ = arousal;
    valence_ = valence;
  }

 private:
  float arousal_ = 0.0f, valence_ = 0.0f;
};

// One utterance to synthesise.
struct SpeechRequest {
  std::uint64_t session = 0;
  std::uint32_t utterance = 0;  // per session, from 1
  speech::TtsRequest tts;
  speech::ExpressionInput expression;  // the expression it starts under, shaped for articulation
  int fps = 25;
  // A live utterance's transcript (`say_audio` `text`): espeak-ng's rendering alone (the result's
  // speech->utterance: phonemes, words, audio), not animated.
  bool transcript_only = false;
};

// What synthesis gave: the speech (audio, timings, mouth FAPs at the session's rate), or why not.
struct SpeechResult {
  std::uint64_t session = 0;
  std::uint32_t utterance = 0;
  std::shared_ptr<const speech::Speech> speech;  // null when synthesis failed
  std::string error;                             // the error text when it failed
  double synthesis_seconds = 0.0;                // wall time of speech::speak
};
using SpeechDone = std::function<void(SpeechResult)>;

// What `set_format` arkit and oculus stream from (protocol.md "Weight frames"), built once by the
// server and read by every session: the ARKit <-> FAP map, and the MPEG-4 viseme targets (Oculus
// viseme i is MPEG-4 viseme i) over the speech FAPs with their normal equations.
struct WeightMaps {
  // `rows`: the ARKit map (face/arkit.h), its tongue FAPs 43-47 left out (session.cpp says why);
  // `viseme_targets`: MPEG-4 visemes 0-14 as FAPs (FAPU), speech's VisemeConfig::targets().
  WeightMaps(const face::ArkitFapRows& rows,
             std::span<const face::FapValues, face::kOculusVisemeCount> viseme_targets);
  face::ArkitFapMap arkit;
  face::VisemeBlendFit visemes;  // over the targets' speech FAPs only
};

// What a session cannot do alone: synthesis, and the emotion model its engine runs.
class SessionHooks {
 public:
  virtual ~SessionHooks() = default;
  // Starts synthesising `request`. `done` gets the result, later and possibly on another thread
  // (the server posts it to its loop), or before say() returns. Returns false when speech is not
  // available; the client is then told so.
  virtual bool say(const SpeechRequest& request, SpeechDone done) = 0;
  // The model (outliving every session) and personality of each session's emotion engine, or
  // nullptr for no engine.
  virtual const emotion::Model* emotionModel() const { return nullptr; }
  virtual std::span<const double> personality() const { return {}; }
  // What live audio (`say_audio`) is lip-synced with: the speech assets and the audio-only viseme
  // model (speech/viseme_recognizer.h); nullptr for either when the server has none.
  virtual const speech::SpeechAssets* speechAssets() const { return nullptr; }
  virtual const speech::VisemeModel* visemeModel() const { return nullptr; }
  // The expression `engine` shows now, as speech takes it (articulation styles of speech/).
  virtual speech::ExpressionInput speakingExpression(const emotion::Engine& engine) const {
    return speech::expressionFromFaps(engine.expressionFaps());
  }
  // What weight frames are made with; nullptr when the server has no map (set_format arkit and
  // oculus are then refused).
  virtual const WeightMaps* weightMaps() const { return nullptr; }
};

// A message for the client: a text (JSON) or a binary (compact frame, audio chunk) message.
struct Outgoing {
  bool binary = false;
  std::string data;
  bool frame = false;  // a FAP frame: the one kind a slow client may miss
};

class Session {
 public:
  // With a `script`, the session runs its own ScriptRunner on it (protocol.md "Dialogue scripts"),
  // entering the start scene at its first tick unless restore() put it somewhere.
  Session(const ServeConfig& config, std::uint64_t id, SessionHooks* hooks = nullptr,
          std::shared_ptr<const Script> script = nullptr);
  ~Session();

  // Handles one client message (JSON text) and returns the one JSON reply. Never throws.
  std::string handle(std::string_view message);
  // A say_audio stream is open (its audio coming or still playing).
  bool liveAudioOpen() const { return live_ != nullptr; }
  // Ends the open stream's audio as say_audio_end does (the input is over); its mouth plays out.
  void endLiveAudio() {
    if (live_) live_->end();
  }
  // Handles one binary client message (a live audio chunk, protocol.md "Live audio"): an empty
  // string when it was taken, else the JSON error reply. Never throws.
  std::string handleBinary(std::string_view message);
  // Advances one frame; queues the frame (compact, JSON or weights), due audio, viseme, word, speech_end
  // and state messages in the outbox, in that order. Returns the frame.
  const face::FapFrame& tick();
  // Plays a synthesis result from the next frame, if it is the utterance the session waits for
  // (an interrupted or replaced one is dropped). Queues speech_start (or speech_error). Returns
  // true when speech started. Call on the session's thread.
  bool startSpeech(SpeechResult result);
  // Where SessionHooks::say results go; by default straight to startSpeech() (same thread).
  void setSpeechDone(SpeechDone done) { speech_done_ = std::move(done); }

  std::vector<Outgoing>& outbox() { return outbox_; }

  // How frames go out (`set_format`): compact FAP packets, JSON FAP texts, or binary weight frames
  // (ARKit's 52 or Oculus's 15, protocol.md "Weight frames").
  enum class FrameFormat : std::uint8_t { kCompact, kJson, kArkit, kOculus };
  static std::string_view frameFormatName(FrameFormat format);
  bool compact() const { return format_ == FrameFormat::kCompact; }
  FrameFormat frameFormat() const { return format_; }
  std::span<const std::uint8_t> compactFrame(const face::FapFrame& frame) { return encoder_.encode(frame); }
  std::string jsonFrame(const face::FapFrame& frame) const;
  FapStreamEncoder& encoder() { return encoder_; }
  // The first message of a connection: {"type":"welcome", ...}.
  std::string welcome() const;

  std::uint64_t id() const { return id_; }
  Timeline& timeline() { return timeline_; }
  emotion::Engine* engine() { return engine_.get(); }
  std::string state() const;  // the `state` message
  // Frame counts of the connection, the `get_stats` reply (protocol.md "Frame statistics"): the
  // frames tick() made, those the owner did not send (frameNotSent(): a slow client's skipped
  // frames), the frame ticks the owner skipped while the session was open (ticksSkipped():
  // its loop fell behind, no frame was made), and the lateness of the frames it sent on their
  // ticks (frameSentLate(): seconds from the tick's scheduled time to the hand-over), p99 and max.
  std::string stats() const;
  void frameNotSent() { ++frames_not_sent_; }
  void frameSentLate(double seconds) { lateness_.add(seconds); }
  void ticksSkipped(std::uint64_t ticks) { ticks_skipped_ += ticks; }
  // The session's script runner; nullptr without a script.
  const ScriptRunner* script() const { return runner_.get(); }
  // A reloaded script (ScriptWatcher): ScriptRunner::replace. Ignored without a script.
  void replaceScript(std::shared_ptr<const Script> script);

  // Persistence (protocol.md "Persistence"): the session's state as JSON: clock, emotion engine
  // state (emotion/state_json.h), affect, liveliness, formats. restore() takes it back; throws
  // InputError naming `source` and the field.
  std::string snapshot() const;
  void restore(std::string_view json, std::string_view source);
  // True when a message changed the state since the last snapshot (clearDirty() after saving).
  bool dirty() const { return dirty_; }
  void clearDirty() { dirty_ = false; }

 private:
  struct Playback;
  class ScriptBridge;
  struct Messages;   // one handler per client message type (session_messages.cpp)
  struct LiveAudio;  // the live audio messages (session_live_audio.cpp)
  enum class AudioFormat : std::uint8_t { kBinary, kBase64, kOff };
  static AudioFormat audioFormat(std::string_view name);    // "binary", "base64" or "off"
  static FrameFormat frameFormatOf(std::string_view name);  // a name frameFormatName() gives
  void queueWeights(const face::FapFrame& frame);           // the weight frame of `frame`
  void startScript();  // enters the script's start scene unless it has started
  // Starts `utterance` as the `say` message does; returns its number, 0 when nothing is spoken
  // (no speech hooks or no text). Throws (a bad-message error) for an emotion mark the model lacks.
  std::uint32_t speak(const MarkedText& utterance, const std::string& voice);
  void scriptError(std::string text);        // queues {"type":"script_error", ...}
  void stopSpeech(std::string_view reason);  // ends the pending and the playing utterance
  std::uint32_t currentUtterance() const;    // the playing one, else the pending one; 0 for none
  void endPending(std::string_view reason);  // ends the one being synthesised
  void queueText(std::string text) { outbox_.push_back({false, std::move(text)}); }
  void queueAudio(std::int64_t end_sample);
  // The emotion marks of `utterance`, checked against the model (none without an engine).
  std::vector<EmotionCue> emotionMarks(const MarkedText& utterance) const;
  void impulse(std::size_t emotion, float intensity);

  ServeConfig config_;
  std::uint64_t id_;
  SessionHooks* hooks_;
  Timeline timeline_;
  FixedAffect affect_;
  std::unique_ptr<emotion::Engine> engine_;
  std::unique_ptr<EngineEmotion> engine_port_;
  int arousal_axis_ = -1, valence_axis_ = -1;  // mood axes of set_emotion's arousal and valence
  std::vector<std::string> goals_;             // goal names of `event` messages -> prospect ids
  FapStreamEncoder encoder_;
  FrameFormat format_ = FrameFormat::kCompact;
  // Weight frames: the solver's state, this frame's weights, and the message's bytes (sized once).
  face::ArkitSolveState arkit_state_;
  face::ArkitWeights arkit_weights_{};
  std::array<float, face::kOculusVisemeCount> oculus_weights_{};
  AudioFormat audio_ = AudioFormat::kBinary;
  std::uint32_t last_utterance_ = 0;     // the last one asked for
  std::uint32_t pending_utterance_ = 0;  // being synthesised; 0 for none
  std::string pending_text_;
  std::vector<EmotionCue> pending_marks_;  // emotion marks of the pending utterance
  std::unique_ptr<Playback> playback_;
  std::unique_ptr<LiveAudioSpeech> live_;  // a say_audio stream; plays once startable
  bool live_playing_ = false;
  double live_start_time_ = 0.0;  // seconds, session clock: the frame that shows sample 0
  std::string live_text_;         // its transcript; empty: none
  void liveBeforeFrame();         // starts the live stream once it has its lookahead; its expression
  void liveAfterFrame();          // its viseme and word events; ends it once played out
  void stopLive(std::string_view reason);
  void liveTranscript(SpeechResult result);  // the open stream's transcript rendered (or not)
  SpeechDone speech_done_;
  std::vector<Outgoing> outbox_;
  std::int64_t state_every_ = 0;  // frames between pushed states; 0: none
  std::unique_ptr<ScriptBridge> script_host_;
  std::unique_ptr<ScriptRunner> runner_;
  bool script_started_ = false;
  bool script_speaking_ = false;  // the runner waits for an utterance it started
  bool dirty_ = false;
  std::uint64_t frames_made_ = 0, frames_not_sent_ = 0, ticks_skipped_ = 0;
  LatenessHistogram lateness_;
};

// Checks what a script asks of the emotion model of `mien serve` sessions: emotion marks of
// `say`, `expression` names and `event` values. Throws InputError with the reaction's
// file:line:column. Nothing to check without a model.
void checkScriptForModel(const Script& script, const emotion::Model* model);

// The binary audio chunk header (protocol.md "Audio chunks"): 16 bytes, then mono 16-bit PCM.
inline constexpr std::size_t kAudioHeaderBytes = 16;
// The binary weight frame header (protocol.md "Weight frames"): 12 bytes, then the weights as
// 32-bit little-endian floats.
inline constexpr std::size_t kWeightHeaderBytes = 12;

}  // namespace mien::agent::serve
