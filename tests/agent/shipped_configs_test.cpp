// Every config file mien ships loads, as `mien config check` checks it, and each dialogue script
// also against the emotion models it meets by default: `mien serve` (OCC) and `mien script run`
// and the live agent (Ekman). The examples of config/examples/ (README.md there) run as their
// users would run them: the emotion study's script, the designer's dialogue through `script check`
// and `script run`, the chatbot's transcript through `mien serve --stdio`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "agent/script.h"
#include "agent/serve/session.h"
#include "config/paths.h"
#include "emotion/model.h"
#include "tests/support/run_mien.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kGeneratedData = "generated";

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
  if (folder == "examples/emotion-study" && name.starts_with("events-")) return "emotion-events";
  if (folder == "examples/emotion-study" && name.starts_with("personality-")) return "emotion-personality";
  if (folder == "examples/dialogue") return "dialogue-script";
  if (folder == "examples/capture") return "capture-markers";
  // Generated data with its own strict reader, not a config kind: face_arkit_test checks it
  // (ArkitShippedMap) against a fresh fit of the scans.
  if (folder == "faces" && name == "arkit_faps.yaml") return kGeneratedData;
  if (folder == "faces" && name.ends_with(".springs.yaml")) return "springs";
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
    if (kind == kGeneratedData) continue;
    const auto result = mien::test::runMien("config check " + kind + " " + entry.path().string());
    EXPECT_EQ(result.code, 0) << relative << ": " << result.out;
    ++checked;
  }
  EXPECT_GE(checked, 19);
}

TEST(ShippedConfigs, ScriptsFitTheEmotionModelsTheyMeetByDefault) {
  const fs::path root = mien::config::shippedConfigDir();
  const mien::agent::serve::ServeConfig serve_defaults;
  const mien::agent::LiveAgentConfig live_defaults;
  for (const std::string& model_name : {serve_defaults.emotion_model, live_defaults.emotion_model}) {
    const mien::emotion::Model model = mien::emotion::findModel(model_name);
    for (const fs::path& folder : {root / "scripts", root / "examples" / "dialogue"})
      for (const auto& entry : fs::directory_iterator(folder)) {
        const mien::agent::Script script = mien::agent::loadScript(entry.path());
        EXPECT_NO_THROW(mien::agent::serve::checkScriptForModel(script, &model))
            << entry.path().filename() << " with the " << model_name << " model";
      }
  }
}

fs::path examples() {
  return mien::config::shippedConfigDir() / "examples";
}

std::string scratchDir(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / ("shipped-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// A CSV written by `mien emotion simulate`: its header and its rows of numbers.
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double mean(const std::string& name) const {
    const std::size_t c = column(name);
    double sum = 0;
    for (const auto& row : rows) sum += row[c];
    return rows.empty() ? 0 : sum / static_cast<double>(rows.size());
  }
};

Csv readCsv(const std::string& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return csv;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) csv.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::vector<double> row;
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    EXPECT_EQ(row.size(), csv.columns.size()) << file << ": " << line;
    csv.rows.push_back(row);
  }
  return csv;
}

// The psychologist's study: two conditions (praise, criticism) x two participant profiles
// (stable, neurotic) through run.sh, which calls `mien emotion simulate` for each.
TEST(ShippedExamples, TheEmotionStudyRunsAndItsConditionsDifferAsTheyShould) {
  const std::string out = scratchDir("emotion-study");
  const auto run = mien::test::runCommand((examples() / "emotion-study" / "run.sh").string() + " " + out +
                                          " " + MIEN_BINARY_DIR + "/mien 2>&1");
  ASSERT_EQ(run.code, 0) << run.out;
  std::map<std::string, Csv> csv;
  for (const std::string condition : {"praise", "criticism"}) {
    for (const std::string profile : {"stable", "neurotic"}) {
      const std::string name = condition + "-" + profile;
      EXPECT_NE(run.out.find(out + "/" + name + ".csv"), std::string::npos) << run.out;
      csv[name] = readCsv(out + "/" + name + ".csv");
      const Csv& table = csv[name];
      // time, then the OCC model's emotions, mood axes and expression weights; 30 s at 10 Hz.
      ASSERT_GE(table.columns.size(), 4u) << name;
      EXPECT_EQ(table.columns.front(), "time");
      EXPECT_EQ(table.columns, csv.begin()->second.columns) << name;
      ASSERT_EQ(table.rows.size(), 301u) << name;
      for (std::size_t row = 0; row < table.rows.size(); ++row)
        ASSERT_NEAR(table.rows[row][0], 0.1 * static_cast<double>(row), 1e-6) << name << " row " << row;
      std::ifstream svg(out + "/" + name + ".svg");
      std::string first;
      std::getline(svg, first);
      EXPECT_NE(first.find("<svg"), std::string::npos) << name << ": " << first;
    }
  }
  // The conditions: praise brings joy, criticism distress, whoever the participant.
  for (const std::string profile : {"stable", "neurotic"}) {
    EXPECT_GT(csv["praise-" + profile].mean("joy"), 2 * csv["criticism-" + profile].mean("joy")) << profile;
    EXPECT_GT(csv["criticism-" + profile].mean("distress"), 2 * csv["praise-" + profile].mean("distress"))
        << profile;
  }
  // The profiles: the neurotic participant's mood is less pleasant in either condition, and
  // criticism distresses them more.
  for (const std::string condition : {"praise", "criticism"})
    EXPECT_LT(csv[condition + "-neurotic"].mean("pleasure"), csv[condition + "-stable"].mean("pleasure"))
        << condition;
  EXPECT_GT(csv["criticism-neurotic"].mean("distress"), csv["criticism-stable"].mean("distress"));
}

