// Springs fitted from example poses and their file; the method is in spring_fit.h.
#include "face/offline/spring_fit.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "config/error.h"
#include "face/deform_plan.h"
#include "face/deformer.h"
#include "face/fap_table.h"
#include "face/offline/fap_fit.h"
#include "face/offline/influence_builder.h"

namespace mien::face::offline {
namespace {

constexpr const char* kLoader = "face::offline::loadSprings";
constexpr const char* kFitter = "face::offline::fitSprings";

double rounded(double value) {
  return std::round(value * 1e4) / 1e4;
}

}  // namespace

SpringNetwork loadSprings(const std::filesystem::path& file) {
  const SpringsFile text = config::load<SpringsFile>(file);
  SpringNetwork network;
  for (std::size_t i = 0; i < text.springs.size(); ++i) {
    const SpringRecord& record = text.springs[i];
    const std::string key = "springs[" + std::to_string(i) + "]";
    const auto fail = [&](std::string_view field, std::string_view expected, std::string_view got) {
      throw InputError(record.place.text(errorText(kLoader, key + "." + std::string(field), expected, got)));
    };
    const auto from = parseFdpId(record.from), to = parseFdpId(record.to);
    if (!from) fail("from", "an MPEG-4 feature point id such as \"2.1\"", quote(record.from));
    if (!to) fail("to", "an MPEG-4 feature point id such as \"2.1\"", quote(record.to));
    if (record.direction.size() != 3)
      fail("direction", "3 numbers", std::to_string(record.direction.size()) + " numbers");
    const glm::dvec3 direction(record.direction[0], record.direction[1], record.direction[2]);
    const double length = glm::length(direction);
    if (!std::isfinite(length) || !(length > 0))
      fail("direction", "a vector of non-zero length", "[0, 0, 0]");
    FdpSpring spring;
    spring.from = *from;
    spring.to = *to;
    spring.axis = static_cast<std::uint8_t>(record.axis[0] - 'x');
    spring.gain = glm::vec3(direction / length * (record.gain * text.strength));
    network.springs.push_back(spring);
  }
  return network;
}

std::string springsText(const SpringNetwork& network, std::string_view header) {
  SpringsFile file;
  for (const FdpSpring& spring : network.springs) {
    const float gain = glm::length(spring.gain);
    if (!(gain > 0)) continue;
    const glm::vec3 direction = spring.gain / gain;
    file.springs.push_back({.from = spring.from.text(),
                            .axis = std::string(axisName(spring.axis)),
                            .to = spring.to.text(),
                            .direction = {rounded(direction.x), rounded(direction.y), rounded(direction.z)},
                            .gain = rounded(gain)});
  }
  return config::dump(file, header);
}

SpringFit fitSprings(const FaceModel& neutral, const InfluenceTable& table, std::span<const FaceModel> poses,
                     const SpringFitOptions& options) {
  if (poses.empty())
    throw InputError(errorText(kFitter, "example poses of " + quote(neutral.name), "at least one", "none"));
  if (options.neighbours < 0 || options.neighbours >= kFdpCount)
    throw InputError(errorText(kFitter, "neighbours", "0..83", std::to_string(options.neighbours)));
  if (!(options.ridge > 0) || !std::isfinite(options.ridge))
    throw InputError(errorText(kFitter, "ridge", "a finite number > 0", numberText(options.ridge)));
  checkTableMatches(table, neutral, "face::offline::fitSprings");
  const glm::mat3 frame = faceFrame(neutral);
  for (const FaceModel& pose : poses) {
    bool same = pose.meshes.size() == neutral.meshes.size();
    for (std::size_t m = 0; same && m < neutral.meshes.size(); ++m)
      same = pose.meshes[m].positions.size() == neutral.meshes[m].positions.size();
    if (!same) {
      throw InputError(
          errorText(kFitter, "pose " + quote(pose.name),
                    std::to_string(neutral.vertexCount()) + " vertices in " +
                        std::to_string(neutral.meshes.size()) + " meshes, as " + neutral.name,
                    std::to_string(pose.vertexCount()) + " in " + std::to_string(pose.meshes.size())));
    }
    for (const SubMesh& mesh : pose.meshes) {
      for (const glm::vec3& p : mesh.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          throw InputError(errorText(kFitter,
                                     "vertex of pose " + quote(pose.name) + " sub-mesh " + quote(mesh.name),
                                     "finite coordinates", "a non-finite one"));
        }
      }
    }
  }

