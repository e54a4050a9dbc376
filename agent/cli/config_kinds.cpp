#include "agent/cli/config_kinds.h"

#include "config/error.h"

namespace mien::agent::cli {

void ConfigKinds::add(ConfigKind kind) { kinds_.push_back(std::move(kind)); }

const ConfigKind& ConfigKinds::get(const std::string& name) const {
  std::string known;
  for (const ConfigKind& kind : kinds_) {
    if (kind.name == name) return kind;
    known += (known.empty() ? "" : ", ") + kind.name;
  }
  throw InputError(errorText("agent::ConfigKinds::get", "config kind", "one of: " + known, quote(name)));
}

}  // namespace mien::agent::cli