// The designer's dialogue: it passes `script check` and plays a visit through `script run`.
TEST(ShippedExamples, TheDesignersDialogueChecksAndRuns) {
  const std::string script = (examples() / "dialogue" / "museum-guide.yaml").string();
  const auto check = mien::test::runMien("script check " + script);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_EQ(check.out, script + ": ok (4 scenes, 14 triggers, 2 variables)\n");
  const auto run = mien::test::runCommand(std::string(MIEN_BINARY_DIR) + "/mien script run " + script +
                                          " --input hello --input \"the old masters, please\" --input next"
                                          " --input next --gap 0.3");
  ASSERT_EQ(run.code, 0) << run.out;
  std::vector<nlohmann::json> lines;
  std::stringstream in(run.out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_FALSE(lines.empty());
  std::vector<std::string> said;
  for (const nlohmann::json& line : lines) {
    EXPECT_NE(line.value("type", ""), "unmatched_input") << line.dump();
    if (line.value("type", "") == "say") said.push_back(line.value("text", ""));
  }
  EXPECT_EQ(lines.back().value("type", ""), "end");
  EXPECT_EQ(lines.back().value("scene", ""), "farewell");
  // Marks are gone from the spoken text; the variables filled in.
  const std::vector<std::string> expected = {
      "Welcome to the gallery! Would you like the old masters or the modern wing?",
      "Hello! Old masters, or modern art?",
      "Here is a Vermeer. Notice the light from the window.",
      "And this is a Rembrandt self-portrait.",
      "That was the last room of the old masters tour.",
      "Thank you for visiting. You saw 2 rooms. Goodbye!"};
  EXPECT_EQ(said, expected) << run.out;
}

// The chatbot's transcript: piped through the real `mien serve --stdio`, each line gets its
// reply, in order, and the `say` its speech from start to end.
TEST(ShippedExamples, TheChatbotTranscriptPlaysThroughServeStdio) {
  const std::string transcript = (examples() / "chatbot" / "session.jsonl").string();
  const auto run =
      mien::test::runCommand(std::string(MIEN_BINARY_DIR) + "/mien serve --stdio < " + transcript);
  ASSERT_EQ(run.code, 0) << run.out;
  std::vector<nlohmann::json> out;
  std::stringstream in(run.out);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().value("type", ""), "welcome");
  std::vector<std::string> replies;  // "ID:TYPE" of each reply, in order
  std::size_t say_reply = 0, start = 0, end = 0, frames = 0, audio = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::string type = out[i].value("type", "");
    if (out[i].contains("id")) {
      replies.push_back(std::to_string(out[i]["id"].get<int>()) + ":" + type + ":" + out[i].value("to", ""));
      if (out[i]["id"] == 3) say_reply = i;
    }
    if (type == "speech_start" && out[i].value("utterance", 0) == 1) start = i;
    if (type == "speech_end" && out[i].value("utterance", 0) == 1) {
      end = i;
      EXPECT_EQ(out[i].value("reason", ""), "done");
    }
    frames += type == "fap";
    audio += type == "audio";
  }
  const std::vector<std::string> expected = {"1:ok:set_format", "2:ok:set_emotion", "3:ok:say",
                                             "4:ok:event",      "5:ok:gesture",     "6:ok:set_liveliness",
                                             "7:state:"};
  EXPECT_EQ(replies, expected) << run.out.substr(0, 2000);
  EXPECT_GT(start, say_reply);
  EXPECT_GT(end, start);
  EXPECT_GT(frames, 25u);  // the utterance lasts over a second, one frame per tick
  EXPECT_EQ(audio, 0u);    // the transcript turned audio off
}

}  // namespace
