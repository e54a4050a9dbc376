// Live audio of a session (protocol.md "Live audio"): a client streams PCM, the session lip-syncs
// it as it arrives (LiveAudioSpeech over speech::StreamingLipSync) and plays it through its
// timeline with the same expression and legibility rules as espeak-ng speech.
#include "agent/serve/session_live_audio.h"

#include "agent/serve/live_audio.h"

#include <algorithm>
#include <cctype>

namespace mien::agent::serve {

using detail::bad;
using detail::BadMessage;
using detail::Json;
using detail::wireTime;

namespace {

constexpr double kMaxLiveSeconds = 600;  // longest say_audio stream

}  // namespace

void Session::LiveAudio::sayAudio(Session& s, const JsonReader& in, Json& reply) {
  LiveAudioFormat format;
  format.sample_rate = static_cast<int>(in.number("sample_rate"));
  format.channels = static_cast<int>(in.number("channels", 1));
  format.float32 = in.text("format", "s16le") == "f32le";
  const nlohmann::json* text = in.get("text");
  const nlohmann::json* voice = in.get("voice");
  const speech::SpeechAssets* assets = s.hooks_ ? s.hooks_->speechAssets() : nullptr;
  const speech::VisemeModel* model = s.hooks_ ? s.hooks_->visemeModel() : nullptr;
  if (!assets || !model) bad("say_audio", "a server with speech (its assets and viseme model)", "none");
  if (voice && !text) bad("voice", "a voice only with a text (the transcript's language)", in.got(*voice));
  SpeechRequest request;
  std::string language;
  if (text) {
    request.tts.text = in.text("text");
    request.tts.voice = in.text("voice", s.config_.voice);
    language = transcriptLanguage(*assets, request.tts.text, request.tts.voice);
  }
  s.stopSpeech("replaced");
  const std::uint32_t number = ++s.last_utterance_;
  s.live_ = std::make_unique<LiveAudioSpeech>(number, format, *assets, *model, kMaxLiveSeconds, language);
  s.live_playing_ = false;
  s.live_text_ = request.tts.text;
  reply["utterance"] = number;
  reply["lag"] = wireTime(s.live_->lag());
  s.dirty_ = true;
  if (!text) return;
  // The rendering comes back through startSpeech(), as a `say`'s synthesis does.
  request.session = s.id_;
  request.utterance = number;
  request.fps = s.config_.fps;
  request.transcript_only = true;
  if (!s.hooks_->say(request, s.speech_done_)) {
    s.live_.reset();
    bad("text", "a server with speech synthesis (to render the transcript)", "none");
  }
}

std::string Session::LiveAudio::transcriptLanguage(const speech::SpeechAssets& assets,
                                                   const std::string& text, const std::string& voice) {
  // A word has a letter or a digit (any byte of a multi-byte UTF-8 character counts as one).
  const bool words = std::any_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) >= 0x80;
  });
  if (!words) bad("text", "the words the audio says (or no text)", quote(text));
  const std::string language = speech::languageOfVoice(voice);
  const bool spoken =
      std::any_of(assets.tables.begin(), assets.tables.end(),
                  [&](const speech::PhonemeTable& table) { return table.language == language; });
  if (!spoken) {
    std::string languages;
    for (const speech::PhonemeTable& table : assets.tables)
      languages += (languages.empty() ? "" : ", ") + table.language;
    bad("voice", "a voice of a language with a phoneme table: " + languages, quote(voice));
  }
  return language;
}

void Session::liveTranscript(SpeechResult result) {
  std::string error = result.error;
  if (result.speech) {
    try {
      live_->setTranscript(result.speech->utterance);
    } catch (const InputError& refused) {
      error = refused.what();
    }
  }
  if (error.empty()) return;
  // As a `say` whose synthesis fails: the utterance ends with its speech_error.
  queueText(Json{{"type", "speech_error"}, {"utterance", live_->utterance()}, {"error", error}}.dump());
  live_.reset();
  live_playing_ = false;
}

