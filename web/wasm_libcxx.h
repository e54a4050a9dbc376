// What the face runtime uses of C++17/20 and Emscripten 3.1's libc++ (LLVM 14) lacks, for the
// WebAssembly build only: web/emscripten.cmake force-includes this header in every translation unit
// of that build (the native build uses its standard library's own). Each part stands aside once
// libc++ has it (_LIBCPP_VERSION).
//
// Floating-point std::from_chars and std::to_chars (libc++ 17 has them):
// from_chars: the C++17 contract for chars_format::general (no leading whitespace or '+', no hex
// prefix: "0x1" reads as 0 and stops at 'x'; ERANGE gives result_out_of_range and leaves `value`
// alone), through musl's strtof/strtod, which round correctly, so a number written in its shortest
// round-trip form reads back to the same bits, as the native build does.
// to_chars (shortest form): the fewest significant digits ("%.*g") that read back to the same
// bits; it may choose the fixed or the scientific form other than libstdc++ does, never another value.
//
// std::ranges::equal(r1, r2) (libc++ 15 has it): as std::equal over both whole ranges, without
// projections or a predicate.
#pragma once

#if defined(__EMSCRIPTEN__)
#include <algorithm>
#include <version>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <system_error>

#if _LIBCPP_VERSION < 17000
namespace mien::web::detail {

template <class T>
std::from_chars_result fromChars(const char* first, const char* last, T& value) {
  const char* digits = first;
  if (digits != last && *digits == '-') ++digits;
  const bool leading_space = first != last && (*first == ' ' || (*first >= '\t' && *first <= '\r'));
  if (first == last || leading_space || *first == '+' || digits == last)
    return {first, std::errc::invalid_argument};
  std::string text(first, last);  // strtod needs a terminator; load-time code only
  if (digits + 1 < last && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    text.resize(static_cast<std::size_t>(digits - first) + 1);  // the "0" before the prefix
  }
  char* end = nullptr;
  errno = 0;
  const T parsed = sizeof(T) == sizeof(float) ? static_cast<T>(std::strtof(text.c_str(), &end))
                                              : static_cast<T>(std::strtod(text.c_str(), &end));
  if (end == text.c_str()) return {first, std::errc::invalid_argument};
  const char* stop = first + (end - text.c_str());
  if (errno == ERANGE) return {stop, std::errc::result_out_of_range};
  value = parsed;
  return {stop, std::errc()};
}

template <class T>
std::to_chars_result toChars(char* first, char* last, T value) {
  char buffer[40];
  int length = 0;
  for (int precision = 1; precision <= (sizeof(T) == sizeof(float) ? 9 : 17); ++precision) {
    length = std::snprintf(buffer, sizeof buffer, "%.*g", precision, static_cast<double>(value));
    const T back = sizeof(T) == sizeof(float) ? static_cast<T>(std::strtof(buffer, nullptr))
                                              : static_cast<T>(std::strtod(buffer, nullptr));
    if (back == value || value != value) break;  // NaN never compares equal: one digit of "nan"
  }
  if (length < 0 || length > last - first) return {last, std::errc::value_too_large};
  std::memcpy(first, buffer, static_cast<std::size_t>(length));
  return {first + length, std::errc()};
}

}  // namespace mien::web::detail

namespace std {

inline from_chars_result from_chars(const char* first, const char* last, float& value,
                                    chars_format = chars_format::general) {
  return mien::web::detail::fromChars(first, last, value);
}
inline from_chars_result from_chars(const char* first, const char* last, double& value,
                                    chars_format = chars_format::general) {
  return mien::web::detail::fromChars(first, last, value);
}
inline to_chars_result to_chars(char* first, char* last, float value) {
  return mien::web::detail::toChars(first, last, value);
}
inline to_chars_result to_chars(char* first, char* last, double value) {
  return mien::web::detail::toChars(first, last, value);
}

}  // namespace std
#endif  // _LIBCPP_VERSION < 17000

#if _LIBCPP_VERSION < 15000
namespace std::ranges {
template <class Left, class Right>
constexpr bool equal(Left&& left, Right&& right) {
  return std::equal(std::begin(left), std::end(left), std::begin(right), std::end(right));
}
}  // namespace std::ranges
#endif  // _LIBCPP_VERSION < 15000

#endif  // __EMSCRIPTEN__
