// Dialogue-script input triggers (agent/script.h): the first line is a trigger's pattern, the rest
// is what the user says to it.
#include "agent/script.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

struct QuietHost : mien::agent::ScriptHost {
  double say(const mien::agent::MarkedText&) override { return 0.0; }
  void event(const mien::agent::NamedEvent&) override {}
  void expression(const mien::agent::ExpressionSpec&) override {}
  void gesture(mien::agent::Gesture) override {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = mien::fuzz::text(data, size);
  const std::size_t newline = input.find('\n');
  std::string pattern(input.substr(0, newline));
  const std::string_view said =
      newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1);
  std::string quoted;  // YAML single quotes: ' is written ''
  for (char c : pattern) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  mien::fuzz::rejectsOrAccepts([&] {
    auto script = std::make_shared<const mien::agent::Script>(
        mien::agent::loadScriptText("start: a\nscenes:\n  a:\n    triggers:\n      - input: '" + quoted +
                                        "'\n        do: [{say: x}, {goto: a}]\n",
                                    "fuzz.yaml"));
    QuietHost host;
    mien::agent::ScriptRunner runner(script, host);
    runner.start();
    runner.input(said);
  });
  return 0;
}
