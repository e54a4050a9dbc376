#include "face/offline/influence_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <tuple>

#include "config/error.h"
#include "face/offline/geodesic.h"
#include "face/offline/skin_attachment.h"
#include "face/offline/table_writer.h"

namespace mien::face::offline {
namespace {

constexpr std::string_view kBuild = "face::offline::buildInfluence";
constexpr float kHalfPi = std::numbers::pi_v<float> / 2;
constexpr float kOutwardReach = 1.0f;  // of the search radius
// The jaw regions fade as 1.5 x the y-pass weights' sum beyond the hull: 2 x folded the skin under
// the chin (74 triangles at open_jaw 700 on the default head), 1 to 1.5 fold 2.
constexpr float kJawFade = 1.5f;
constexpr int kJawSmoothing = 4;
// limitJawRise: the jaw's field may rise upward along the skin by at most kJawRiseLimit / (kJawRiseMns
// * MNS) per model unit, so that open_jaw up to kJawRiseMns alone leaves every triangle at least
// 1 - kJawRiseLimit of its rest area, projected on its rest plane. 1500 MNS: the ICT kit's jawOpen
// asks 1391 (a jaw open as far as it goes).
constexpr float kJawRiseMns = 1500.0f;
constexpr float kJawRiseLimit = 0.9f;
constexpr float kJawRiseSlack = 1.001f;  // a sweep leaves triangles within 0.1 % of the limit alone
constexpr int kJawRiseSweeps = 200;
// xRampShare's rounded ends, as a share of the ramp's length: with sin^2 shares the skin between the
// inner brows turns over once they have closed 2 / pi of their gap, with a ramp of slope
// 1 / (1 - kXRamp) once they have closed 1 - kXRamp of it. A wider rounding (0.1, 0.2) left anger's
// squeezed brows (120 ES each) folding on `default`.
constexpr float kXRamp = 0.05f;

// The brows' share profile in the x pass (kNearestFellow): h = 1 - d_k / reach_k in, out a ramp that
// rises with slope 1 / (1 - kXRamp) between rounded ends of width kXRamp (zero slope at h = 0 and 1,
// C1), with R(h) + R(1 - h) = 1. sin^2 (every other share) rises with slope up to pi / 2.
float xRampShare(float h) {
  constexpr float d = kXRamp;
  if (h <= d) return h * h / (2 * d * (1 - d));
  if (h >= 1 - d) return 1 - (1 - h) * (1 - h) / (2 * d * (1 - d));
  return (h - d / 2) / (1 - d);
}

struct ResolvedOverride {
  FdpId fdp;
  int axis = -1;  // -1 = all
  std::uint32_t mesh = 0;
  float reach = 1;
  const RegionOverride* source = nullptr;
};

// Bit a of the result is set when some FAP moves `id` along axis a.
std::array<std::uint8_t, 256> axisMasks() {
  std::array<std::uint8_t, 256> masks{};
  const auto slot = [](FdpId id) { return static_cast<std::size_t>(id.group) * 16 + id.index; };
  for (const FapInfo& fap : fapTable()) {
    if (fap.motion == Motion::kTranslate && fap.fdp.valid()) masks[slot(fap.fdp)] |= 1 << fap.axis;
    if (fap.motion == Motion::kCurl) {
      masks[slot(fap.fdp)] |= 2;  // tongue roll lifts the sides: y
      masks[slot(fap.fdp2)] |= 2;
    }
  }
  return masks;
}

std::uint8_t axisMask(FdpId id) {
  static const std::array<std::uint8_t, 256> kMasks = axisMasks();
  return id.group < 16 && id.index < 16 ? kMasks[static_cast<std::size_t>(id.group) * 16 + id.index] : 0;
}

// Anchors: FDPs that no FAP moves along an axis but that still bound the regions of that axis's
// pass, as fellows that stay still (see influence_builder.h): in the y pass the eye corners and
// the hairline, in the x pass the eye corners and the outer brows, in the z pass the lip corners.
std::uint8_t anchorMask(FdpId id) {
  const bool eye_corner =
      id.group == 3 && (id.index == 7 || id.index == 8 || id.index == 11 || id.index == 12);
  const bool hairline = id.group == 11 && id.index >= 1 && id.index <= 3;
  const bool outer_brow = id.group == 4 && id.index >= 3 && id.index <= 6;
  std::uint8_t mask = eye_corner || hairline ? 2 : 0;
  if (eye_corner || outer_brow) mask |= 1;
  const bool lip_corner = (id.group == 2 && (id.index == 4 || id.index == 5)) ||
                          (id.group == 8 && (id.index == 3 || id.index == 4));
  if (lip_corner) mask |= 4;
  return mask;
}
// The FDPs that take part in a pass: moved along its axis, or anchoring it.
std::uint8_t passMask(FdpId id) {
  return static_cast<std::uint8_t>(axisMask(id) | anchorMask(id));
}

// FDPs on one vertex that play the same part in every pass (Song's 2.4 and 8.3) are one point:
// the lowest id is its site and gets the regions (see the header).
const FeaturePoint& siteOf(const FaceModel& model, const FeaturePoint& point) {
  for (const FeaturePoint& site : model.feature_points) {
    if (site.id >= point.id) break;  // sorted by id
    if (site.mesh == point.mesh && site.vertex == point.vertex && passMask(site.id) == passMask(point.id) &&
        axisMask(site.id) == axisMask(point.id) && jawCarries(site.id) == jawCarries(point.id)) {
      return site;
    }
  }
  return point;
}

std::vector<ResolvedOverride> resolveOverrides(const FaceModel& model, const InfluenceOverrides& overrides) {
  std::vector<ResolvedOverride> resolved;
  for (std::size_t i = 0; i < overrides.regions.size(); ++i) {
    const RegionOverride& o = overrides.regions[i];
    const std::string key = "regions[" + std::to_string(i) + "]";
    const auto fail = [&](const std::string& what, const std::string& expected, const std::string& got) {
      throw InputError(overrides.source + ": " + errorText(kBuild, key + "." + what, expected, got));
    };
    ResolvedOverride r;
    r.source = &o;
    r.reach = static_cast<float>(o.reach);
    r.mesh = o.mesh;
    if (o.mesh >= model.meshes.size()) {
      fail("mesh", "a sub-mesh index less than " + std::to_string(model.meshes.size()),
           std::to_string(o.mesh));
    }
    const auto id = parseFdpId(o.fdp);
    const FeaturePoint* point = id ? model.find(*id) : nullptr;
    if (!point || point->mesh != o.mesh || axisMask(*id) == 0) {
      fail("fdp",
           "a feature point of model " + quote(model.name) + " on mesh " + std::to_string(o.mesh) +
               " that a FAP moves",
           quote(o.fdp));
    }
    r.fdp = siteOf(model, *point).id;  // an edit of 8.3 on Song edits the region it shares with 2.4
    if (o.axis != "all") {
      r.axis = o.axis == "x" ? 0 : o.axis == "y" ? 1 : 2;
      if (!(axisMask(r.fdp) & (1 << r.axis))) {
        std::string axes;
        for (int a = 0; a < 3; ++a) {
          if (axisMask(r.fdp) & (1 << a)) axes += (axes.empty() ? "" : ", ") + std::string(axisName(a));
        }
        fail("axis", "an axis some FAP moves " + o.fdp + " along (" + axes + ") or all", quote(o.axis));
      }
    }
    const std::size_t vertices = model.meshes[o.mesh].positions.size();
    const std::string range = "a vertex index less than " + std::to_string(vertices) + " (vertices of " +
                              model.meshes[o.mesh].name + ")";
    for (std::size_t j = 0; j < o.exclude.size(); ++j) {
      if (o.exclude[j] >= vertices)
        fail("exclude[" + std::to_string(j) + "]", range, std::to_string(o.exclude[j]));
    }
    for (std::size_t j = 0; j < o.weights.size(); ++j) {
      if (o.weights[j].vertex >= vertices) {
        fail("weights[" + std::to_string(j) + "].vertex", range, std::to_string(o.weights[j].vertex));
      }
    }
    resolved.push_back(r);
  }
  return resolved;
}

glm::vec3 boxCentre(const std::vector<glm::vec3>& positions) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return (lo + hi) * 0.5f;
}

RigidParts rigidParts(const FaceModel& model, float es0, std::vector<std::string>& warnings) {
  RigidParts rigid;
  const auto index = [&](PartRole role) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      if (model.meshes[m].role == role && !model.meshes[m].positions.empty()) return static_cast<int>(m);
    }
    return -1;
  };
  const int left = index(PartRole::kLeftEye), right = index(PartRole::kRightEye);
  rigid.has_left_eye = left >= 0;
  rigid.has_right_eye = right >= 0;
  if (left >= 0)
    rigid.left_eye_centre = model.meshes[left].pivot.value_or(boxCentre(model.meshes[left].positions));
  if (right >= 0)
    rigid.right_eye_centre = model.meshes[right].pivot.value_or(boxCentre(model.meshes[right].positions));
  if (left < 0) warnings.push_back("no left_eye mesh: FAPs 23, 25 and 27 do nothing");
  if (right < 0) warnings.push_back("no right_eye mesh: FAPs 24, 26 and 28 do nothing");

  const auto chin = model.fdpPosition({2, 1});
  rigid.has_jaw = chin.has_value();
  const int lower_teeth = index(PartRole::kLowerTeeth);
  rigid.tongue_mesh = index(PartRole::kTongue);
  if (!chin) {
    warnings.push_back("no feature point 2.1: FAPs 3, 14 and 15 do nothing");
  } else {
    rigid.jaw_pivot = *jawPivot(model, es0);
    if (lower_teeth < 0) warnings.push_back("no lower_teeth mesh: FAPs 3, 14 and 15 move the skin only");
  }
  if (const auto neck = model.fdpPosition({7, 1})) {
    rigid.neck_from_fdp = true;
    rigid.neck_pivot = *neck;
  } else {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const SubMesh& mesh : model.meshes) {
      if (mesh.role != PartRole::kSkin) continue;
      for (const glm::vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
    if (lo.x <= hi.x) rigid.neck_pivot = glm::vec3((lo.x + hi.x) * 0.5f, lo.y, (lo.z + hi.z) * 0.5f);
  }
  if (rigid.tongue_mesh < 0) {
    warnings.push_back("no tongue mesh: FAPs 43 to 47 do nothing");
  } else {
    bool has = false;
    for (const FeaturePoint& point : model.feature_points) {
      has = has || (point.id.group == 6 && static_cast<int>(point.mesh) == rigid.tongue_mesh);
    }
    if (!has)
      warnings.push_back("tongue mesh " + model.meshes[rigid.tongue_mesh].name +
                         " has no feature point 6.1 to 6.4: FAPs 43 to 47 do nothing");
  }
  return rigid;
}

