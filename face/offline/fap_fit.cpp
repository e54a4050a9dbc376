// FAPs from FDP displacements; the definition is in fap_fit.h.
#include "face/offline/fap_fit.h"

#include <algorithm>
#include <string>
#include <vector>

#include "config/error.h"
#include "face/offline/influence_builder.h"

namespace mien::face::offline {

FapValues fitFaps(const FaceModel& neutral, const FaceModel& posed) {
  bool same = neutral.meshes.size() == posed.meshes.size();
  for (std::size_t m = 0; same && m < neutral.meshes.size(); ++m) {
    same = neutral.meshes[m].positions.size() == posed.meshes[m].positions.size();
  }
  if (!same) {
    throw InputError(
        errorText("face::offline::fitFaps", "posed model " + posed.name,
                  std::to_string(neutral.vertexCount()) + " vertices in " +
                      std::to_string(neutral.meshes.size()) + " meshes, as " + neutral.name,
                  std::to_string(posed.vertexCount()) + " in " + std::to_string(posed.meshes.size())));
  }
  std::vector<FdpMotion> motion;
  for (const FeaturePoint& point : neutral.feature_points) {
    motion.push_back({point.id, posed.meshes[point.mesh].positions[point.vertex] -
                                    neutral.meshes[point.mesh].positions[point.vertex]});
  }
  return fapsFromFdpMotion(modelFapu(neutral), motion);
}

FapValues fapsFromFdpMotion(const Fapu& fapu, std::span<const FdpMotion> motion) {
  FapValues values{};
  // The jaw's FAPs first (their FDP is 2.1): the FDPs the jaw carries are read relative to them.
  glm::vec3 jaw(0.0f);
  for (const bool jaw_pass : {true, false}) {
    for (const FapInfo& info : fapTable()) {
      if (info.motion != Motion::kTranslate || !info.fdp.valid()) continue;
      if ((info.fdp == FdpId{2, 1}) != jaw_pass) continue;
      const auto point = std::find_if(motion.begin(), motion.end(),
                                      [&](const FdpMotion& m) { return m.fdp == info.fdp; });
      const float unit = fapu.of(info.unit);
      if (point == motion.end() || !(unit > 0)) continue;
      glm::vec3 moved = point->moved;
      if (!jaw_pass && jawCarries(info.fdp)) moved -= jaw;
      float value = static_cast<float>(info.sign) * moved[info.axis] / unit;
      if (info.unidirectional && value < 0) value = 0;
      values[static_cast<std::size_t>(info.number - 1)] = value;
      if (jaw_pass) jaw[info.axis] = value * unit * static_cast<float>(info.sign);
    }
  }
  return values;
}

}  // namespace mien::face::offline
