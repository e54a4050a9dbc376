#include "agent/cli/commands.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "config/error.h"

namespace mien::agent::cli {
CLI::Validator finiteNumber(double lo, double hi, bool above_lo) {
  const std::string range = (above_lo ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0;
        const char* begin = text.data() + (text.starts_with('+') ? 1 : 0);
        const auto result = std::from_chars(begin, text.data() + text.size(), value);
        const bool number =
            !text.empty() && result.ec == std::errc() && result.ptr == text.data() + text.size();
        if (!number || !std::isfinite(value) || value < lo || value > hi || (above_lo && value == lo)) {
          return "expected a number in " + range + " but got " + quote(text);
        }
        return "";
      },
      "NUMBER in " + range);
}

CLI::Validator wholeNumber(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long value = 0;
        const char* begin = text.data() + (text.starts_with('+') ? 1 : 0);
        const auto result = std::from_chars(begin, text.data() + text.size(), value);
        const bool number =
            !text.empty() && result.ec == std::errc() && result.ptr == text.data() + text.size();
        if (!number || value < lo || value > hi)
          return "expected an integer in " + range + " but got " + quote(text);
        return "";
      },
      "INT in " + range);
}

namespace {

namespace fs = std::filesystem;

// The nearest folder of `path` that exists (".", for a relative path whose first folder does not).
fs::path nearestExisting(fs::path folder) {
  std::error_code error;
  while (!folder.empty() && !fs::exists(folder, error)) folder = folder.parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

std::string writableFolderProblem(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return "\"" + folder.string() + "\"" + ", which is not a folder";
  if (access(folder.c_str(), W_OK) != 0) return "\"" + folder.string() + "\"" + ", which is not writable";
  return "";
}

}  // namespace

CLI::Validator wordsToSay() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.find_first_not_of(" \t\r\n") == std::string::npos)
          return "expected words to say but got " + quote(text);
        return "";
      },
      "TEXT");
}

CLI::Validator outputFile(bool makes_folders) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::string expected = "expected a file to write ";
        if (text.empty()) return expected + "but got \"\"";
        std::error_code error;
        const fs::path path(text);
        if (text.ends_with('/') || fs::is_directory(path, error))
          return expected + "but got the folder \"" + text + "\"";
        fs::path folder = path.parent_path();
        if (folder.empty()) folder = ".";
        if (!makes_folders && !fs::exists(folder, error))
          return expected + "in a folder that exists but got \"" + text + "\" (no folder " + "\"" +
                 folder.string() + "\"" + ")";
        const std::string problem = writableFolderProblem(nearestExisting(folder));
        if (!problem.empty())
          return expected + "in a writable folder but got \"" + text + "\" under " + problem;
        return "";
      },
      "FILE");
}

CLI::Validator outputFolder() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty()) return "expected a folder to write into but got \"\"";
        const std::string problem = writableFolderProblem(nearestExisting(fs::path(text)));
        if (!problem.empty())
          return "expected a folder to write into but got \"" + text + "\" under " + problem;
        return "";
      },
      "DIR");
}

namespace {

// An option given an empty value (`--config ""`) is a usage error: empty would read as the option
// left out, and the command would go on with its default.
void rejectEmptyValues(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_expected_max() == 0) continue;  // a flag
    option->check(CLI::Validator(
        [](std::string& text) -> std::string { return text.empty() ? "expected a value but got \"\"" : ""; }, ""));
  }
  for (CLI::App* subcommand : app.get_subcommands({})) rejectEmptyValues(*subcommand);
}

}  // namespace

void makeFolders(const std::filesystem::path& folder, std::string_view option) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) {
    throw InputError(errorText("agent::cli", std::string(option) + ": folder \"" + folder.string() + "\"",
                               "a folder that can be made", error.message()));
  }
}

void buildCli(CLI::App& app, ConfigKinds& kinds) {
  addFaceConfigKinds(kinds);
  addCaptureConfigKinds(kinds);
  app.set_version_flag("--version", std::string("mien ") + MIEN_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 runtime failure, 2 bad input or usage.\n"
      "Run `mien COMMAND --help` for the options of each command.");
  auto* dump = app.add_option("--dump-default-config", "Print the commented default config of KIND and exit")
                   ->type_name("KIND");
  dump->each([&kinds](const std::string& name) {
    std::cout << kinds.get(name).dump_default();
    throw CLI::Success();
  });
  addSayCommand(app);
  addViewCommand(app);
  addConfigCommands(app, kinds);
  addFapCommands(app);
  addBehaveCommand(app, kinds);
  addScriptCommands(app, kinds);
  addServeCommand(app, kinds);
  addFaceCommands(app);
  addCaptureCommands(app);
  addRenderCommands(app);
  addEmotionConfigKinds(kinds);
  addEmotionCommands(app);
  addSpeechConfigKinds(kinds);
  addSpeechCommands(app);
  rejectEmptyValues(app);
}

}  // namespace mien::agent::cli