struct Candidate {
  std::uint32_t fdp;  // local index
  float distance;
};

// One deformable sub-mesh: its FDPs' distance fields, then the three passes.
class MeshBuilder {
 public:
  MeshBuilder(const SubMesh& mesh, std::uint32_t mesh_index, std::vector<FeaturePoint> fdps, float radius,
              InfluenceOptions::Weights weights, std::span<const ResolvedOverride> overrides)
      : mesh_(mesh),
        mesh_index_(mesh_index),
        fdps_(std::move(fdps)),
        solver_(mesh.positions, mesh.triangles),
        paper_(weights == InfluenceOptions::Weights::kPaper) {
    outward_reach_ = radius * kOutwardReach;
    const std::size_t n = mesh.positions.size();
    const std::size_t f_count = fdps_.size();
    scale_.assign(f_count * 3, 1.0f);
    for (const ResolvedOverride& o : overrides) {
      if (o.mesh != mesh_index_) continue;
      for (std::size_t f = 0; f < f_count; ++f) {
        if (fdps_[f].id != o.fdp) continue;
        for (int a = 0; a < 3; ++a) {
          if (o.axis < 0 || o.axis == a) scale_[f * 3 + a] = o.reach;
        }
      }
    }
    // FDPs by vertex, for finding each FDP's nearest neighbour FDP.
    std::vector<std::int32_t> first_at(n, -1), next(f_count, -1);
    for (std::size_t f = 0; f < f_count; ++f) {
      next[f] = first_at[fdps_[f].vertex];
      first_at[fdps_[f].vertex] = static_cast<std::int32_t>(f);
    }
    // Distance fields, collected as candidates per vertex (CSR).
    reach_.assign(f_count * 3, radius);
    between_.assign(f_count * f_count, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> hit_vertex;
    std::vector<Candidate> hit;
    std::vector<Reached> reached;
    for (std::size_t f = 0; f < f_count; ++f) {
      const float scale = std::max({scale_[f * 3], scale_[f * 3 + 1], scale_[f * 3 + 2], 1.0f});
      solver_.distancesWithin(fdps_[f].vertex, radius * scale, reached);
      const std::uint8_t mask = passMask(fdps_[f].id);
      std::uint8_t found = 0;
      for (const Reached& r : reached) {
        hit_vertex.push_back(r.vertex);
        hit.push_back({static_cast<std::uint32_t>(f), r.distance});
        if (r.vertex == fdps_[f].vertex) continue;
        for (std::int32_t g = first_at[r.vertex]; g >= 0; g = next[g]) {
          between_[f * f_count + static_cast<std::size_t>(g)] = r.distance;
          const std::uint8_t shared = mask & passMask(fdps_[g].id) & ~found;
          for (int a = 0; a < 3; ++a) {
            if (shared & (1 << a)) reach_[f * 3 + a] = r.distance;
          }
          found |= shared;
        }
      }
    }
    offsets_.assign(n + 1, 0);
    for (std::uint32_t v : hit_vertex) ++offsets_[v + 1];
    for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
    candidates_.resize(hit.size());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t i = 0; i < hit.size(); ++i) candidates_[fill[hit_vertex[i]]++] = hit[i];
    rows_.assign(f_count * 3, {});
  }

