#include "agent/cli/config_kinds.h"

#include "config/error.h"

namespace mien::agent::cli {

void ConfigKinds::add(ConfigKind kind) { kinds_.push_back(std::move(kind)); }

const ConfigKind& ConfigKinds::get(const std::string& name) const {
  for (const ConfigKind& kind : kinds_) {
    if (kind.name == name) return kind;
  }
  throw InputError(errorText("agent::ConfigKinds::get", "config kind",
                             "one of: " + joinNames(kinds_, &ConfigKind::name), quote(name)));
}

}  // namespace mien::agent::cli
