#include "agent/cli/commands.h"

#include <charconv>
#include <cmath>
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
}

}  // namespace mien::agent::cli
