// FDP placement from 68 landmarks and the face's geometry; the rules are in fdp_placement.h.
#include "face/offline/fdp_placement.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "config/json_input.h"

namespace mien::face::offline {
namespace {

constexpr const char* kPlacer = "face::offline::placeFdps";
constexpr float kInf = std::numeric_limits<float>::max();

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool named(const SubMesh& mesh, std::initializer_list<const char*> words) {
  const std::string name = lower(mesh.name);
  return std::any_of(words.begin(), words.end(),
                     [&](const char* w) { return name.find(w) != std::string::npos; });
}

glm::vec3 centroid(const SubMesh& mesh) {
  glm::vec3 sum(0.0f);
  for (const glm::vec3& p : mesh.positions) sum += p;
  return mesh.positions.empty() ? sum : sum / static_cast<float>(mesh.positions.size());
}

struct VertexRef {
  std::uint32_t mesh = 0, vertex = 0;
};

class Placer {
 public:
  Placer(const FaceModel& model, const Landmarks& landmarks) : model_(model) {
    locateLandmarks(landmarks);
    const auto x = [&](int i) { return lm_[static_cast<std::size_t>(i)].x; };
    mid_ = (x(8) + x(27) + x(28) + x(29) + x(30) + x(33) + x(51) + x(57)) / 8.0f;
    mw_ = std::abs(x(54) - x(48));
    if (!(x(45) > x(36)) || !(x(54) > x(48))) {
      throw InputError(
          errorText(kPlacer, "landmark sides",
                    "landmark 45 (left outer eye corner) at larger x than 36 (+x is the face's left)",
                    "x " + std::to_string(x(45)) + " and " + std::to_string(x(36))));
    }
    tolerance_ = 0.05f * mw_;
    const SubMesh& face = mesh(face_);
    double length = 0;
    for (const glm::uvec3& t : face.triangles) {
      length += glm::distance(face.positions[t.x], face.positions[t.y]) +
                glm::distance(face.positions[t.y], face.positions[t.z]) +
                glm::distance(face.positions[t.z], face.positions[t.x]);
    }
    edge_ = face.triangles.empty() ? 0.01f * mw_ : static_cast<float>(length / (3.0 * face.triangles.size()));
  }

  FdpPlacement run() {
    placeFromLandmarks();
    placeContours();
    placeChinAndNose();
    placeEyes();
    placeEyelidsAndCheeks();
    placeTeethAndTongue();
    placeEars();
    placeHead();
    std::sort(out_.placed.begin(), out_.placed.end(),
              [](const FeaturePoint& a, const FeaturePoint& b) { return a.id < b.id; });
    std::sort(out_.rules.begin(), out_.rules.end());
    for (const FdpInfo& info : fdpTable()) {
      const bool placed = std::any_of(out_.placed.begin(), out_.placed.end(),
                                      [&](const FeaturePoint& p) { return p.id == info.id; });
      const bool reported = std::any_of(out_.missing.begin(), out_.missing.end(),
                                        [&](const auto& m) { return m.first == info.id; });
      if (!placed && !reported) out_.missing.push_back({info.id, "no rule placed it"});
    }
    std::sort(out_.missing.begin(), out_.missing.end());
    return std::move(out_);
  }

 private:
  const SubMesh& mesh(std::uint32_t m) const { return model_.meshes[m]; }
  glm::vec3 position(VertexRef v) const { return model_.meshes[v.mesh].positions[v.vertex]; }
  glm::vec3 fdp(FdpId id) const { return position(*found(id)); }
  std::optional<VertexRef> found(FdpId id) const {
    for (const FeaturePoint& p : out_.placed) {
      if (p.id == id) return VertexRef{p.mesh, p.vertex};
    }
    return std::nullopt;
  }
  bool has(FdpId id) const { return found(id).has_value(); }
  // Skin as the rules mean it: skin-role meshes that are not teeth, eye or tongue parts by name.
  bool skin(std::uint32_t m) const {
    return mesh(m).role == PartRole::kSkin && !named(mesh(m), {"teeth", "tooth", "eye", "iris", "pupil",
                                                               "sclera", "lacrimal", "tongue", "lash"});
  }
  bool midline(const glm::vec3& p) const { return std::abs(p.x - mid_) <= tolerance_; }

  void place(FdpId id, VertexRef v, std::string rule) {
    out_.placed.push_back({id, v.mesh, v.vertex});
    out_.rules.push_back({id, std::move(rule)});
  }
  void missing(FdpId id, std::string why) { out_.missing.push_back({id, std::move(why)}); }