  // Flat skin vertices (the surface the fit matches).
  std::vector<std::size_t> skin_offset(neutral.meshes.size(), 0);
  std::size_t skin_vertices = 0;
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    skin_offset[m] = skin_vertices;
    if (neutral.meshes[m].role == PartRole::kSkin) skin_vertices += neutral.meshes[m].positions.size();
  }
  // Slots as the deformer makes them: the table's (FDP, axis), and each moved FDP's axes it lacks,
  // its largest region per sub-mesh taken along them (DeformPlan::addSpringRegions).
  const Fapu fapu = modelFapu(neutral);
  std::vector<FdpId> moved;  // skin FDPs fed by a translation FAP
  std::map<std::pair<FdpId, int>, std::size_t> slot_of;
  std::vector<std::pair<FdpId, int>> slots;
  const auto slot = [&](FdpId fdp, int axis) {
    const auto [it, added] = slot_of.try_emplace({fdp, axis}, slots.size());
    if (added) slots.push_back({fdp, axis});
    return it->second;
  };
  for (const InfluenceRegion& region : table.regions()) slot(region.fdp, region.axis);
  std::vector<std::size_t> inputs;  // slots a FAP feeds
  for (const FapInfo& fap : fapTable()) {
    if (fap.motion != Motion::kTranslate || !fap.fdp.valid() || !(fapu.of(fap.unit) > 0)) continue;
    const auto it = slot_of.find({fap.fdp, fap.axis});
    const FeaturePoint* point = neutral.find(fap.fdp);
    if (it == slot_of.end() || !point || neutral.meshes[point->mesh].role != PartRole::kSkin) continue;
    if (std::find(inputs.begin(), inputs.end(), it->second) == inputs.end()) inputs.push_back(it->second);
    if (std::find(moved.begin(), moved.end(), fap.fdp) == moved.end()) moved.push_back(fap.fdp);
  }
  std::sort(moved.begin(), moved.end());
  // Per skin vertex, the (slot, weight) of the regions on it.
  std::vector<std::vector<std::pair<std::size_t, float>>> on_vertex(skin_vertices);
  const auto addRegion = [&](const InfluenceRegion& region, std::size_t to_slot) {
    if (neutral.meshes[region.mesh].role != PartRole::kSkin) return;
    for (const InfluenceEntry& entry : table.entries(region))
      on_vertex[skin_offset[region.mesh] + entry.vertex].push_back({to_slot, entry.weight});
  };
  for (const InfluenceRegion& region : table.regions())
    addRegion(region, slot_of.at({region.fdp, region.axis}));
  for (FdpId fdp : moved) {
    for (std::uint32_t m = 0; m < neutral.meshes.size(); ++m) {
      const InfluenceRegion* largest = nullptr;
      for (int axis = 0; axis < 3; ++axis) {
        const InfluenceRegion* region = table.find(fdp, axis, m);
        if (region && (!largest || region->end - region->begin > largest->end - largest->begin))
          largest = region;
      }
      if (!largest) continue;
      for (int axis = 0; axis < 3; ++axis) {
        if (!table.find(fdp, axis, m)) addRegion(*largest, slot(fdp, axis));
      }
    }
  }
  const std::size_t slot_count = slots.size();
  // The slots' Gram matrix over the skin: sum_v W_s(v) W_t(v), same axis only.
  Eigen::MatrixXd gram =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(slot_count), static_cast<Eigen::Index>(slot_count));
  for (const auto& list : on_vertex) {
    for (const auto& [a, wa] : list) {
      for (const auto& [b, wb] : list) {
        if (slots[a].second == slots[b].second)
          gram(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) += static_cast<double>(wa) * wb;
      }
    }
  }

  // Per pose: the FAP-driven amounts u of the inputs, and b_t = sum_v W_t(v) r(v)[axis t], r the skin's
  // residual after the rig posed with the FAPs alone (fold guard off).
  const std::size_t n = poses.size();
  Eigen::MatrixXd u(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(inputs.size()));
  Eigen::MatrixXd b =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(slot_count));
  FaceDeformer rig(neutral, table);
  rig.setFoldGuard(false);
  double before = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const FapValues faps = fitFaps(neutral, poses[k]);
    std::map<std::pair<FdpId, int>, double> driven;
    for (const FapInfo& fap : fapTable()) {
      if (fap.motion != Motion::kTranslate || !fap.fdp.valid()) continue;
      driven[{fap.fdp, fap.axis}] +=
          static_cast<double>(faps[static_cast<std::size_t>(fap.number - 1)]) * fapu.of(fap.unit) * fap.sign;
    }
    for (std::size_t i = 0; i < inputs.size(); ++i)
      u(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = driven[slots[inputs[i]]];
    rig.apply(faps);
    for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
      if (neutral.meshes[m].role != PartRole::kSkin) continue;
      const auto posed = rig.positions(m);
      for (std::size_t v = 0; v < posed.size(); ++v) {
        const glm::dvec3 r = glm::dvec3(poses[k].meshes[m].positions[v]) - glm::dvec3(posed[v]);
        before += glm::dot(r, r);
        for (const auto& [t, w] : on_vertex[skin_offset[m] + v])
          b(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(t)) += w * r[slots[t].second];
      }
    }
  }
  const Eigen::MatrixXd covariance = u.transpose() * u;  // inputs x inputs, over the poses

  // Unknowns: gain (target slot t of moved FDP j, input s of j or a neighbour).
  struct Unknown {
    std::size_t to_fdp, target, input;  // moved index, slot, index into inputs
  };
  std::vector<Unknown> unknowns;
  const auto rest = [&](FdpId id) { return *neutral.fdpPosition(id); };
  for (std::size_t j = 0; j < moved.size(); ++j) {
    std::vector<std::pair<float, FdpId>> near;
    for (FdpId other : moved) {
      if (other != moved[j]) near.push_back({glm::distance(rest(other), rest(moved[j])), other});
    }
    std::sort(near.begin(), near.end());
    std::vector<FdpId> connected = {moved[j]};
    for (std::size_t i = 0; i < near.size() && static_cast<int>(i) < options.neighbours; ++i)
      connected.push_back(near[i].second);
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t target = slot_of.at({moved[j], axis});
      for (std::size_t i = 0; i < inputs.size(); ++i) {
        if (std::find(connected.begin(), connected.end(), slots[inputs[i]].first) != connected.end())
          unknowns.push_back({j, target, i});
      }
    }
  }
  const auto count = static_cast<Eigen::Index>(unknowns.size());
  Eigen::MatrixXd normal(count, count);
  Eigen::VectorXd rhs(count);
  for (Eigen::Index p = 0; p < count; ++p) {
    const Unknown& a = unknowns[static_cast<std::size_t>(p)];
    rhs(p) = u.col(static_cast<Eigen::Index>(a.input)).dot(b.col(static_cast<Eigen::Index>(a.target)));
    for (Eigen::Index q = 0; q < count; ++q) {
      const Unknown& c = unknowns[static_cast<std::size_t>(q)];
      normal(p, q) = gram(static_cast<Eigen::Index>(a.target), static_cast<Eigen::Index>(c.target)) *
                     covariance(static_cast<Eigen::Index>(a.input), static_cast<Eigen::Index>(c.input));
    }
  }
  const double lambda = options.ridge * std::max(normal.diagonal().mean(), 1e-30);
  normal.diagonal().array() += lambda;
  const Eigen::VectorXd gains = normal.ldlt().solve(rhs);
  // The sum of squares the gains leave: before - 2 g.rhs + g.N0.g (N0 without the ridge).
  const double removed = 2 * gains.dot(rhs) - gains.dot(normal * gains) + lambda * gains.squaredNorm();

  SpringFit fit;
  fit.poses = n;
  fit.moved_fdps = moved.size();
  fit.unknowns = unknowns.size();
  fit.skin_residual_faps = before;
  fit.skin_residual_springs = before - removed;
  std::map<std::pair<std::size_t, std::size_t>, glm::vec3> per_spring;  // (to, input) -> model gain
  for (std::size_t p = 0; p < unknowns.size(); ++p) {
    const Unknown& a = unknowns[p];
    per_spring[{a.to_fdp, a.input}][slots[a.target].second] =
        static_cast<float>(gains(static_cast<Eigen::Index>(p)));
  }
  for (const auto& [key, model_gain] : per_spring) {
    if (!(glm::length(model_gain) >= DeformPlan::kMinSpringGain)) continue;
    const auto& [from, axis] = slots[inputs[key.second]];
    fit.network.springs.push_back({.from = from,
                                   .axis = static_cast<std::uint8_t>(axis),
                                   .to = moved[key.first],
                                   .gain = glm::transpose(frame) * model_gain});
  }
  return fit;
}

}  // namespace mien::face::offline
