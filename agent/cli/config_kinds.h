// The registry of config kinds the CLI can dump (`--dump-default-config`) and check.
// Each module's CLI file registers its kinds; the registry itself knows none of them.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mien::agent::cli {

struct ConfigKind {
  std::string name;         // e.g. "emotion-model"
  std::string description;  // one line for `mien config kinds`
  std::function<std::string()> dump_default;                 // commented YAML of the defaults
  std::function<void(const std::filesystem::path&)> check;  // loads a file; throws InputError
};

class ConfigKinds {
 public:
  void add(ConfigKind kind);
  const std::vector<ConfigKind>& all() const { return kinds_; }
  // The kind called `name`. Throws InputError listing the known kinds.
  const ConfigKind& get(const std::string& name) const;

 private:
  std::vector<ConfigKind> kinds_;
};

}  // namespace mien::agent::cli