  void locateLandmarks(const Landmarks& landmarks) {
    // Source vertex -> (mesh, vertex), preferring skin meshes where a vertex is on a seam.
    std::vector<std::optional<VertexRef>> lookup;
    const bool by_source = model_.source_vertex_count > 0;
    if (by_source) {
      lookup.resize(model_.source_vertex_count);
      for (int pass = 0; pass < 2; ++pass) {
        for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
          const SubMesh& sub = model_.meshes[m];
          if ((sub.role == PartRole::kSkin) != (pass == 0)) continue;
          for (std::uint32_t v = 0; v < sub.source_vertices.size(); ++v) {
            if (!lookup[sub.source_vertices[v]]) lookup[sub.source_vertices[v]] = VertexRef{m, v};
          }
        }
      }
    } else {
      for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
        for (std::uint32_t v = 0; v < model_.meshes[m].positions.size(); ++v)
          lookup.push_back(VertexRef{m, v});
      }
    }
    std::map<std::uint32_t, int> votes;
    for (int i = 0; i < kLandmarkCount; ++i) {
      const std::uint32_t index = landmarks[static_cast<std::size_t>(i)];
      if (index >= lookup.size() || !lookup[index]) {
        throw InputError(errorText(kPlacer, "landmark " + std::to_string(i),
                                   "a vertex index below " + std::to_string(lookup.size()) +
                                       (by_source ? " used by a face of the model" : ""),
                                   std::to_string(index)));
      }
      landmark_[static_cast<std::size_t>(i)] = *lookup[index];
      lm_[static_cast<std::size_t>(i)] = position(*lookup[index]);
      ++votes[lookup[index]->mesh];
    }
    face_ = std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
              return a.second < b.second;
            })->first;
    // Landmarks off the face mesh move to its nearest vertex, so that neighbours share one surface.
    for (int i = 0; i < kLandmarkCount; ++i) {
      if (landmark_[static_cast<std::size_t>(i)].mesh != face_) {
        landmark_[static_cast<std::size_t>(i)] = {face_, nearest(face_, lm_[static_cast<std::size_t>(i)])};
      }
    }
  }

  std::uint32_t nearest(std::uint32_t m, const glm::vec3& point) const {
    const SubMesh& sub = mesh(m);
    std::uint32_t best = 0;
    float best_d = kInf;
    for (std::uint32_t v = 0; v < sub.positions.size(); ++v) {
      const glm::vec3 d = sub.positions[v] - point;
      const float d2 = glm::dot(d, d);
      if (d2 < best_d) best_d = d2, best = v;
    }
    return best;
  }

  // The forward-facing face-mesh vertex a frontal camera sees at (x, y).
  VertexRef surface(float x, float y) const {
    const SubMesh& sub = mesh(face_);
    const float radius = 1.5f * edge_;
    std::optional<std::uint32_t> best, closest;
    float best_z = -kInf, closest_d = kInf;
    for (std::uint32_t v = 0; v < sub.positions.size(); ++v) {
      const glm::vec3 p = sub.positions[v];
      if (sub.normals.size() == sub.positions.size() && sub.normals[v].z <= 0) continue;
      const float d = std::hypot(p.x - x, p.y - y);
      if (d <= radius && p.z > best_z) best_z = p.z, best = v;
      if (d < closest_d) closest_d = d, closest = v;
    }
    return {face_, best ? *best : closest.value_or(0)};
  }

  // The point of `polyline` (landmark numbers) at `x`, linearly between its landmarks.
  glm::vec3 contourAt(std::initializer_list<int> polyline, float x) const {
    const std::vector<int> ids(polyline);
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      const glm::vec3 a = lm_[static_cast<std::size_t>(ids[k])],
                      b = lm_[static_cast<std::size_t>(ids[k + 1])];
      if ((x - a.x) * (x - b.x) <= 0 && a.x != b.x) return a + (b - a) * ((x - a.x) / (b.x - a.x));
    }
    return lm_[static_cast<std::size_t>(ids.front())];
  }

  void fromLandmark(FdpId id, int i) {
    place(id, landmark_[static_cast<std::size_t>(i)], "landmark " + std::to_string(i));
  }

  void placeFromLandmarks() {
    const std::pair<FdpId, int> table[] = {
        {{2, 2}, 62},  {{2, 3}, 66}, {{2, 4}, 64}, {{2, 5}, 60},  {{2, 11}, 9},  {{2, 12}, 7}, {{2, 13}, 13},
        {{2, 14}, 3},  {{3, 7}, 45}, {{3, 8}, 39}, {{3, 11}, 42}, {{3, 12}, 36}, {{4, 1}, 22}, {{4, 2}, 21},
        {{4, 5}, 26},  {{4, 6}, 17}, {{8, 1}, 51}, {{8, 2}, 57},  {{8, 3}, 54},  {{8, 4}, 48}, {{8, 9}, 50},
        {{8, 10}, 52}, {{9, 4}, 31}, {{9, 5}, 35}, {{9, 15}, 33}};
    for (const auto& [id, i] : table) fromLandmark(id, i);
    const auto highest = [&](FdpId id, std::initializer_list<int> ids) {
      int best = *ids.begin();
      for (int i : ids) {
        if (lm_[static_cast<std::size_t>(i)].y > lm_[static_cast<std::size_t>(best)].y) best = i;
      }
      place(id, landmark_[static_cast<std::size_t>(best)],
            "landmark " + std::to_string(best) + ", the highest of the brow");
    };
    highest({4, 3}, {23, 24, 25});
    highest({4, 4}, {18, 19, 20});
  }

  void onContour(FdpId id, std::initializer_list<int> polyline, float x, const std::string& what) {
    place(id, {face_, nearest(face_, contourAt(polyline, x))}, what);
  }

  void placeContours() {
    const auto x = [&](FdpId id) { return fdp(id).x; };
    onContour({2, 6}, {62, 63, 64}, 0.5f * (x({2, 2}) + x({2, 4})), "inner upper lip contour 62-64");
    onContour({2, 7}, {62, 61, 60}, 0.5f * (x({2, 2}) + x({2, 5})), "inner upper lip contour 62-60");
    onContour({2, 8}, {66, 65, 64}, 0.5f * (x({2, 3}) + x({2, 4})), "inner lower lip contour 66-64");
    onContour({2, 9}, {66, 67, 60}, 0.5f * (x({2, 3}) + x({2, 5})), "inner lower lip contour 66-60");
    onContour({8, 5}, {51, 52, 53, 54}, 0.5f * (x({8, 3}) + x({8, 1})), "outer upper lip contour 51-54");
    onContour({8, 6}, {51, 50, 49, 48}, 0.5f * (x({8, 4}) + x({8, 1})), "outer upper lip contour 51-48");
    onContour({8, 7}, {57, 56, 55, 54}, 0.5f * (x({8, 3}) + x({8, 2})), "outer lower lip contour 57-54");
    onContour({8, 8}, {57, 58, 59, 48}, 0.5f * (x({8, 4}) + x({8, 2})), "outer lower lip contour 57-48");
    const float left = 0.5f * (x({3, 7}) + x({3, 11})), right = 0.5f * (x({3, 8}) + x({3, 12}));
    onContour({3, 1}, {42, 43, 44, 45}, left, "upper lid contour 42-45");
    onContour({3, 3}, {42, 47, 46, 45}, left, "lower lid contour 42-45");
    onContour({3, 2}, {39, 38, 37, 36}, right, "upper lid contour 39-36");
    onContour({3, 4}, {39, 40, 41, 36}, right, "lower lid contour 39-36");
  }

  void placeChinAndNose() {
    const SubMesh& face = mesh(face_);
    const bool have_normals = face.normals.size() == face.positions.size();
    std::optional<std::uint32_t> chin;
    for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
      const glm::vec3 p = face.positions[v];
      const bool front =
          !have_normals || face.normals[v].z >= -face.normals[v].y;  // faces forward more than down
      if (!midline(p) || glm::distance(p, lm_[8]) > 0.5f * mw_ || !front) continue;
      if (!chin || p.y < face.positions[*chin].y) chin = v;
    }
    place({2, 1}, {face_, chin.value_or(landmark_[8].vertex)},
          "lowest midline vertex of the chin's front near landmark 8");
    const float top = fdp({8, 2}).y, bottom = fdp({2, 1}).y;
    std::optional<std::uint32_t> boss;
    for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
      const glm::vec3 p = face.positions[v];
      if (!midline(p) || p.y > top || p.y < bottom) continue;
      if (!boss || p.z > face.positions[*boss].z) boss = v;
    }
    place({2, 10}, {face_, boss.value_or(found({2, 1})->vertex)},
          "most forward midline vertex between 8.2 and 2.1");

    const float reach = glm::distance(lm_[30], lm_[27]);
    std::optional<std::uint32_t> tip;
    for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
      const glm::vec3 p = face.positions[v];
      if (glm::distance(p, lm_[30]) > reach) continue;
      if (!tip || p.z > face.positions[*tip].z) tip = v;
    }
    place({9, 3}, {face_, tip.value_or(landmark_[30].vertex)}, "most forward vertex near landmark 30");
    for (const bool left : {true, false}) {
      const glm::vec3 base = lm_[left ? 35 : 31];
      const float limit = 1.6f * std::abs(base.x - mid_);
      std::optional<std::uint32_t> ala;
      for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
        const glm::vec3 p = face.positions[v];
        if (p.y < lm_[33].y || p.y > lm_[30].y || p.z < base.z || std::abs(p.x - mid_) > limit) continue;
        if (!ala || (left ? p.x > face.positions[*ala].x : p.x < face.positions[*ala].x)) ala = v;
      }
      place(left ? FdpId{9, 1} : FdpId{9, 2}, {face_, ala.value_or(landmark_[left ? 35 : 31].vertex)},
            "outermost nose-wing vertex between landmarks 33 and 30");
    }
    const float d = std::abs(fdp({3, 11}).x - fdp({3, 8}).x) / 4;
    place({9, 6}, surface(mid_ - d, lm_[28].y), "nose side at landmark 28's height, right");
    place({9, 7}, surface(mid_ + d, lm_[28].y), "nose side at landmark 28's height, left");
    const float y = 0.5f * (fdp({9, 6}).y + fdp({9, 3}).y);
    place({9, 12}, surface(mid_, y), "nose ridge midway between 9.6 and 9.3");
    place({9, 13}, surface(mid_ + d, y), "nose side midway between 9.6 and 9.3, left");
    place({9, 14}, surface(mid_ - d, y), "nose side midway between 9.6 and 9.3, right");
  }

  void placeEyes() {
    for (const bool left : {true, false}) {
      const FdpId id = left ? FdpId{3, 5} : FdpId{3, 6};
      std::vector<std::uint32_t> eyes, irises, balls;
      for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
        const SubMesh& sub = mesh(m);
        if (sub.positions.empty()) continue;
        const bool eye_named = named(sub, {"eye", "iris", "pupil", "sclera", "lacrimal"});
        const bool eye_role = sub.role == PartRole::kLeftEye || sub.role == PartRole::kRightEye;
        if (!eye_named && !eye_role) continue;
        const bool on_left = centroid(sub).x >= mid_;
        if (named(sub, {"iris", "pupil"})) {
          if (on_left == left) irises.push_back(m), eyes.push_back(m);
        } else if (named(sub, {"sclera", "eyeball"}) ||
                   (eye_role && !named(sub, {"blend", "occlusion", "lacrimal"}))) {
          if (on_left == left) balls.push_back(m), eyes.push_back(m);
        } else {
          side_other_.push_back(m);  // eye-named parts that are not the eyeball
        }
      }
      if (eyes.empty()) {
        missing(id, "no eye mesh on the face's " + std::string(left ? "left" : "right"));
        continue;
      }
      for (std::uint32_t m : eyes) out_.roles.push_back({m, left ? PartRole::kLeftEye : PartRole::kRightEye});
      glm::vec3 centre(0.0f);
      std::size_t count = 0;
      for (std::uint32_t m : balls.empty() ? eyes : balls) {
        for (const glm::vec3& p : mesh(m).positions) centre += p, ++count;
      }
      centre /= static_cast<float>(count);
      // The gaze at rest is +z (face_model.h); the pupil is the front vertex nearest that axis.
      std::optional<VertexRef> best;
      float best_off = kInf;
      for (std::uint32_t m : irises.empty() ? eyes : irises) {
        for (std::uint32_t v = 0; v < mesh(m).positions.size(); ++v) {
          const glm::vec3 d = mesh(m).positions[v] - centre;
          const float off = std::hypot(d.x, d.y) - 1e-3f * d.z;
          if (d.z > 0 && off < best_off) best_off = off, best = VertexRef{m, v};
        }
      }
      if (!best) {
        missing(id, "no eye vertex in front of the eye's centre");
        continue;
      }
      place(id, *best,
            irises.empty() ? "front eye vertex nearest the eye centre's +z axis"
                           : "front iris vertex nearest the eyeball centre's +z axis");
    }
    std::sort(side_other_.begin(), side_other_.end());
    side_other_.erase(std::unique(side_other_.begin(), side_other_.end()), side_other_.end());
    for (std::uint32_t m : side_other_) out_.roles.push_back({m, PartRole::kOther});
  }

  void placeEyelidsAndCheeks() {
    for (const bool left : {true, false}) {
      const glm::vec3 upper = fdp(left ? FdpId{3, 1} : FdpId{3, 2}),
                      lower = fdp(left ? FdpId{3, 3} : FdpId{3, 4});
      const float h = (fdp(left ? FdpId{4, 3} : FdpId{4, 4}).y - upper.y) / 3;
      place(left ? FdpId{3, 13} : FdpId{3, 14}, surface(upper.x, upper.y + h),
            "a third of the way from 3.1/3.2 to the brow");
      place(left ? FdpId{3, 9} : FdpId{3, 10}, surface(lower.x, lower.y - h),
            "below 3.3/3.4 by the same height");
      const glm::vec3 corner = fdp(left ? FdpId{8, 3} : FdpId{8, 4});
      place(left ? FdpId{5, 1} : FdpId{5, 2}, surface(0.5f * (corner.x + lm_[left ? 12 : 4].x), corner.y),
            "cheek midway between the lip corner and the jaw line (landmark 12 / 4)");
      const FdpId pupil = left ? FdpId{3, 5} : FdpId{3, 6};
      const float eye_x = has(pupil) ? fdp(pupil).x : upper.x;
      const float outer_x = fdp(left ? FdpId{3, 7} : FdpId{3, 12}).x;
      place(left ? FdpId{5, 3} : FdpId{5, 4},
            surface(0.5f * (eye_x + outer_x), 0.5f * (fdp({9, 15}).y + fdp({9, 12}).y)),
            "cheek bone below the outer half of the eye, between 9.15 and 9.12 in height");
    }
  }

  // Connected parts of a mesh, as vertex lists.
  static std::vector<std::vector<std::uint32_t>> components(const SubMesh& sub) {
    std::vector<std::uint32_t> parent(sub.positions.size());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    const auto root = [&](std::uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const glm::uvec3& t : sub.triangles) {
      parent[root(t.x)] = root(t.y);
      parent[root(t.y)] = root(t.z);
    }
    std::map<std::uint32_t, std::vector<std::uint32_t>> groups;
    for (std::uint32_t v = 0; v < parent.size(); ++v) groups[root(v)].push_back(v);
    std::vector<std::vector<std::uint32_t>> out;
    for (auto& [unused, list] : groups) out.push_back(std::move(list));
    return out;
  }

  void placeTeethAndTongue() {
    std::vector<VertexRef> upper, lower;
    bool any_teeth = false;
    for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
      const SubMesh& sub = mesh(m);
      const bool teeth = named(sub, {"teeth", "tooth"}) || sub.role == PartRole::kUpperTeeth ||
                         sub.role == PartRole::kLowerTeeth;
      if (!teeth || sub.positions.empty()) continue;
      any_teeth = true;
      const bool up = sub.role == PartRole::kUpperTeeth || named(sub, {"up", "top"});
      const bool low = sub.role == PartRole::kLowerTeeth || named(sub, {"low", "bot"});
      if (up != low) {
        for (std::uint32_t v = 0; v < sub.positions.size(); ++v) (up ? upper : lower).push_back({m, v});
        out_.roles.push_back({m, up ? PartRole::kUpperTeeth : PartRole::kLowerTeeth});
        continue;
      }
      // One mesh, both rows: two-means over the heights of its parts' centroids.
      const auto parts = components(sub);
      std::vector<float> heights;
      for (const auto& part : parts) {
        float y = 0;
        for (std::uint32_t v : part) y += sub.positions[v].y;
        heights.push_back(y / static_cast<float>(part.size()));
      }
      float hi = *std::max_element(heights.begin(), heights.end()),
            lo = *std::min_element(heights.begin(), heights.end());
      for (int round = 0; round < 20; ++round) {
        const float cut = 0.5f * (hi + lo);
        float sum_hi = 0, sum_lo = 0;
        int n_hi = 0, n_lo = 0;
        for (float y : heights) (y >= cut ? (sum_hi += y, ++n_hi) : (sum_lo += y, ++n_lo));
        if (n_hi == 0 || n_lo == 0) break;
        hi = sum_hi / static_cast<float>(n_hi), lo = sum_lo / static_cast<float>(n_lo);
      }
      const float cut = 0.5f * (hi + lo);
      for (std::size_t k = 0; k < parts.size(); ++k) {
        for (std::uint32_t v : parts[k]) (heights[k] >= cut ? upper : lower).push_back({m, v});
      }
      out_.roles.push_back({m, PartRole::kUpperTeeth});
      out_.warnings.push_back(
          "mesh " + sub.name + " holds both rows of teeth (" + std::to_string(parts.size()) +
          " parts, split by height for 9.8-9.11); a sidecar cannot split a mesh: taken as upper_teeth");
    }
    const auto extreme = [&](const std::vector<VertexRef>& row, bool highest) -> std::optional<VertexRef> {
      std::optional<VertexRef> best;
      for (const VertexRef& v : row) {
        const glm::vec3 p = position(v);
        if (std::abs(p.x - mid_) > 0.1f * mw_) continue;
        if (!best || (highest ? p.y > position(*best).y : p.y < position(*best).y)) best = v;
      }
      return best;
    };
    const auto teeth = [&](FdpId id, const std::vector<VertexRef>& row, bool highest, const char* rule,
                           const char* row_name) {
      const auto v = extreme(row, highest);
      if (v) {
        place(id, *v, rule);
      } else {
        missing(id, any_teeth ? std::string("no ") + row_name + " teeth near the midline" : "no teeth mesh");
      }
    };
    teeth({9, 8}, upper, true, "highest central upper-teeth vertex", "upper");
    teeth({9, 10}, upper, false, "lowest central upper-teeth vertex", "upper");
    teeth({9, 11}, lower, true, "highest central lower-teeth vertex", "lower");
    teeth({9, 9}, lower, false, "lowest central lower-teeth vertex", "lower");

    std::optional<std::uint32_t> tongue;
    for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
      if (mesh(m).role == PartRole::kTongue || named(mesh(m), {"tongue"})) tongue = m;
      if (tongue) break;
    }
    if (!tongue) {
      for (FdpId id : {FdpId{6, 1}, FdpId{6, 2}, FdpId{6, 3}, FdpId{6, 4}}) missing(id, "no tongue mesh");
      return;
    }
    out_.roles.push_back({*tongue, PartRole::kTongue});
    float behind = kInf, above = -kInf;  // the central lower incisors' rearmost z and lowest y
    for (const VertexRef& v : lower) {
      const glm::vec3 p = position(v);
      if (std::abs(p.x - mid_) > 0.1f * mw_) continue;
      behind = std::min(behind, p.z);
      above = above == -kInf ? p.y : std::min(above, p.y);
    }
    const float ceiling = has({9, 10}) ? fdp({9, 10}).y : kInf;
    const SubMesh& sub = mesh(*tongue);
    std::optional<std::uint32_t> tip;
    for (std::uint32_t v = 0; v < sub.positions.size(); ++v) {
      const glm::vec3 p = sub.positions[v];
      if (!midline(p) || p.z >= behind || p.y < above || p.y > ceiling) continue;
      if (!tip || p.z > sub.positions[*tip].z) tip = v;
    }
    if (!tip) {
      for (FdpId id : {FdpId{6, 1}, FdpId{6, 2}, FdpId{6, 3}, FdpId{6, 4}})
        missing(id, "no tongue vertex behind the lower incisors");
      return;
    }
    place({6, 1}, {*tongue, *tip}, "most forward midline tongue vertex behind the lower incisors");
    const float tip_z = sub.positions[*tip].z;
    std::optional<std::uint32_t> body;
    for (std::uint32_t v = 0; v < sub.positions.size(); ++v) {
      const glm::vec3 p = sub.positions[v];
      if (!midline(p) || p.z > tip_z - 0.25f * mw_ || p.z < tip_z - 0.5f * mw_ || p.y > ceiling) continue;
      if (!body || p.y > sub.positions[*body].y) body = v;
    }
    if (!body) {
      for (FdpId id : {FdpId{6, 2}, FdpId{6, 3}, FdpId{6, 4}}) missing(id, "no tongue body behind the tip");
      return;
    }
    place({6, 2}, {*tongue, *body}, "highest midline tongue vertex 0.25-0.5 MW0 behind 6.1");
    const glm::vec3 centre = sub.positions[*body];
    std::optional<std::uint32_t> left, right;
    for (std::uint32_t v = 0; v < sub.positions.size(); ++v) {
      const glm::vec3 p = sub.positions[v];
      if (p.z > tip_z - 0.25f * mw_ || p.z < tip_z - 0.5f * mw_ || p.y > centre.y ||
          p.y < centre.y - 0.15f * mw_)
        continue;
      if (!left || p.x > sub.positions[*left].x) left = v;
      if (!right || p.x < sub.positions[*right].x) right = v;
    }
    place({6, 3}, {*tongue, *left}, "leftmost tongue vertex just below 6.2");
    place({6, 4}, {*tongue, *right}, "rightmost tongue vertex just below 6.2");
  }

  void placeEars() {
    const float bottom = fdp({2, 1}).y;
    const float top = fdp({4, 3}).y + (fdp({4, 3}).y - fdp({3, 1}).y);
    for (const bool left : {true, false}) {
      const float reach = 1.15f * std::abs(lm_[left ? 16 : 0].x - mid_);
      std::vector<VertexRef> ear;
      for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
        if (!skin(m)) continue;
        for (std::uint32_t v = 0; v < mesh(m).positions.size(); ++v) {
          const glm::vec3 p = mesh(m).positions[v];
          if ((left ? p.x - mid_ : mid_ - p.x) >= reach && p.y >= bottom && p.y <= top) ear.push_back({m, v});
        }
      }
      const auto id = [&](int l, int r) { return FdpId{10, static_cast<std::uint8_t>(left ? l : r)}; };
      if (ear.empty()) {
        for (int k = 1; k <= 10; k += 2)
          missing(id(k, k + 1), std::string("no ear on the face's ") + (left ? "left" : "right"));
        continue;
      }
      const auto pick = [&](auto better, auto keep) {
        std::optional<VertexRef> best;
        for (const VertexRef& v : ear) {
          if (keep(position(v)) && (!best || better(position(v), position(*best)))) best = v;
        }
        return best;
      };
      const auto all = [](const glm::vec3&) { return true; };
      const VertexRef high = *pick([](const glm::vec3& a, const glm::vec3& b) { return a.y > b.y; }, all);
      const VertexRef low = *pick([](const glm::vec3& a, const glm::vec3& b) { return a.y < b.y; }, all);
      place(id(1, 2), high, "highest vertex of the ear (beyond 1.15 times the jaw line's reach)");
      place(id(5, 6), low, "lowest vertex of the ear");
      const float y_hi = position(high).y, y_lo = position(low).y, y_mid = 0.5f * (y_hi + y_lo);
      const auto rear = pick([](const glm::vec3& a, const glm::vec3& b) { return a.z < b.z; },
                             [&](const glm::vec3& p) { return std::abs(p.y - y_mid) <= 0.1f * mw_; });
      const auto inner = [&](const glm::vec3& a, const glm::vec3& b) {
        return std::abs(a.x - mid_) < std::abs(b.x - mid_);
      };
      const float third = (y_hi - y_lo) / 3;
      const auto upper = pick(inner, [&](const glm::vec3& p) { return p.y >= y_hi - third; });
      const auto lower = pick(inner, [&](const glm::vec3& p) { return p.y <= y_lo + third; });
      if (rear) place(id(3, 4), *rear, "rearmost ear vertex at its mid-height");
      if (upper) place(id(9, 10), *upper, "innermost ear vertex of its upper third");
      if (lower) place(id(7, 8), *lower, "innermost ear vertex of its lower third");
    }
  }

  void placeHead() {
    const float brow = std::max(fdp({4, 3}).y, fdp({4, 4}).y);
    const SubMesh& face = mesh(face_);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const glm::uvec3& t : face.triangles) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3];
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    }
    std::vector<bool> boundary(face.positions.size(), false);
    for (const auto& [edge, count] : edges) {
      if (count == 1) boundary[edge.first] = boundary[edge.second] = true;
    }
    std::optional<std::uint32_t> hairline;
    for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
      const glm::vec3 p = face.positions[v];
      if (!boundary[v] || !midline(p) || p.y <= brow) continue;
      if (!hairline || p.y > face.positions[*hairline].y) hairline = v;
    }
    if (!hairline) {
      for (FdpId id : {FdpId{11, 1}, FdpId{11, 2}, FdpId{11, 3}})
        missing(id, "the face mesh has no edge above the brows (no hairline)");
    } else {
      place({11, 1}, {face_, *hairline}, "highest midline boundary vertex of the face mesh");
      for (const bool left : {true, false}) {
        const float x = fdp(left ? FdpId{4, 5} : FdpId{4, 6}).x;
        std::optional<std::uint32_t> end;
        float best = kInf;
        for (std::uint32_t v = 0; v < face.positions.size(); ++v) {
          const glm::vec3 p = face.positions[v];
          if (!boundary[v] || p.y <= brow) continue;
          const float score = std::abs(p.x - x) - 1e-3f * p.y;
          if (score < best) best = score, end = v;
        }
        place(left ? FdpId{11, 3} : FdpId{11, 2}, {face_, *end},
              "face-mesh boundary above the outer brow corner");
      }
    }
    const float eye_y = has({3, 5}) ? fdp({3, 5}).y : fdp({3, 1}).y;
    std::optional<VertexRef> crown, back;
    float front_z = -kInf, back_z = kInf;
    const float chin_y = fdp({2, 1}).y;
    for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
      if (!skin(m)) continue;
      for (std::uint32_t v = 0; v < mesh(m).positions.size(); ++v) {
        const glm::vec3 p = mesh(m).positions[v];
        if (!midline(p)) continue;
        if (!crown || p.y > position(*crown).y) crown = VertexRef{m, v};
        if (std::abs(p.y - eye_y) <= 0.1f * mw_ && (!back || p.z < position(*back).z)) back = VertexRef{m, v};
        if (std::abs(p.y - chin_y) <= 0.1f * mw_)
          front_z = std::max(front_z, p.z), back_z = std::min(back_z, p.z);
      }
    }
    if (crown) place({11, 4}, *crown, "highest midline skin vertex");
    if (back) place({11, 6}, *back, "rearmost midline skin vertex at the pupils' height");
    std::optional<VertexRef> hair;
    for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
      if (!named(mesh(m), {"hair"})) continue;
      for (std::uint32_t v = 0; v < mesh(m).positions.size(); ++v) {
        if (midline(mesh(m).positions[v]) && (!hair || mesh(m).positions[v].y > position(*hair).y))
          hair = VertexRef{m, v};
      }
    }
    if (hair) {
      place({11, 5}, *hair, "highest midline hair vertex");
    } else {
      missing({11, 5}, "no hair mesh");
    }
    if (front_z > back_z) {
      const glm::vec3 centre(mid_, chin_y, 0.5f * (front_z + back_z));
      std::optional<VertexRef> neck;
      float best = kInf;
      for (std::uint32_t m = 0; m < model_.meshes.size(); ++m) {
        if (!skin(m)) continue;
        const std::uint32_t v = nearest(m, centre);
        const float d = glm::distance(mesh(m).positions[v], centre);
        if (d < best) best = d, neck = VertexRef{m, v};
      }
      place({7, 1}, *neck, "skin vertex nearest the neck's centre at the height of 2.1");
    } else {
      missing({7, 1}, "no skin on the midline at the height of 2.1");
    }
  }

  const FaceModel& model_;
  std::array<VertexRef, kLandmarkCount> landmark_{};
  std::array<glm::vec3, kLandmarkCount> lm_{};
  std::uint32_t face_ = 0;
  float mid_ = 0, mw_ = 0, tolerance_ = 0, edge_ = 0;
  std::vector<std::uint32_t> side_other_;
  FdpPlacement out_;
};

}  // namespace

