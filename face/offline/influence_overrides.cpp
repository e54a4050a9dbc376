#include "face/offline/influence_overrides.h"

namespace mien::face::offline {

InfluenceOverrides loadInfluenceOverrides(const std::filesystem::path& file) {
  InfluenceOverrides overrides = config::load<InfluenceOverrides>(file);
  overrides.source = file.string();
  return overrides;
}

}  // namespace mien::face::offline
