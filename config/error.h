// Errors and exit codes shared by every mien module.
//
// One wording everywhere:  `module::function(): what, expected X but got Y`
// Data errors add their place in front:  `file:line:column: module::function(): ...`
//
// Load-time code (files, configs, network messages) throws InputError for bad input and
// RuntimeError for a failing environment. Per-frame code never throws: it validates its
// job up front and reports with a bool.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mien {

// Process exit codes of the `mien` CLI (documented in README.md).
enum class ExitCode : int {
  kOk = 0,              // the command did what it was asked
  kRuntimeFailure = 1,  // the environment failed: a missing program, a full disk, a crashed peer
  kBadInput = 2,        // the user's input was wrong: usage, a config file, a mesh, a FAP file
};

// Bad input: the caller or the user can fix it. Maps to ExitCode::kBadInput.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure of the environment. Maps to ExitCode::kRuntimeFailure.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "where(): what, expected X but got Y". `where` is "module::function" without the parentheses.
std::string errorText(std::string_view where, std::string_view what, std::string_view expected,
                      std::string_view got);

// "where(): what" for errors with no expected/got pair (e.g. "cannot open file").
std::string errorText(std::string_view where, std::string_view what);

// "file:line:column: message", or "file:line: message" when column is 0. Lines and columns are 1-based.
std::string placeText(std::string_view file, int line, int column, std::string_view message);

// Quotes a user-supplied token for an error message: "abc" (past 40 bytes cut at a UTF-8 boundary,
// "..."), control characters escaped so that the message stays one line: "a\nb", "\x00".
std::string quote(std::string_view token);

// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past
// U+10FFFF). Names read from files (sub-meshes, nodes) must be, since mien prints them as JSON.
bool validUtf8(std::string_view text);

// A number as errors and config dumps print it: printf's "%g" (6 significant digits) when that
// reads back as the same double, else the fewest more significant digits that do (at most 17),
// so every text reads back exactly: 0 -> "0", -1.5 -> "-1.5", 1e-7 -> "1e-07", 1e21 -> "1e+21",
// 1234567 -> "1234567", 0.1 + 0.2 -> "0.30000000000000004"; NaN -> "nan", infinities "inf", "-inf".
std::string numberText(double value);

// Names joined with ", " in the order given: "" for none, "a", "a, b", "a, b, c". `name` maps an
// item to something a std::string_view is made from (default: the item itself), e.g.
// joinNames(scenes, &Scene::name).
template <class Range, class Name = std::identity>
std::string joinNames(const Range& items, Name name = {}) {
  std::string text;
  bool first = true;
  for (const auto& item : items) {
    if (!first) text.append(", ");
    first = false;
    text.append(std::string_view(std::invoke(name, item)));
  }
  return text;
}

}  // namespace mien
