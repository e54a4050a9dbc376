// A procedural stand-in head for render tests: an ellipsoid skin with eye and mouth openings, two
// eyeballs, upper and lower teeth, a tongue and the feature points the camera and renderer use, plus
// a toy pose (jaw, smile, blink) that moves vertices the way the real deformer's FAPs would.
// It exists so the renderer can be tested on its own; golden images of the default head (face/offline)
// are checked too once that head is available.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "face/face_model.h"

namespace mien::test {

struct TestPose {
  float jaw = 0;    // 0..1, 1 = wide open (about 20 degrees)
  float smile = 0;  // 0..1
  float blink = 0;  // 0..1, 1 = both eyes closed
};

namespace detail {
constexpr float kMouthElevation = -0.36f;                     // radians
constexpr float kEyeAzimuth = 0.36f, kEyeElevation = 0.12f;   // radians
constexpr float kEyeHoleAz = 0.16f, kEyeHoleEl = 0.075f;      // angular half-sizes, radians
constexpr glm::vec3 kRadii{0.78f, 1.0f, 0.86f};
constexpr int kRings = 90, kSegments = 120;

inline glm::vec3 surface(float azimuth, float elevation) {
  glm::vec3 p = kRadii * glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                   std::cos(azimuth) * std::cos(elevation));
  // Nose: a ridge bump at the front between the eyes and the mouth.
  const float nose = std::exp(-(azimuth * azimuth) / 0.012f - std::pow(elevation + 0.12f, 2.0f) / 0.02f);
  p.z += 0.16f * nose;
  // Lips: a slight bulge around the mouth.
  const float lips = std::exp(-(azimuth * azimuth) / 0.08f - std::pow(elevation - kMouthElevation, 2.0f) / 0.004f);
  p.z += 0.04f * lips;
  return p;
}

inline bool inEyeHole(float azimuth, float elevation) {
  const float a = (std::abs(azimuth) - kEyeAzimuth) / kEyeHoleAz, e = (elevation - kEyeElevation) / kEyeHoleEl;
  return a * a + e * e < 1.0f;
}
inline bool inMouth(float azimuth, float elevation) {
  const float a = azimuth / 0.30f, e = (elevation - kMouthElevation) / 0.012f;
  return a * a + e * e < 1.0f;
}

inline void sphere(face::SubMesh& mesh, glm::vec3 centre, glm::vec3 radii, int rings, int segments) {
  const float pi = 3.14159265f;
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int r = 0; r <= rings; ++r) {
    const float elevation = -0.5f * pi + pi * static_cast<float>(r) / rings;
    for (int s = 0; s <= segments; ++s) {
      const float azimuth = 2.0f * pi * static_cast<float>(s) / segments;
      mesh.positions.push_back(centre + radii * glm::vec3(std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                                                         std::cos(azimuth) * std::cos(elevation)));
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const auto at = [&](int rr, int ss) { return base + static_cast<std::uint32_t>(rr * (segments + 1) + ss); };
      mesh.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      mesh.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
}

// A curved slab of teeth: an arc in x-z at height y0..y1.
inline void teethArc(face::SubMesh& mesh, float radius_x, float radius_z, float z_offset, float y0, float y1) {
  constexpr int kSteps = 40;
  const float thickness = 0.035f;
  for (int i = 0; i <= kSteps; ++i) {
    const float azimuth = -1.0f + 2.0f * static_cast<float>(i) / kSteps;
    for (int layer = 0; layer < 4; ++layer) {
      const float shrink = (layer == 1 || layer == 2) ? thickness : 0.0f;
      const float y = (layer == 0 || layer == 1) ? y1 : y0;
      mesh.positions.push_back({(radius_x - shrink) * std::sin(azimuth), y,
                                z_offset + (radius_z - shrink) * std::cos(azimuth)});
    }
  }
  for (int i = 0; i < kSteps; ++i)
    for (int layer = 0; layer < 4; ++layer) {
      const auto a = static_cast<std::uint32_t>(i * 4 + layer), b = static_cast<std::uint32_t>(i * 4 + (layer + 1) % 4);
      // outer front (layer 3 -> 0), top (0 -> 1), inner (1 -> 2), bottom (2 -> 3)
      mesh.triangles.push_back({a, b + 4, a + 4});
      mesh.triangles.push_back({a, b, b + 4});
    }
}
}  // namespace detail

// The neutral stand-in head; about 2 units tall, +z out of the face.
inline face::FaceModel makeTestHead() {
  using namespace detail;
  face::FaceModel model;
  model.name = "test-head";
  face::SubMesh skin{.name = "skin", .role = face::PartRole::kSkin, .base_color = {0.72f, 0.50f, 0.40f}};
  const float pi = 3.14159265f;
  std::vector<glm::vec2> angles;
  for (int r = 0; r <= kRings; ++r) {
    const float elevation = -0.5f * pi + pi * static_cast<float>(r) / kRings;
    for (int s = 0; s <= kSegments; ++s) {
      const float azimuth = -pi + 2.0f * pi * static_cast<float>(s) / kSegments;
      skin.positions.push_back(surface(azimuth, elevation));
      angles.push_back({azimuth, elevation});
    }
  }
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const auto at = [&](int rr, int ss) { return static_cast<std::uint32_t>(rr * (kSegments + 1) + ss); };
      const glm::vec2 centre = 0.25f * (angles[at(r, s)] + angles[at(r, s + 1)] + angles[at(r + 1, s)] +
                                        angles[at(r + 1, s + 1)]);
      if (inEyeHole(centre.x, centre.y) || inMouth(centre.x, centre.y)) continue;
      skin.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      skin.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  model.meshes.push_back(std::move(skin));

  const float eye_radius = 0.14f;
  for (int side = 0; side < 2; ++side) {
    const float azimuth = side == 0 ? kEyeAzimuth : -kEyeAzimuth;
    const glm::vec3 front = surface(azimuth, kEyeElevation);
    const glm::vec3 centre = front - glm::vec3(0.0f, 0.0f, eye_radius + 0.012f);  // just behind the lids
    face::SubMesh eye{.name = side == 0 ? "left_eye" : "right_eye",
                      .role = side == 0 ? face::PartRole::kLeftEye : face::PartRole::kRightEye,
                      .base_color = {0.85f, 0.83f, 0.80f}};
    sphere(eye, centre, glm::vec3(eye_radius), 24, 32);
    model.meshes.push_back(std::move(eye));
  }
  const glm::vec3 mouth = surface(0.0f, kMouthElevation);
  face::SubMesh upper{.name = "upper_teeth", .role = face::PartRole::kUpperTeeth, .base_color = {0.86f, 0.84f, 0.76f}};
  teethArc(upper, 0.30f, 0.25f, mouth.z - 0.33f, mouth.y + 0.0f, mouth.y + 0.09f);
  model.meshes.push_back(std::move(upper));
  face::SubMesh lower{.name = "lower_teeth", .role = face::PartRole::kLowerTeeth, .base_color = {0.86f, 0.84f, 0.76f}};
  teethArc(lower, 0.28f, 0.23f, mouth.z - 0.33f, mouth.y - 0.09f, mouth.y - 0.005f);
  model.meshes.push_back(std::move(lower));
  face::SubMesh tongue{.name = "tongue", .role = face::PartRole::kTongue, .base_color = {0.62f, 0.22f, 0.24f}};
  sphere(tongue, {0.0f, mouth.y - 0.07f, mouth.z - 0.30f}, {0.2f, 0.05f, 0.24f}, 12, 24);
  model.meshes.push_back(std::move(tongue));
  for (face::SubMesh& mesh : model.meshes) mesh.normals = face::computeNormals(mesh.positions, mesh.triangles);

  // Feature points on the nearest vertex of the target position.
  const auto place = [&](int group, int index, std::uint32_t mesh, glm::vec3 target) {
    const auto& positions = model.meshes[mesh].positions;
    std::uint32_t best = 0;
    for (std::uint32_t i = 1; i < positions.size(); ++i)
      if (glm::distance(positions[i], target) < glm::distance(positions[best], target)) best = i;
    model.feature_points.push_back(
        {face::FdpId{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)}, mesh, best});
  };
  const float mouth_corner = 0.30f;
  place(2, 1, 0, surface(0.0f, -0.78f));
  place(2, 2, 0, surface(0.0f, kMouthElevation + 0.012f));
  place(2, 3, 0, surface(0.0f, kMouthElevation - 0.012f));
  place(3, 1, 0, surface(kEyeAzimuth, kEyeElevation + kEyeHoleEl));
  place(3, 2, 0, surface(-kEyeAzimuth, kEyeElevation + kEyeHoleEl));
  place(3, 3, 0, surface(kEyeAzimuth, kEyeElevation - kEyeHoleEl));
  place(3, 4, 0, surface(-kEyeAzimuth, kEyeElevation - kEyeHoleEl));
  place(3, 5, 1, surface(kEyeAzimuth, kEyeElevation) + glm::vec3(0, 0, 0.03f));
  place(3, 6, 2, surface(-kEyeAzimuth, kEyeElevation) + glm::vec3(0, 0, 0.03f));
  place(8, 1, 0, surface(0.0f, kMouthElevation + 0.05f));
  place(8, 2, 0, surface(0.0f, kMouthElevation - 0.05f));
  place(8, 3, 0, surface(mouth_corner, kMouthElevation));
  place(8, 4, 0, surface(-mouth_corner, kMouthElevation));
  place(9, 15, 0, surface(0.0f, -0.22f));
  place(11, 1, 0, surface(0.0f, 0.55f));
  place(11, 4, 0, surface(0.0f, 1.5707f));
  model.validateFeaturePoints("test-head");
  return model;
}