  void pass(int axis) {
    const std::size_t n = mesh_.positions.size();
    const std::uint8_t bit = static_cast<std::uint8_t>(1 << axis);
    const bool x_pass = !paper_ && axis == 0;  // the brows' shares follow xRampShare there
    std::vector<Candidate> cands;
    std::vector<char> alive;
    std::vector<std::uint32_t> chosen;
    std::vector<float> weight, ramp;
    std::vector<glm::vec3> seen;
    for (std::uint32_t v = 0; v < n; ++v) {
      cands.clear();
      for (std::uint32_t i = offsets_[v]; i < offsets_[v + 1]; ++i) {
        if (passMask(fdps_[candidates_[i].fdp].id) & bit) cands.push_back(candidates_[i]);
      }
      if (cands.empty()) continue;
      std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
        return std::tie(a.distance, a.fdp) < std::tie(b.distance, b.fdp);
      });
      if (cands.front().distance == 0.0f) {
        // The FDP's own vertex: weight 1, the FDP alone (FDPs sharing a vertex all get 1); an
        // anchor's vertex stays still.
        for (const Candidate& c : cands) {
          if (c.distance == 0.0f && (axisMask(fdps_[c.fdp].id) & bit))
            rows_[c.fdp * 3 + axis].push_back({v, 1.0f});
        }
        continue;
      }
      // Each candidate seen from P: the Euclidean direction, scaled to its path length. The plane
      // test and the balanced distance then use one metric, and G leaves the set exactly where
      // d_G cos θ = d_F, which keeps the weights continuous there.
      const glm::vec3 p = mesh_.positions[v];
      seen.resize(cands.size());
      for (std::size_t i = 0; i < cands.size(); ++i) {
        const glm::vec3 to = position(cands[i].fdp) - p;
        const float length = glm::length(to);
        seen[i] = length > 0 ? to * (cands[i].distance / length) : glm::vec3(0);
      }
      // Influencing FDPs: closest first, dropping those beyond each chosen one's plane.
      alive.assign(cands.size(), 1);
      chosen.clear();
      for (std::size_t i = 0; i < cands.size(); ++i) {
        if (!alive[i]) continue;
        chosen.push_back(static_cast<std::uint32_t>(i));
        for (std::size_t j = i + 1; j < cands.size(); ++j) {
          if (alive[j] && glm::dot(seen[j] - seen[i], seen[i]) > 0) alive[j] = 0;
        }
      }
      // Each influencing FDP k in turn: its balanced distance d_k towards P from its fellows i,
      // d_k = Σ d_ki cos θ_ki / Σ cos θ_ki over the fellows on P's side of F_k (cos > 0), where
      // d_ki is the path length F_k -> F_i and θ_ki the angle at F_k between P and F_i.
      weight.assign(chosen.size(), 0.0f);
      ramp.assign(chosen.size(), 0.0f);
      float sum = 0, ramps = 0;
      for (std::size_t k = 0; k < chosen.size(); ++k) {
        const Candidate& c = cands[chosen[k]];
        const glm::vec3 to_p = -seen[chosen[k]];  // from F_k to P
        float num = 0, den = 0;
        float nearest = std::numeric_limits<float>::infinity();
        for (std::size_t i = 0; i < chosen.size(); ++i) {
          if (i == k) continue;
          const Candidate& fellow = cands[chosen[i]];
          const glm::vec3 to_fellow = seen[chosen[i]] - seen[chosen[k]];
          const float lengths = glm::length(to_p) * glm::length(to_fellow);
          if (!(lengths > 0)) continue;
          const float cos = glm::dot(to_p, to_fellow) / lengths;
          if (cos <= 0) continue;
          float between = between_[c.fdp * fdps_.size() + fellow.fdp];
          if (!std::isfinite(between)) between = c.distance + fellow.distance;  // beyond the search radius
          num += between * cos;
          den += cos;
          nearest = std::min(nearest, between / cos);
        }
        // Fellows that lie only partly on P's side (sum of cosines under 1: P towards the edge of
        // the FDPs' hull) hand the rest of the balance to the outward reach, so d moves smoothly
        // from the paper's balance to the outward reach as the last fellow turns sideways.
        // kNearestFellow: the reach is where P's direction meets the nearest fellow's plane (through
        // F_i, normal F_k -> F_i), so W_k is 0 at every fellow and the nearest one bounds it alone.
        const float outward = std::max(reach_[c.fdp * 3 + axis], outward_reach_);
        const float reach =
            paper_ ? (den >= 1 ? num / den : num + outward * (1 - den)) : std::min(outward, nearest);
        const float scale = scale_[c.fdp * 3 + axis];
        const float fraction = 1.0f - c.distance / (scale * reach);
        weight[k] = std::clamp(std::sin(kHalfPi * fraction), 0.0f, 1.0f);
        ramp[k] = xRampShare(std::clamp(fraction, 0.0f, 1.0f));
        sum += weight[k];
        ramps += ramp[k];
      }
      // Shares. kPaper: divided by their sum when it passes 1. kNearestFellow: the same total,
      // min(1, Σ W), split in proportion to W² so the nearest FDP keeps its plateau (see the header);
      // in the x pass where every influencing FDP is a brow, in proportion to xRampShare(1 - d/reach),
      // nearly linear between two of them.
      float squares = 0;
      bool ramped = x_pass;
      for (std::size_t k = 0; k < chosen.size(); ++k) {
        squares += weight[k] * weight[k];
        ramped = ramped && fdps_[cands[chosen[k]].fdp].id.group == 4;
      }
      const float total = std::min(sum, 1.0f);
      for (std::size_t k = 0; k < chosen.size(); ++k) {
        const float w = paper_   ? weight[k] * (sum > 1.0f ? 1.0f / sum : 1.0f)
                        : ramped ? (ramps > 0 ? ramp[k] / ramps * total : 0.0f)
                                 : (squares > 0 ? weight[k] * weight[k] / squares * total : 0.0f);
        if (!(axisMask(fdps_[cands[chosen[k]].fdp].id) & bit)) continue;  // an anchor: its share stays still
        if (w >= InfluenceOptions::kMinWeight) rows_[cands[chosen[k]].fdp * 3 + axis].push_back({v, w});
      }
    }
  }

  // The jaw's regions (2.1 along x, y and z, moved by FAPs 15, 3 and 14 only): the jaw carries the
  // chin and the lower lip, so its weight at P is the jaw FDPs' share of P's y-pass weights,
  // faded where those weights fade (beyond the FDPs' hull): w = (S_jaw / S_all) * min(1, kJawFade S_all).
  // It is 1 on the lower lip and chin, 0 on the upper lip and at the lip corners.
  void jawRegions() {
    std::int32_t chin = -1;
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      if (fdps_[f].id == FdpId{2, 1}) chin = static_cast<std::int32_t>(f);
    }
    if (chin < 0) return;
    const std::size_t n = mesh_.positions.size();
    std::vector<float> all(n, 0.0f), jaw(n, 0.0f);
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      for (const InfluenceEntry& e : rows_[f * 3 + 1]) {
        all[e.vertex] += e.weight;
        if (jawCarries(fdps_[f].id)) jaw[e.vertex] += e.weight;
      }
    }
    std::vector<InfluenceEntry> field;
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!(all[v] > 0)) continue;
      const float w = std::min(1.0f, jaw[v] / all[v] * std::min(1.0f, kJawFade * all[v]));
      if (w >= InfluenceOptions::kMinWeight) field.push_back({v, w});
    }
    for (int a = 0; a < 3; ++a) {
      if (axisMask(FdpId{2, 1}) & (1 << a)) rows_[static_cast<std::size_t>(chin) * 3 + a] = field;
    }
  }

  // Umbrella smoothing of every region, `passes` times: w(v) <- mean of w over v and its
  // neighbours, over a support that never crosses the mouth (a lower-lip region never reaches
  // round the mouth corner onto the upper lip): kPaper the region as built (outside it w stays 0),
  // kNearestFellow the pass's support on the region's side of the mouth (below). The FDP's own
  // vertex stays 1 and the other FDPs of the pass stay 0. A linear operator applied to all regions
  // of a pass alike keeps each vertex's sum at most 1.
  void smooth(int passes, float length) {
    if (passes <= 0) return;
    const std::size_t n = mesh_.positions.size();
    std::vector<float> w(n, 0.0f), next(n, 0.0f), built(n, 0.0f);
    std::vector<char> pinned(n, 0), in_support(n, 0);
    std::vector<std::uint32_t> support;
    // Per axis, each vertex's path length to the nearest FDP of that pass (within the radius).
    std::array<std::vector<float>, 3> nearest_fdp;
    for (int a = 0; a < 3 && !paper_; ++a) {
      nearest_fdp[a].assign(n, std::numeric_limits<float>::infinity());
      for (std::uint32_t v = 0; v < n; ++v) {
        for (std::uint32_t i = offsets_[v]; i < offsets_[v + 1]; ++i) {
          if (passMask(fdps_[candidates_[i].fdp].id) & (1 << a)) {
            nearest_fdp[a][v] = std::min(nearest_fdp[a][v], candidates_[i].distance);
          }
        }
      }
    }
    // kNearestFellow: a region is smoothed over the whole support of its pass (every vertex some
    // region of the pass reaches, the jaw's field apart), on its own side of the mouth: the
    // regions of the FDPs the jaw carries (lower lip, chin) where the jaw's field is positive, the
    // others where it is 0, so that no lower-lip region reaches the upper lip nor the reverse.
    // Weight then flows across the seams between regions, and one linear operator over one
    // support keeps each vertex's sum: 1 between the FDPs, where the built weights partition
    // unity. Smoothed within its own support alone, each region would average with the other's
    // side of a seam, where it is 0: the sum would dip there, and between FDPs that move together
    // (the default head's inner and outer lip corners, a few mm apart) the skin would lag behind
    // both (0.8 of their motion round the corner) and fold; between FDPs that move apart (the
    // inner and middle brows in sadness) the shares would still jump at the seam.
    std::array<std::vector<std::uint32_t>, 3> pass_support;
    std::vector<char> jaw_side(n, 0);  // the jaw's field is positive there
    if (!paper_) {
      for (std::size_t f = 0; f < fdps_.size(); ++f) {
        if (fdps_[f].id != FdpId{2, 1}) continue;
        for (const InfluenceEntry& e : rows_[f * 3 + 1]) jaw_side[e.vertex] = 1;
      }
      std::vector<char> reached(n, 0);
      for (int a = 0; a < 3; ++a) {
        std::fill(reached.begin(), reached.end(), 0);
        for (std::size_t f = 0; f < fdps_.size(); ++f) {
          if (fdps_[f].id == FdpId{2, 1}) continue;
          for (const InfluenceEntry& e : rows_[f * 3 + a]) reached[e.vertex] = 1;
        }
        for (std::uint32_t v = 0; v < n; ++v) {
          if (reached[v]) pass_support[a].push_back(v);
        }
      }
    }
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      for (int a = 0; a < 3; ++a) {
        auto& row = rows_[f * 3 + a];
        if (row.empty()) continue;
        support.clear();
        for (const InfluenceEntry& e : row) {
          w[e.vertex] = e.weight;
          in_support[e.vertex] = 1;
          support.push_back(e.vertex);
        }
        if (!paper_ && fdps_[f].id != FdpId{2, 1}) {
          const char side = jawCarries(fdps_[f].id) ? 1 : 0;
          for (std::uint32_t v : pass_support[a]) {
            if (!in_support[v] && jaw_side[v] == side) in_support[v] = 1, support.push_back(v);
          }
        }
        // The jaw's carried FDPs stay at 1 on every axis, and so does all the skin the jaw carries
        // whole (field 1): smoothing only its edges keeps the chin rigid (pinning 2.1 alone left
        // it a cusp, the skin round it lagging).
        const bool jaw = fdps_[f].id == FdpId{2, 1};
        for (std::size_t g = 0; g < fdps_.size(); ++g) {
          if ((passMask(fdps_[g].id) & (1 << a)) || (jaw && jawCarries(fdps_[g].id)))
            pinned[fdps_[g].vertex] = 1;
        }
        if (jaw) {
          for (std::uint32_t v : support) pinned[v] = pinned[v] || w[v] >= 1.0f;
        }
        // The jaw's field spans the lower face and its share jumps where the paper's selection drops
        // a lower-lip FDP: smoothed twice as far (4 x the passes, at every density: a cap of its own
        // below 4 x kMaxSmoothingPasses smoothed a denser mesh's jaw less far).
        const int region_passes = jaw ? kJawSmoothing * passes : passes;
        for (int pass = 0; pass < region_passes; ++pass) {
          for (std::uint32_t v : support) {
            if (pinned[v]) {
              next[v] = w[v];
              continue;
            }
            float sum = w[v];
            const auto around = solver_.neighbours(v);
            for (std::uint32_t u : around) sum += w[u];
            next[v] = sum / static_cast<float>(around.size() + 1);
          }
          for (std::uint32_t v : support) w[v] = next[v];
        }
        std::sort(support.begin(), support.end());
        if (!jaw && !paper_) {
          // kNearestFellow: the smoothed weights fade back to the built ones near the pass's FDPs
          // (smoothstep of the path to the nearest over `length`). Smoothing there pulled the
          // region round its pinned FDP into a cusp, to 0.4 at 1.6 mm from the default head's mouth
          // corner, whose FAPs move it 8 mm. The fade is the same for every region of the pass, so
          // sums stay at most 1.
          for (const InfluenceEntry& e : row) built[e.vertex] = e.weight;
          for (std::uint32_t v : support) {
            const float t = std::clamp(nearest_fdp[a][v] / length, 0.0f, 1.0f);
            w[v] = built[v] + (w[v] - built[v]) * (t * t * (3 - 2 * t));
            built[v] = 0;
          }
        }
        row.clear();
        for (std::uint32_t v : support) {
          if (w[v] >= InfluenceOptions::kMinWeight) row.push_back({v, std::min(w[v], 1.0f)});
          w[v] = next[v] = 0;
          in_support[v] = 0;
        }
        for (std::size_t g = 0; g < fdps_.size(); ++g) pinned[fdps_[g].vertex] = 0;
        for (std::uint32_t v : support) pinned[v] = 0;
      }
    }
  }

  // kNearestFellow: the jaw's field and the regions of the FDPs it does not carry (the upper lip, the
  // lip corners) partition unity: w_jaw <= 1 - (their y weights' sum) at every vertex. The jaw's
  // motion stands for the carried FDPs' (w_jaw is their share of the y pass), so on a vertex shared
  // with the corners the two together must not pass 1; smoothed four times as far as the lip regions,
  // the field reached past that near the corners (0.05 beside the ICT head's inner corner, where
  // corner and jaw drop together in jawOpen: its triangles there folded and the guard stopped the
  // jaw). A min of continuous fields: the field stays continuous.
  void partitionJaw() {
    if (paper_) return;
    std::int32_t chin = -1;
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      if (fdps_[f].id == FdpId{2, 1}) chin = static_cast<std::int32_t>(f);
    }
    if (chin < 0) return;
    std::vector<float> others(mesh_.positions.size(), 0.0f);
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      if (jawCarries(fdps_[f].id)) continue;
      for (const InfluenceEntry& e : rows_[f * 3 + 1]) others[e.vertex] += e.weight;
    }
    for (int a = 0; a < 3; ++a) {
      auto& row = rows_[static_cast<std::size_t>(chin) * 3 + a];
      for (InfluenceEntry& e : row) e.weight = std::min(e.weight, std::max(0.0f, 1.0f - others[e.vertex]));
      std::erase_if(row, [](const InfluenceEntry& e) { return e.weight < InfluenceOptions::kMinWeight; });
    }
  }

  // kNearestFellow: the jaw's field may not rise along the skin's upward direction faster than
  // `max_rise` per model unit (see the header). FAP 3 moves a vertex down by J w (J = open_jaw *
  // MNS); on a triangle whose field rises upward by s (the in-plane gradient of w dotted with +y,
  // = sum of w_i (grad phi_i . y) over its corners, phi_i the barycentric coordinates) the posed
  // area projected on the rest plane is (1 - J s) of the rest area, exactly (the motion is along y
  // alone): it turns over once J s passes 1. Where a triangle rises faster, its corners with grad
  // phi_i . y > 0 (the upper ones) are lowered by the least-squares step that brings it to
  // max_rise, sweep after sweep (a lowered corner can make the triangle above it rise: the limit
  // runs up the skin) until none rises faster. FDP vertices keep their weight. Lowering only: the
  // field still partitions unity or less with the regions the jaw does not carry.
  void limitJawRise(float max_rise) {
    if (paper_ || !(max_rise > 0)) return;
    std::int32_t chin = -1;
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      if (fdps_[f].id == FdpId{2, 1}) chin = static_cast<std::int32_t>(f);
    }
    if (chin < 0 || rows_[static_cast<std::size_t>(chin) * 3 + 1].empty()) return;
    const std::size_t n = mesh_.positions.size();
    std::vector<float> w(n, 0.0f);
    for (const InfluenceEntry& e : rows_[static_cast<std::size_t>(chin) * 3 + 1]) w[e.vertex] = e.weight;
    std::vector<char> pinned(n, 0);
    for (const FeaturePoint& point : fdps_) pinned[point.vertex] = 1;
    // Per triangle with a corner in the field: grad phi_i . y for its three corners.
    struct Rise {
      glm::uvec3 corners;
      glm::vec3 rate;
    };
    std::vector<Rise> rises;
    for (const glm::uvec3& t : mesh_.triangles) {
      if (!(w[t.x] > 0 || w[t.y] > 0 || w[t.z] > 0)) continue;
      const glm::vec3 a = mesh_.positions[t.x], b = mesh_.positions[t.y], c = mesh_.positions[t.z];
      const glm::vec3 normal = glm::cross(b - a, c - a);
      const float area2 = glm::dot(normal, normal);  // (twice the area)^2
      if (!(area2 > 0)) continue;
      // grad phi_i = normal x (edge opposite i, in the triangle's order) / |normal|^2.
      const glm::vec3 up(0, 1, 0);
      rises.push_back(
          {t, glm::vec3(glm::dot(glm::cross(normal, c - b), up), glm::dot(glm::cross(normal, a - c), up),
                        glm::dot(glm::cross(normal, b - a), up)) /
                  area2});
    }
    for (int sweep = 0; sweep < kJawRiseSweeps; ++sweep) {
      bool changed = false;
      for (const Rise& r : rises) {
        const std::uint32_t v[3] = {r.corners.x, r.corners.y, r.corners.z};
        float rise = 0, squares = 0;
        for (int k = 0; k < 3; ++k) {
          rise += r.rate[k] * w[v[k]];
          if (r.rate[k] > 0 && !pinned[v[k]] && w[v[k]] > 0) squares += r.rate[k] * r.rate[k];
        }
        if (!(rise > max_rise * kJawRiseSlack) || !(squares > 0)) continue;
        const float step = (rise - max_rise) / squares;
        for (int k = 0; k < 3; ++k) {
          if (r.rate[k] > 0 && !pinned[v[k]]) w[v[k]] = std::max(0.0f, w[v[k]] - step * r.rate[k]);
        }
        changed = true;
      }
      if (!changed) break;
    }
    for (int a = 0; a < 3; ++a) {
      auto& row = rows_[static_cast<std::size_t>(chin) * 3 + a];
      if (row.empty()) continue;
      for (InfluenceEntry& e : row) e.weight = std::min(e.weight, w[e.vertex]);
      std::erase_if(row, [](const InfluenceEntry& e) { return e.weight < InfluenceOptions::kMinWeight; });
    }
  }

  void applyEdits(std::span<const ResolvedOverride> overrides) {
    for (const ResolvedOverride& o : overrides) {
      if (o.mesh != mesh_index_) continue;
      for (std::size_t f = 0; f < fdps_.size(); ++f) {
        if (fdps_[f].id != o.fdp) continue;
        for (int a = 0; a < 3; ++a) {
          if (!(o.axis < 0 || o.axis == a) || !(axisMask(o.fdp) & (1 << a))) continue;
          auto& row = rows_[f * 3 + a];
          std::erase_if(row, [&](const InfluenceEntry& e) {
            return std::find(o.source->exclude.begin(), o.source->exclude.end(), e.vertex) !=
                   o.source->exclude.end();
          });
          for (const WeightOverride& set : o.source->weights) {
            const auto it =
                std::lower_bound(row.begin(), row.end(), set.vertex,
                                 [](const InfluenceEntry& e, std::uint32_t v) { return e.vertex < v; });
            const float w = static_cast<float>(set.weight);
            if (it != row.end() && it->vertex == set.vertex) {
              if (w > 0)
                it->weight = w;
              else
                row.erase(it);
            } else if (w > 0) {
              row.insert(it, {set.vertex, w});
            }
          }
        }
      }
    }
  }

  void emit(std::vector<std::tuple<FdpId, int, std::uint32_t, std::vector<InfluenceEntry>>>& out) {
    for (std::size_t f = 0; f < fdps_.size(); ++f) {
      for (int a = 0; a < 3; ++a) {
        auto& row = rows_[f * 3 + a];
        if (!row.empty()) out.emplace_back(fdps_[f].id, a, mesh_index_, std::move(row));
      }
    }
  }

 private:
  glm::vec3 position(std::uint32_t fdp) const { return mesh_.positions[fdps_[fdp].vertex]; }

  const SubMesh& mesh_;
  std::uint32_t mesh_index_;
  std::vector<FeaturePoint> fdps_;
  GeodesicSolver solver_;
  std::vector<float> scale_;    // per (fdp, axis): override reach
  bool paper_ = false;          // InfluenceOptions::Weights::kPaper
  std::vector<float> reach_;    // per (fdp, axis): distance to the nearest other FDP of the pass
  float outward_reach_ = 0;     // how far a region reaches beyond the FDPs' hull
  std::vector<float> between_;  // per (fdp, fdp): path length, infinity beyond the radius
  std::vector<std::uint32_t> offsets_;
  std::vector<Candidate> candidates_;
  std::vector<std::vector<InfluenceEntry>> rows_;  // per (fdp, axis)
};

