#include "config/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mien {

std::string errorText(std::string_view where, std::string_view what, std::string_view expected,
                      std::string_view got) {
  std::string text;
  text.reserve(where.size() + what.size() + expected.size() + got.size() + 24);
  text.append(where).append("(): ").append(what).append(", expected ").append(expected);
  text.append(" but got ").append(got);
  return text;
}

std::string errorText(std::string_view where, std::string_view what) {
  return std::string(where).append("(): ").append(what);
}

std::string placeText(std::string_view file, int line, int column, std::string_view message) {
  std::string text(file);
  text.append(":").append(std::to_string(line));
  if (column > 0) text.append(":").append(std::to_string(column));
  return text.append(": ").append(message);
}

std::string numberText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  int length = 0;
  for (int digits = 6; digits <= 17; ++digits) {
    length = std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return std::string(buffer, static_cast<std::size_t>(length > 0 ? length : 0));
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string text = "\"";
  std::size_t length = std::min(token.size(), kMax);
  // Shortened at a character boundary: never inside a UTF-8 sequence (continuation bytes 10xxxxxx).
  if (length < token.size()) {
    while (length > 0 && (static_cast<unsigned char>(token[length]) & 0xC0) == 0x80) --length;
  }
  // Control characters escaped (\n, \t, \r, \xNN): an error is one line.
  for (const char c : token.substr(0, length)) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      text.append("\\n");
    } else if (c == '\t') {
      text.append("\\t");
    } else if (c == '\r') {
      text.append("\\r");
    } else if (byte < 0x20 || byte == 0x7F) {
      constexpr char kHex[] = "0123456789abcdef";
      text.append("\\x").push_back(kHex[byte >> 4]);
      text.push_back(kHex[byte & 15]);
    } else {
      text.push_back(c);
    }
  }
  if (token.size() > kMax) text.append("...");
  return text.append("\"");
}

bool validUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (lead < 0x80) {
      ++i;
      continue;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) lo = 0xA0;  // overlong
      if (lead == 0xED) hi = 0x9F;  // surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) lo = 0x90;  // overlong
      if (lead == 0xF4) hi = 0x8F;  // past U+10FFFF
    } else {
      return false;
    }
    if (i + length > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return false;
    for (std::size_t k = 2; k < length; ++k)
      if ((byte(i + k) & 0xC0) != 0x80) return false;
    i += length;
  }
  return true;
}

}  // namespace mien
