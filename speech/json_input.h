// Reading the JSON documents speech/ takes in (timings, the mouth PCA model) with one wording of
// errors: `SOURCE: where(): path, expected X but got Y`.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "config/error.h"

namespace mien::speech {

struct JsonInput {
  std::string_view source;  // file name (or "<text>")
  std::string_view where;   // e.g. "speech::readTimings"

  InputError error(const std::string& path, std::string_view expected, std::string_view got) const {
    return InputError(std::string(source) + ": " + errorText(where, path, expected, got));
  }
  // Parses `text`; a syntax error or ill-formed UTF-8 names its byte offset.
  nlohmann::json parse(std::string_view text) const {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& parse_error) {
      const bool utf8 = std::string_view(parse_error.what()).find("UTF-8") != std::string_view::npos;
      throw error("the document", utf8 ? "JSON in UTF-8" : "JSON",
                  (utf8 ? "ill-formed UTF-8 at byte " : "a syntax error at byte ") + std::to_string(parse_error.byte));
    }
  }
};

}  // namespace mien::speech
