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
  text.append(token.substr(0, length));
  if (token.size() > kMax) text.append("...");
  return text.append("\"");
}

}  // namespace mien
