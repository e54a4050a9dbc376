// Every config file mien ships loads, as `mien config check` checks it, and each dialogue script
// also against the emotion models it meets by default: `mien serve` (OCC) and `mien script run`
// and the live agent (Ekman).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "agent/script.h"
#include "agent/serve/session.h"
#include "config/paths.h"
#include "emotion/model.h"
#include "tests/support/run_mien.h"

namespace {

namespace fs = std::filesystem;

// The config kind of each shipped YAML file, by its folder under config/ (and name for speech/).
std::string kindOf(const fs::path& relative) {
  const std::string folder = relative.parent_path().generic_string();
  const std::string name = relative.filename().string();
  if (folder == "emotion") return "emotion-model";
  if (folder == "emotion/personalities") return "emotion-personality";
  if (folder == "scripts") return "dialogue-script";
  if (folder == "speech" && name.starts_with("phonemes-")) return "speech-phonemes";
  if (folder == "speech" && name == "visemes.yaml") return "speech-visemes";
  if (folder == "speech" && name == "articulation.yaml") return "speech-articulation";
  return "";
}

TEST(ShippedConfigs, EveryFileLoadsAsItsKind) {
  const fs::path root = mien::config::shippedConfigDir();
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    const fs::path relative = fs::relative(entry.path(), root);
    const std::string kind = kindOf(relative);
    ASSERT_FALSE(kind.empty()) << relative << ": a shipped config this test does not know the kind of";
    const auto result = mien::test::runMien("config check " + kind + " " + entry.path().string());
    EXPECT_EQ(result.code, 0) << relative << ": " << result.out;
    ++checked;
  }
  EXPECT_GE(checked, 14);
}

TEST(ShippedConfigs, ScriptsFitTheEmotionModelsTheyMeetByDefault) {
  const fs::path scripts = mien::config::shippedConfigDir() / "scripts";
  const mien::agent::serve::ServeConfig serve_defaults;
  const mien::agent::LiveAgentConfig live_defaults;
  for (const std::string& model_name : {serve_defaults.emotion_model, live_defaults.emotion_model}) {
    const mien::emotion::Model model = mien::emotion::findModel(model_name);
    for (const auto& entry : fs::directory_iterator(scripts)) {
      const mien::agent::Script script = mien::agent::loadScript(entry.path());
      EXPECT_NO_THROW(mien::agent::serve::checkScriptForModel(script, &model))
          << entry.path().filename() << " with the " << model_name << " model";
    }
  }
}

}  // namespace