Landmarks readLandmarks(const std::filesystem::path& file) {
  constexpr const char* kReader = "face::offline::readLandmarks";
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(
        errorText(kReader, "cannot read landmarks " + file.string(), "a readable JSON file", "no such file"));
  }
  const std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  const std::string source = file.string();
  const nlohmann::json doc = JsonInput{source, kReader}.parse(text);
  const nlohmann::json* list = &doc;
  if (doc.is_object()) {
    if (!doc.contains("idx_to_landmark_verts")) {
      throw InputError(file.string() + ": " +
                       errorText(kReader, "landmarks",
                                 "a list of 68 vertex indices, or an object with idx_to_landmark_verts",
                                 "an object without it"));
    }
    list = &doc["idx_to_landmark_verts"];
  }
  if (!list->is_array() || list->size() != kLandmarkCount) {
    throw InputError(file.string() + ": " +
                     errorText(kReader, "landmarks", "a list of 68 vertex indices",
                               list->is_array() ? "a list of " + std::to_string(list->size())
                                                : std::string(list->type_name())));
  }
  Landmarks out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const nlohmann::json& value = (*list)[i];
    if (!value.is_number_unsigned() ||
        value.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(file.string() + ": " +
                       errorText(kReader, "landmark " + std::to_string(i),
                                 "a vertex index (a whole number >= 0)", value.dump()));
    }
    out[i] = static_cast<std::uint32_t>(value.get<std::uint64_t>());
  }
  return out;
}