// Poses the stand-in head: writes each sub-mesh's positions and normals (sized like the model's).
inline void poseTestHead(const face::FaceModel& model, const TestPose& pose, std::vector<std::vector<glm::vec3>>& positions,
                         std::vector<std::vector<glm::vec3>>& normals) {
  using namespace detail;
  positions.resize(model.meshes.size());
  normals.resize(model.meshes.size());
  const glm::vec3 mouth = surface(0.0f, kMouthElevation);
  const glm::vec3 pivot(0.0f, mouth.y + 0.05f, -0.1f);
  const float angle = 0.35f * pose.jaw;
  const glm::mat4 jaw = glm::translate(glm::mat4(1.0f), pivot) * glm::rotate(glm::mat4(1.0f), angle, {1, 0, 0}) *
                        glm::translate(glm::mat4(1.0f), -pivot);
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const face::SubMesh& mesh = model.meshes[m];
    positions[m] = mesh.positions;
    for (glm::vec3& p : positions[m]) {
      if (mesh.role == face::PartRole::kLowerTeeth || mesh.role == face::PartRole::kTongue) {
        p = glm::vec3(jaw * glm::vec4(p, 1.0f));
        continue;
      }
      if (mesh.role != face::PartRole::kSkin) continue;
      const float azimuth = std::atan2(p.x / kRadii.x, p.z / kRadii.z);
      const float elevation = std::asin(std::clamp(p.y / kRadii.y, -1.0f, 1.0f));
      // Jaw: the face below the mouth turns with it, fading out towards the ears and the nose.
      const float below = std::clamp((kMouthElevation - elevation) / 0.02f, 0.0f, 1.0f);
      const float front = std::clamp((1.3f - std::abs(azimuth)) / 0.6f, 0.0f, 1.0f);
      const float chin = std::clamp((elevation + 1.3f) / 0.4f, 0.0f, 1.0f);
      const float above = std::exp(-std::pow(elevation - kMouthElevation, 2.0f) / 0.01f) * (1.0f - below) * front;
      const glm::vec3 opened = glm::vec3(jaw * glm::vec4(p, 1.0f));
      p = glm::mix(p, opened, below * front * chin);
      p.y += 0.03f * pose.jaw * above;  // the upper lip lifts a little
      // Smile: mouth corners up and out, cheeks raised.
      for (const float side : {1.0f, -1.0f}) {
        const float corner = std::exp(-std::pow(azimuth - side * 0.30f, 2.0f) / 0.02f -
                                      std::pow(elevation - kMouthElevation, 2.0f) / 0.01f);
        p += pose.smile * corner * glm::vec3(side * 0.05f, 0.07f, -0.02f);
        const float cheek = std::exp(-std::pow(azimuth - side * 0.4f, 2.0f) / 0.03f -
                                     std::pow(elevation + 0.12f, 2.0f) / 0.02f);
        p += pose.smile * cheek * glm::vec3(0.0f, 0.03f, 0.02f);
        // Blink: the upper lid comes down over the eye opening.
        const float lid_a = (azimuth - side * kEyeAzimuth) / (kEyeHoleAz * 1.25f);
        const float lid_e = (elevation - kEyeElevation) / kEyeHoleEl;
        if (std::abs(lid_a) < 1.0f && lid_e > 0.0f && lid_e < 2.5f) {
          const float weight = (1.0f - lid_a * lid_a) * std::clamp(2.5f - lid_e, 0.0f, 1.0f);
          p.y -= pose.blink * weight * 2.0f * kEyeHoleEl * kRadii.y;
          p.z += pose.blink * weight * 0.05f;  // the lid rides over the eyeball
        }
      }
    }
    normals[m] = face::computeNormals(positions[m], mesh.triangles);
  }
}

}  // namespace mien::test
