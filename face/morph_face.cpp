#include "face/morph_face.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "config/error.h"

namespace mien::face {
namespace {

constexpr std::string_view kWhere = "face::MorphFace";

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

bool MorphJob::validate() const {
  if (positions.size() != rest.size()) return false;
  for (const MeshMorphTarget& target : targets) {
    if (target.target >= weights.size()) return false;
    if (!target.deltas.empty() && target.deltas.back().vertex >= rest.size()) return false;
  }
  return true;
}

bool MorphJob::run() const {
  if (!validate()) return false;
  std::copy(rest.begin(), rest.end(), positions.begin());
  for (const MeshMorphTarget& target : targets) {
    const float w = weights[target.target];
    if (w == 0.0f) continue;
    for (const MorphDelta& d : target.deltas) positions[d.vertex] += w * d.offset;
  }
  return true;
}

MorphFace::MorphFace(FaceModel model, std::vector<std::string> target_names,
                     std::vector<std::vector<MeshMorphTarget>> mesh_targets, std::string_view source)
    : model_(std::move(model)), names_(std::move(target_names)), targets_(std::move(mesh_targets)) {
  const auto fail = [&](const std::string& what, std::string_view expected, std::string_view got) {
    throw InputError(std::string(source) + ": " + errorText(kWhere, what, expected, got));
  };
  if (targets_.size() != model_.meshes.size())
    fail("morph target meshes", std::to_string(model_.meshes.size()) + " (one per sub-mesh)",
         std::to_string(targets_.size()));
  std::set<std::string_view> seen;
  for (std::size_t t = 0; t < names_.size(); ++t) {
    if (names_[t].empty()) fail("morph target " + std::to_string(t) + " name", "a name", "\"\"");
    if (!seen.insert(names_[t]).second)
      fail("morph target " + std::to_string(t) + " name", "a name of its own", quote(names_[t]) + " again");
  }
  for (std::size_t m = 0; m < targets_.size(); ++m) {
    const std::size_t vertices = model_.meshes[m].positions.size();
    const std::string mesh = "mesh " + model_.meshes[m].name;
    for (MeshMorphTarget& target : targets_[m]) {
      if (target.target >= names_.size())
        fail(mesh + " morph target", "an index below " + std::to_string(names_.size()),
             std::to_string(target.target));
      const std::string field = mesh + " morph target " + names_[target.target];
      std::erase_if(target.deltas, [](const MorphDelta& d) { return d.offset == glm::vec3(0.0f); });
      std::sort(target.deltas.begin(), target.deltas.end(),
                [](const MorphDelta& a, const MorphDelta& b) { return a.vertex < b.vertex; });
      for (std::size_t k = 0; k < target.deltas.size(); ++k) {
        const MorphDelta& d = target.deltas[k];
        if (d.vertex >= vertices)
          fail(field, "vertices below " + std::to_string(vertices), std::to_string(d.vertex));
        if (k > 0 && target.deltas[k - 1].vertex == d.vertex)
          fail(field, "one delta per vertex", "vertex " + std::to_string(d.vertex) + " twice");
        if (!finite(d.offset))
          fail(field + " vertex " + std::to_string(d.vertex), "a finite offset", "NaN or infinity");
      }
    }
  }
}

int MorphFace::findTarget(std::string_view name) const {
  for (std::size_t t = 0; t < names_.size(); ++t) {
    if (names_[t] == name) return static_cast<int>(t);
  }
  return -1;
}

void MorphBinding::add(const MorphFace& face, std::string_view name) {
  const int slot = face.findTarget(name);
  slots_.push_back(slot);
  if (slot < 0) missing_.emplace_back(name);
}

std::size_t MorphBinding::bound() const {
  return static_cast<std::size_t>(std::count_if(slots_.begin(), slots_.end(), [](int s) { return s >= 0; }));
}

void MorphBinding::scatter(std::span<const float> weights, std::span<float> face_weights) const {
  const std::size_t n = std::min(weights.size(), slots_.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (slots_[k] >= 0 && static_cast<std::size_t>(slots_[k]) < face_weights.size())
      face_weights[static_cast<std::size_t>(slots_[k])] = weights[k];
  }
}

MorphPoser::MorphPoser(std::shared_ptr<const MorphFace> face)
    : face_(std::move(face)), weights_(face_->targetCount(), 0.0f), moved_(face_->model().meshes.size(), 0) {
  for (const SubMesh& mesh : face_->model().meshes) {
    positions_.push_back(mesh.positions);
    normals_.push_back(mesh.normals.size() == mesh.positions.size()
                           ? mesh.normals
                           : computeNormals(mesh.positions, mesh.triangles));
  }
}

bool MorphPoser::apply(std::span<const float> weights) {
  if (weights.size() != weights_.size()) return false;
  non_finite_ = 0;
  for (std::size_t t = 0; t < weights.size(); ++t) {
    const bool ok = std::isfinite(weights[t]);
    non_finite_ += ok ? 0 : 1;
    weights_[t] = ok ? weights[t] : 0.0f;
  }
  const auto& meshes = face_->model().meshes;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const auto targets = face_->meshTargets(m);
    const bool moves = std::any_of(targets.begin(), targets.end(), [&](const MeshMorphTarget& t) {
      return weights_[t.target] != 0.0f && !t.deltas.empty();
    });
    if (!moves && !moved_[m]) continue;  // still at rest, as last frame
    MorphJob{.rest = meshes[m].positions, .targets = targets, .weights = weights_, .positions = positions_[m]}
        .run();
    computeNormalsInto(positions_[m], meshes[m].triangles, normals_[m]);
    moved_[m] = moves ? 1 : 0;
  }
  return non_finite_ == 0;
}

}  // namespace mien::face
