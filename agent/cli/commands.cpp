#include "agent/cli/commands.h"

#include <iostream>

namespace mien::agent::cli {

void buildCli(CLI::App& app, ConfigKinds& kinds) {
  addFaceConfigKinds(kinds);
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
  addRenderCommands(app);
  addEmotionConfigKinds(kinds);
  addEmotionCommands(app);
  addSpeechConfigKinds(kinds);
  addSpeechCommands(app);
}

}  // namespace mien::agent::cli