// (L / mean edge)^2 umbrella passes diffuse about L (see InfluenceOptions::smoothing_es).
int smoothingPasses(const SubMesh& mesh, float length) {
  if (!(length > 0) || mesh.triangles.empty()) return 0;
  double total = 0;
  for (const glm::uvec3& t : mesh.triangles) {
    const auto& p = mesh.positions;
    total += glm::distance(p[t.x], p[t.y]) + glm::distance(p[t.y], p[t.z]) + glm::distance(p[t.z], p[t.x]);
  }
  const double edge = total / (3.0 * static_cast<double>(mesh.triangles.size()));
  if (!(edge > 0)) return 0;
  const double passes = std::round(std::pow(length / edge, 2.0));
  return static_cast<int>(std::min<double>(passes, InfluenceOptions::kMaxSmoothingPasses));
}

}  // namespace

std::optional<glm::vec3> jawPivot(const FaceModel& model, float es0) {
  const auto chin = model.fdpPosition({2, 1});
  if (!chin) return std::nullopt;
  const auto ear_l = model.fdpPosition({10, 9}), ear_r = model.fdpPosition({10, 10});
  return ear_l && ear_r ? (*ear_l + *ear_r) * 0.5f : *chin + glm::vec3(0, 1.0f, -1.2f) * es0;
}