FdpPlacement placeFdps(const FaceModel& model, const Landmarks& landmarks) {
  return Placer(model, landmarks).run();
}

void writeFdpSidecar(const FaceModel& model, const FdpPlacement& placement,
                     const std::filesystem::path& file) {
  nlohmann::ordered_json points = nlohmann::ordered_json::object();
  for (const FeaturePoint& p : placement.placed) {
    points[p.id.text()] = {{"mesh", model.meshes[p.mesh].name}, {"vertex", p.vertex}};
  }
  nlohmann::ordered_json roles = nlohmann::ordered_json::object();
  for (const auto& [m, role] : placement.roles) roles[model.meshes[m].name] = std::string(roleName(role));
  nlohmann::ordered_json pivots = nlohmann::ordered_json::object();
  for (const SubMesh& mesh : model.meshes) {
    if (mesh.pivot) pivots[mesh.name] = {mesh.pivot->x, mesh.pivot->y, mesh.pivot->z};
  }
  nlohmann::ordered_json doc;
  doc["feature_points"] = points;
  doc["roles"] = roles;
  if (!pivots.empty()) doc["pivots"] = pivots;
  std::ofstream out(file, std::ios::binary);
  out << doc.dump(2) << "\n";
  out.close();
  if (!out) {
    throw RuntimeError(errorText("face::offline::writeFdpSidecar", "cannot write " + file.string(),
                                 "a writable path", "an error"));
  }
}

}  // namespace mien::face::offline