void Session::LiveAudio::sayAudioChunk(Session& s, const JsonReader& in, Json&) {
  const auto utterance = static_cast<std::uint32_t>(in.number("utterance"));
  const auto sample = static_cast<std::int64_t>(in.number("sample"));
  const std::string text = in.text("pcm");
  if (!s.live_) bad("say_audio_chunk utterance", "an open say_audio", std::to_string(utterance));
  std::string bytes;
  std::size_t bad_at = 0;
  if (!decodeBase64(text, bytes, bad_at)) {
    bad("say_audio_chunk pcm", "base64 (RFC 4648, padded)",
        bad_at < text.size() ? "character " + quote(text.substr(bad_at, 1)) + " at " + std::to_string(bad_at)
                             : std::to_string(text.size()) + " characters, not a multiple of 4");
  }
  if (auto error = s.live_->chunk(utterance, sample, bytes, "say_audio_chunk")) throw BadMessage{*error};
}

void Session::LiveAudio::sayAudioEnd(Session& s, const JsonReader& in, Json& reply) {
  const auto utterance = static_cast<std::uint32_t>(in.number("utterance"));
  if (!s.live_ || s.live_->utterance() != utterance || s.live_->ended()) {
    bad("say_audio_end utterance",
        s.live_ && !s.live_->ended() ? std::to_string(s.live_->utterance()) + " (the open say_audio)"
                                     : std::string("an open say_audio"),
        std::to_string(utterance));
  }
  s.live_->end();
  reply["samples"] = s.live_->stream().samples();
}

std::string Session::handleBinary(std::string_view message) {
  std::optional<std::string> error;
  if (message.size() >= 4 &&
      message.substr(0, 4) == std::string_view("\xFF"
                                               "MAI",
                                               4) &&
      !live_) {
    error = errorText(detail::kHandleWhere, "audio chunk utterance", "an open say_audio", "none");
  } else if (!live_) {
    error = errorText(detail::kHandleWhere, "message", "a JSON text message or an audio chunk of say_audio",
                      "a binary message");
  } else {
    try {
      error = live_->binaryChunk(message);
    } catch (const std::exception& e) {
      error = errorText(detail::kHandleWhere, "audio chunk", "a valid chunk", e.what());
    }
  }
  if (!error) return {};
  return Json{{"type", "error"}, {"error", *error}}.dump();
}

void Session::liveBeforeFrame() {
  if (!live_) return;
  if (engine_ && hooks_) live_->setExpression(hooks_->speakingExpression(*engine_));
  if (live_playing_) return;
  if (live_->ended() && live_->stream().samples() == 0) {  // nothing to play
    stopLive("done");
    return;
  }
  if (!live_->startable()) return;
  live_playing_ = true;
  timeline_.attachSpeech(live_.get());
  live_start_time_ = timeline_.time();
  Json start{{"type", "speech_start"},
             {"utterance", live_->utterance()},
             {"live", true},
             {"time", wireTime(live_start_time_)},
             {"frame", timeline_.frameIndex()},
             {"sample_rate", live_->format().sample_rate},
             {"lag", wireTime(live_->lag())}};
  if (live_->stream().transcribed()) {
    start["text"] = live_text_;
    start["words"] = live_->words();
  }
  queueText(start.dump());
}

void Session::liveAfterFrame() {
  if (!live_ || !live_playing_) return;
  const bool done = !timeline_.speaking();
  for (const LiveAudioEvent& event : live_->takeEvents(done)) {
    if (event.word) {
      queueText(Json{{"type", "word"},
                     {"utterance", live_->utterance()},
                     {"index", event.index},
                     {"text", event.name},
                     {"time", wireTime(live_start_time_ + event.start)},
                     {"end", wireTime(live_start_time_ + event.end)}}
                    .dump());
    } else {
      queueText(Json{{"type", "viseme"},
                     {"utterance", live_->utterance()},
                     {"time", wireTime(live_start_time_ + event.start)},
                     {"duration", wireTime(event.end - event.start)},
                     {"viseme", event.viseme},
                     {"phoneme", event.name}}
                    .dump());
    }
  }
  if (done) stopLive("done");
}

void Session::stopLive(std::string_view reason) {
  if (!live_) return;
  const double end =
      reason == "done" && live_playing_ ? live_start_time_ + live_->duration() : timeline_.time();
  queueText(Json{
      {"type", "speech_end"}, {"utterance", live_->utterance()}, {"time", wireTime(end)}, {"reason", reason}}
                .dump());
  if (live_playing_) timeline_.attachSpeech(nullptr);
  live_playing_ = false;
  live_.reset();
}

}  // namespace mien::agent::serve