bool jawCarries(FdpId id) {
  static constexpr FdpId kJaw[] = {{2, 1}, {2, 3}, {2, 8}, {2, 9}, {2, 10}, {8, 2}, {8, 7}, {8, 8}};
  return std::find(std::begin(kJaw), std::end(kJaw), id) != std::end(kJaw);
}

InfluenceTable buildInfluence(const FaceModel& model, const InfluenceOptions& options) {
  const Fapu fapu = computeFapu(model);
  const Fapu animated = modelFapu(model);  // the units FAP 3 moves the jaw in (face/deformer.h)
  const float es0 = fapu.es * 1024.0f;
  const std::vector<ResolvedOverride> overrides = resolveOverrides(model, options.overrides);
  std::vector<std::string> warnings;
  const RigidParts rigid = rigidParts(model, es0, warnings);

  std::vector<std::tuple<FdpId, int, std::uint32_t, std::vector<InfluenceEntry>>> rows;
  for (std::uint32_t m = 0; m < model.meshes.size(); ++m) {
    const SubMesh& mesh = model.meshes[m];
    const bool tongue = static_cast<std::int32_t>(m) == rigid.tongue_mesh;
    if (mesh.role != PartRole::kSkin && !tongue) continue;
    std::vector<FeaturePoint> fdps;
    for (const FeaturePoint& point : model.feature_points) {
      if (point.mesh != m || (point.id.group == 6) != tongue || passMask(point.id) == 0) continue;
      if (siteOf(model, point).id == point.id) fdps.push_back(point);
    }
    if (fdps.empty()) continue;
    MeshBuilder builder(mesh, m, std::move(fdps), options.radius_es * es0, options.weights, overrides);
    for (int axis = 0; axis < 3; ++axis) builder.pass(axis);
    builder.jawRegions();
    builder.smooth(smoothingPasses(mesh, options.smoothing_es * es0), options.smoothing_es * es0);
    builder.partitionJaw();
    builder.limitJawRise(kJawRiseLimit / (kJawRiseMns * animated.mns));
    builder.applyEdits(overrides);
    builder.emit(rows);
  }
  attachToSkin(model, options.attach_es * es0, rows);
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
           std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
  });
  std::vector<InfluenceRegion> regions;
  std::vector<InfluenceEntry> entries;
  for (auto& [fdp, axis, mesh, row] : rows) {
    InfluenceRegion region{fdp, static_cast<std::uint8_t>(axis), mesh,
                           static_cast<std::uint32_t>(entries.size()), 0};
    entries.insert(entries.end(), row.begin(), row.end());
    region.end = static_cast<std::uint32_t>(entries.size());
    regions.push_back(region);
  }
  std::vector<std::uint32_t> counts;
  for (const SubMesh& mesh : model.meshes)
    counts.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
  return InfluenceTableWriter::make(std::move(regions), std::move(entries), rigid, meshHash(model),
                                    std::move(counts), std::move(warnings));
}

