// Reading the JSON documents mien takes in (timings, the mouth PCA and viseme models, FDP sidecars,
// landmark lists) with one wording of errors: `SOURCE: where(): path, expected X but got Y`.
//
// Hostile documents: nesting is bounded (kMaxJsonNesting) while parsing, so that nothing later
// recurses through a deep document; a number out of double range is named with its path; error
// messages show a value with shown(), never a whole dumped subtree. A key repeated in an object is
// an error naming its path (RFC 8259 §4: names should be unique; nlohmann::json would keep the
// last without a word).
#pragma once

#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/error.h"

namespace mien {

inline constexpr int kMaxJsonNesting = 64;

// `value` for an error message: a scalar as JSON (strings shortened by quote()), an array or an
// object by its type.
inline std::string shown(const nlohmann::json& value) {
  if (value.is_string()) return quote(value.get_ref<const std::string&>());
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return value.dump();
}

struct JsonInput {
  std::string_view source;  // file name (or "<text>")
  std::string_view where;   // e.g. "speech::readTimings"

  InputError error(const std::string& path, std::string_view expected, std::string_view got) const {
    return InputError(std::string(source) + ": " + errorText(where, path, expected, got));
  }
  // `value` as a finite number in [lo, hi]; anything else (a string, null, out of range) is an error
  // naming `path`: `SOURCE: where(): path, expected a number in [lo, hi] but got "1"`.
  double number(const nlohmann::json& value, const std::string& path, double lo, double hi) const {
    const double number = value.is_number() ? value.get<double>() : 0.0;
    if (!value.is_number() || !(number >= lo && number <= hi))
      throw error(path, "a number in [" + numberText(lo) + ", " + numberText(hi) + "]", shown(value));
    return number;
  }
  // Parses `text`; a syntax error or ill-formed UTF-8 names its byte offset, nesting deeper than
  // kMaxJsonNesting and a number out of range name their path.
  nlohmann::json parse(std::string_view text) const {
    nlohmann::json document;
    Sax sax(document);
    nlohmann::json::sax_parse(text, &sax, nlohmann::json::input_format_t::json, true, false);
    if (sax.too_deep) {
      throw error(sax.path(), "arrays and objects at most " + std::to_string(kMaxJsonNesting) + " deep",
                  "deeper");
    }
    if (sax.overflow)
      throw error(sax.path(), "a number within the range of a double", quote(sax.failed_token));
    if (sax.duplicate)
      throw error(sax.path(), "unique keys in an object", "a second " + quote(sax.levels.back().key));
    if (sax.failed) {
      const bool utf8 = sax.message.find("UTF-8") != std::string::npos;
      throw error(
          "the document", utf8 ? "JSON in UTF-8" : "JSON",
          (utf8 ? "ill-formed UTF-8 at byte " : "a syntax error at byte ") + std::to_string(sax.byte));
    }
    return document;
  }

 private:
  // Builds the document through nlohmann's own DOM builder, and keeps the path to the current
  // value (e.g. phonemes[3].start) for errors.
  struct Sax {
    using json = nlohmann::json;
    explicit Sax(json& document) : dom(document, false) {}

    struct Level {
      bool array;
      std::size_t index;
      std::string key;
      std::unordered_set<std::string> keys;  // of an object, so far
    };
    nlohmann::detail::json_sax_dom_parser<json> dom;
    std::vector<Level> levels;
    bool too_deep = false, overflow = false, failed = false, duplicate = false;
    std::size_t byte = 0;
    std::string message, failed_token;

    std::string path() const {
      std::string out;
      for (const Level& level : levels) {
        if (level.array) {
          out += "[" + std::to_string(level.index == 0 ? 0 : level.index - 1) + "]";
        } else if (!level.key.empty()) {
          out += (out.empty() ? "" : ".") + level.key;
        }
      }
      return out.empty() ? "the document" : out;
    }
    void value() {
      if (!levels.empty() && levels.back().array) ++levels.back().index;
    }
    bool open(bool array) {
      value();
      if (static_cast<int>(levels.size()) >= kMaxJsonNesting) {
        too_deep = true;
        return false;
      }
      levels.push_back({array, 0, {}, {}});
      return true;
    }

    bool null() { return value(), dom.null(); }
    bool boolean(bool b) { return value(), dom.boolean(b); }
    bool number_integer(json::number_integer_t n) { return value(), dom.number_integer(n); }
    bool number_unsigned(json::number_unsigned_t n) { return value(), dom.number_unsigned(n); }
    bool number_float(json::number_float_t n, const json::string_t& s) {
      return value(), dom.number_float(n, s);
    }
    bool string(json::string_t& s) { return value(), dom.string(s); }
    bool binary(json::binary_t& b) { return value(), dom.binary(b); }
    bool start_object(std::size_t n) { return open(false) && dom.start_object(n); }
    bool key(json::string_t& k) {
      levels.back().key = k;
      if (!levels.back().keys.insert(k).second) {
        duplicate = true;
        return false;
      }
      return dom.key(k);
    }
    bool end_object() {
      levels.pop_back();
      return dom.end_object();
    }
    bool start_array(std::size_t n) { return open(true) && dom.start_array(n); }
    bool end_array() {
      levels.pop_back();
      return dom.end_array();
    }
    bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) {
      failed = true;
      byte = position;
      message = e.what();
      failed_token = token;
      overflow = e.id == 406;
      if (overflow) value();
      return false;
    }
  };
};

}  // namespace mien
