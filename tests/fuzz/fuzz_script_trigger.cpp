// Dialogue-script input triggers (agent/script.h): the first line is a trigger's pattern, the rest
// is what the user says to it. The script around the pattern is read from YAML once; each input
// sets the pattern in that spec and compiles it (compileScript: the length bound, RE2's
// compilation and its errors), then says the rest to it.
#include "agent/script.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

struct QuietHost : mien::agent::ScriptHost {
  double say(const mien::agent::MarkedText&) override { return 0.0; }
  void event(const mien::agent::NamedEvent&) override {}
  void expression(const mien::agent::ExpressionSpec&) override {}
  void gesture(mien::agent::Gesture) override {}
};

const mien::agent::ScriptSpec* scaffold = nullptr;  // one scene, one input trigger; read once

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  scaffold = new mien::agent::ScriptSpec(mien::config::loadText<mien::agent::ScriptSpec>(
      "start: a\nscenes:\n  a:\n    triggers:\n      - input: 'x'\n        do: [{say: x}, {goto: a}]\n",
      "fuzz.yaml"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = mien::fuzz::text(data, size);
  const std::size_t newline = input.find('\n');
  const std::string_view said =
      newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1);
  mien::agent::ScriptSpec spec = *scaffold;
  spec.scenes.front().second.triggers.front().input = std::string(input.substr(0, newline));
  mien::fuzz::rejectsOrAccepts([&] {
    auto script = std::make_shared<const mien::agent::Script>(mien::agent::compileScript(spec, "fuzz.yaml"));
    QuietHost host;
    mien::agent::ScriptRunner runner(script, host);
    runner.start();
    runner.input(said);
  });
  return 0;
}
