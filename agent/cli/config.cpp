#include <iostream>
#include <memory>

#include "agent/cli/commands.h"

namespace mien::agent::cli {

void addConfigCommands(CLI::App& app, const ConfigKinds& kinds) {
  auto* config = app.add_subcommand("config", "List, dump and check config files");
  config->require_subcommand(1);

  config->add_subcommand("kinds", "List the config kinds")->callback([&kinds] {
    for (const ConfigKind& kind : kinds.all()) std::cout << kind.name << "\t" << kind.description << "\n";
  });

  auto name = std::make_shared<std::string>();
  auto* dump = config->add_subcommand("dump", "Print the commented default config of a kind");
  dump->add_option("KIND", *name, "Config kind (see `mien config kinds`)")->required();
  dump->callback([&kinds, name] { std::cout << kinds.get(*name).dump_default(); });

  auto file = std::make_shared<std::string>();
  auto check_name = std::make_shared<std::string>();
  auto* check = config->add_subcommand("check", "Validate a config file strictly; errors give file:line:column");
  check->add_option("KIND", *check_name, "Config kind (see `mien config kinds`)")->required();
  check->add_option("FILE", *file, "YAML file to check")->required();
  check->callback([&kinds, check_name, file] {
    kinds.get(*check_name).check(*file);
    std::cout << *file << ": ok\n";
  });
}

}  // namespace mien::agent::cli
