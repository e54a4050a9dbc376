// The YAML config kinds: the first byte picks the kind, the rest is the document.
#include "agent/behaviour.h"
#include "agent/script.h"
#include "emotion/events.h"
#include "emotion/model.h"
#include "emotion/personality.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view yaml = mien::fuzz::text(data + 1, size - 1);
  static const mien::emotion::Model occ = mien::emotion::compileModel({});
  mien::fuzz::rejectsOrAccepts([&] {
    switch (data[0] % 5) {
      case 0:
        mien::emotion::compileModel(mien::config::loadText<mien::emotion::ModelConfig>(yaml, "model.yaml"));
        break;
      case 1:
        mien::emotion::personalityFromText(yaml, "personality.yaml", occ);
        break;
      case 2:
        mien::emotion::eventsFromText(yaml, "events.yaml", occ);
        break;
      case 3:
        mien::config::loadText<mien::agent::BehaviourConfig>(yaml, "behaviour.yaml");
        break;
      default:
        mien::agent::loadScriptText(yaml, "script.yaml");
    }
  });
  return 0;
}
