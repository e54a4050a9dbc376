// What the files of Session share (session.cpp: playback and the frame; session_messages.cpp:
// the client messages; session_snapshot.cpp: persistence). Not part of the library's interface.
#pragma once

#include <cmath>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "agent/script.h"
#include "config/error.h"

namespace mien::agent::serve::detail {

using Json = nlohmann::ordered_json;

inline constexpr std::string_view kHandleWhere = "agent::Session::handle";

// A bad message: becomes {"type":"error", ...} (protocol.md "Client messages", errors).
struct BadMessage {
  std::string text;
};

[[noreturn]] inline void bad(std::string_view what, std::string_view expected, std::string_view got) {
  throw BadMessage{errorText(kHandleWhere, what, expected, got)};
}

// Seconds on the session clock, rounded to 0.1 ms for the wire.
inline double wireTime(double seconds) {
  return std::round(seconds * 10000.0) / 10000.0;
}

// The `audio` setting's name on the wire (Session::AudioFormat order).
inline const char* audioName(int format) {
  return format == 0 ? "binary" : format == 1 ? "base64" : "off";
}

inline Json scriptJson(const ScriptRunner::State& state) {
  Json variables = Json::object();
  for (const auto& [name, value] : state.variables) variables[name] = value;
  return {{"scene", state.scene}, {"variables", variables}};
}

}  // namespace mien::agent::serve::detail
