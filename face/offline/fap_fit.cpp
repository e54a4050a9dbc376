// FAPs from FDP displacements; the definition is in fap_fit.h.
#include "face/offline/fap_fit.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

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
  const Fapu fapu = modelFapu(neutral);
  const FapValues with_jaw = fapsFromFdpMotion(fapu, motion);
  // The tongue's FDPs relative to the jaw: the deformer moves them by their own FAPs, then turns the
  // tongue with the jaw (about the pivot by the angle whose arc at 2.1 is 2.1's drop, then FAPs 15
  // and 14 shift it), so their FAPs read the motion that turn leaves unexplained.
  const auto on_tongue = [&](const FeaturePoint& point) {
    return neutral.meshes[point.mesh].role == PartRole::kTongue;
  };
  const auto chin = neutral.fdpPosition({2, 1});
  if (!chin || std::none_of(neutral.feature_points.begin(), neutral.feature_points.end(), on_tongue))
    return with_jaw;
  const glm::vec3 pivot = *jawPivot(neutral, computeFapu(neutral).es * 1024.0f);
  const float radius = glm::length(glm::vec2(chin->y - pivot.y, chin->z - pivot.z));
  if (!(radius > 0)) return with_jaw;
  const float angle = std::max(0.0f, with_jaw[2]) * fapu.of(fapInfo(3).unit) / radius;
  const float c = std::cos(angle), s = std::sin(angle);
  const glm::mat3 undo(1, 0, 0, 0, c, -s, 0, s, c);  // columns: the inverse of the jaw's turn about x
  const glm::vec3 shift(with_jaw[14] * fapu.of(fapInfo(15).unit) * static_cast<float>(fapInfo(15).sign), 0.0f,
                        with_jaw[13] * fapu.of(fapInfo(14).unit) * static_cast<float>(fapInfo(14).sign));
  for (std::size_t i = 0; i < neutral.feature_points.size(); ++i) {
    const FeaturePoint& point = neutral.feature_points[i];
    if (!on_tongue(point)) continue;
    const glm::vec3 rest = neutral.meshes[point.mesh].positions[point.vertex];
    motion[i].moved = pivot + undo * (rest + motion[i].moved - shift - pivot) - rest;
  }
  return fapsFromFdpMotion(fapu, motion);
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