InfluenceStats influenceStats(const InfluenceTable& table) {
  InfluenceStats stats;
  stats.regions = table.regions().size();
  stats.entries = table.entries().size();
  std::vector<std::vector<std::uint32_t>> per_vertex(table.meshVertexCounts().size());
  for (std::size_t m = 0; m < per_vertex.size(); ++m) per_vertex[m].assign(table.meshVertexCounts()[m], 0);
  for (const InfluenceRegion& region : table.regions()) {
    stats.max_region = std::max<std::size_t>(stats.max_region, region.end - region.begin);
    for (const InfluenceEntry& e : table.entries(region)) ++per_vertex[region.mesh][e.vertex];
  }
  for (const auto& counts : per_vertex) {
    for (std::uint32_t c : counts) {
      if (c == 0) continue;
      ++stats.influenced_vertices;
      stats.max_influences = std::max<std::size_t>(stats.max_influences, c);
    }
  }
  if (stats.influenced_vertices) {
    stats.influences_per_vertex =
        static_cast<double>(stats.entries) / static_cast<double>(stats.influenced_vertices);
  }
  if (stats.regions)
    stats.vertices_per_region = static_cast<double>(stats.entries) / static_cast<double>(stats.regions);
  return stats;
}

}  // namespace mien::face::offline
