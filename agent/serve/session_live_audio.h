// The live audio messages of a session (protocol.md "Live audio"): say_audio, say_audio_chunk,
// say_audio_end, and the binary chunks of Session::handleBinary. Shared by session_messages.cpp
// (the message table) and session_live_audio.cpp (the handlers). Not part of the library's interface.
#pragma once

#include <string_view>

#include "agent/serve/json_fields.h"
#include "agent/serve/session.h"
#include "agent/serve/session_internal.h"

namespace mien::agent::serve {

inline constexpr std::string_view kLiveSampleFormats[] = {"s16le", "f32le"};
inline constexpr JsonField kSayAudio[] = {
    {.name = "sample_rate",
     .type = JsonType::kCount,
     .required = true,
     .min = 8000,
     .max = 192000,
     .expected = "an integer in [8000, 192000] (Hz)"},
    {.name = "channels", .type = JsonType::kCount, .min = 1, .max = 2, .expected = "1 or 2"},
    {.name = "format", .type = JsonType::kString, .choices = kLiveSampleFormats},
    {.name = "text", .type = JsonType::kString},
    {.name = "voice", .type = JsonType::kString},
};
inline constexpr JsonField kSayAudioChunk[] = {
    {.name = "utterance", .type = JsonType::kCount, .required = true},
    {.name = "sample", .type = JsonType::kCount, .required = true},
    {.name = "pcm", .type = JsonType::kString, .required = true},
};
inline constexpr JsonField kSayAudioEnd[] = {
    {.name = "utterance", .type = JsonType::kCount, .required = true}};

struct Session::LiveAudio {
  static void sayAudio(Session& s, const JsonReader& in, detail::Json& reply);
  static void sayAudioChunk(Session& s, const JsonReader& in, detail::Json& reply);
  static void sayAudioEnd(Session& s, const JsonReader& in, detail::Json& reply);
  // The language of a transcript's `voice`, checked with its `text`: words, a language with a
  // phoneme table.
  static std::string transcriptLanguage(const speech::SpeechAssets& assets, const std::string& text,
                                        const std::string& voice);
};

}  // namespace mien::agent::serve
