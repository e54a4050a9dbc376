// FAPs from FDP displacements; the definition is in fap_fit.h.
#include "face/offline/fap_fit.h"

#include <algorithm>
#include <map>

#include "config/error.h"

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
  const Fapu fapu = modelFapu(neutral);
  FapValues values{};
  for (const FapInfo& info : fapTable()) {
    if (info.motion != Motion::kTranslate || !info.fdp.valid()) continue;
    const FeaturePoint* point = neutral.find(info.fdp);
    const float unit = fapu.of(info.unit);
    if (!point || !(unit > 0)) continue;
    const glm::vec3 moved = posed.meshes[point->mesh].positions[point->vertex] -
                            neutral.meshes[point->mesh].positions[point->vertex];
    float value = static_cast<float>(info.sign) * moved[info.axis] / unit;
    if (info.unidirectional && value < 0) value = 0;
    values[static_cast<std::size_t>(info.number - 1)] = value;
  }
  return values;
}

std::vector<std::pair<FdpId, glm::vec3>> requestedFdpMotion(const FaceModel& model, const FapValues& values) {
  const Fapu fapu = modelFapu(model);
  std::map<FdpId, glm::vec3> request;
  for (const FapInfo& info : fapTable()) {
    const float value = values[static_cast<std::size_t>(info.number - 1)];
    if (info.motion != Motion::kTranslate || !info.fdp.valid() || value == 0 || !model.find(info.fdp))
      continue;
    glm::vec3 motion(0.0f);
    motion[info.axis] = value * fapu.of(info.unit) * static_cast<float>(info.sign);
    request[info.fdp] += motion;
  }
  return {request.begin(), request.end()};
}

MotionKept motionKept(const FaceModel& model, const FapValues& values, const FaceDeformer& deformer) {
  MotionKept out;
  double kept = 0, asked = 0;
  const glm::mat3 unturn = glm::transpose(deformer.headRotation());
  const glm::vec3 pivot = deformer.neckPivot();
  for (const auto& [id, request] : requestedFdpMotion(model, values)) {
    const float length = glm::length(request);
    if (!(length > 0)) continue;
    const glm::vec3 posed = pivot + unturn * (deformer.featurePoint(id) - pivot);
    const float along = glm::dot(posed - *model.fdpPosition(id), request / length);
    const float delivered = std::clamp(along, 0.0f, length);
    kept += delivered;
    asked += length;
    ++out.fdps;
    if (delivered / length < out.worst_fdp_share)
      out.worst_fdp_share = delivered / length, out.worst_fdp = id;
  }
  out.share = asked > 0 ? static_cast<float>(kept / asked) : 1.0f;
  return out;
}

}  // namespace mien::face::offline
