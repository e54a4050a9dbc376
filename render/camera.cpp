#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace mien::render {

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(fov_y, aspect > 0.0f ? aspect : 1.0f, near, far);
}

Camera Camera::orbited(float yaw, float pitch) const {
  Camera result = *this;
  const glm::vec3 offset = eye - target;
  const float distance = glm::length(offset);
  if (distance <= 0.0f) return result;
  // Spherical coordinates about +y keep the orbit free of roll.
  float azimuth = std::atan2(offset.x, offset.z) + yaw;
  float elevation = std::asin(std::clamp(offset.y / distance, -1.0f, 1.0f)) + pitch;
  elevation = std::clamp(elevation, -1.45f, 1.45f);
  result.eye = target + distance * glm::vec3(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                                             std::cos(elevation) * std::cos(azimuth));
  result.up = {0.0f, 1.0f, 0.0f};
  return result;
}

Camera Camera::zoomed(float factor) const {
  Camera result = *this;
  result.eye = target + (eye - target) * std::max(factor, 1e-3f);
  return result;
}

Camera frameFace(const face::FaceModel& model, float aspect) {
  glm::vec3 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
  const face::SubMesh* skin = model.part(face::PartRole::kSkin);
  const auto grow = [&](const face::SubMesh& mesh) {
    for (const glm::vec3& p : mesh.positions) {
      low = glm::min(low, p);
      high = glm::max(high, p);
    }
  };
  if (skin) {
    grow(*skin);
  } else {
    for (const face::SubMesh& mesh : model.meshes) grow(mesh);
  }
  if (low.x > high.x) {  // an empty model: look at the origin
    low = glm::vec3(-1.0f);
    high = glm::vec3(1.0f);
  }

  const auto fdp = [&](int group, int index) {
    return model.fdpPosition({static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)});
  };
  const auto left_pupil = fdp(3, 5), right_pupil = fdp(3, 6), chin = fdp(2, 1);
  const auto skull_top = fdp(11, 4), hairline = fdp(11, 1);

  float centre_x = 0.5f * (low.x + high.x);
  float bottom = low.y, top = high.y;
  if (left_pupil && right_pupil) centre_x = 0.5f * (left_pupil->x + right_pupil->x);
  if (chin) bottom = chin->y;
  if (skull_top) {
    top = skull_top->y;
  } else if (hairline && chin) {
    top = hairline->y + (hairline->y - chin->y) / 3.0f;
  }
  if (top <= bottom) {
    bottom = low.y;
    top = high.y;
  }
  return frameRegion(low, high, centre_x, bottom, top, aspect);
}

Camera frameRegion(glm::vec3 low, glm::vec3 high, float centre_x, float bottom, float top, float aspect) {
  // Bottom margin shows a little neck; half-extents include the head's width for wide images.
  const float height = top - bottom;
  const float half_height = 0.5f * height * 1.18f;
  const float half_width = 0.5f * (high.x - low.x) * 1.1f;
  const float centre_y = 0.5f * (top + bottom) - 0.02f * height;

  Camera camera;
  const float tan_half = std::tan(0.5f * camera.fov_y);
  const float fit = std::max(half_height, half_width / std::max(aspect, 1e-3f));
  const float distance = fit / tan_half + (high.z - 0.5f * (low.z + high.z));
  const float centre_z = 0.5f * (low.z + high.z);
  camera.target = {centre_x, centre_y, centre_z};
  camera.eye = camera.target + glm::vec3(0.0f, 0.0f, distance);
  const float depth = std::max(high.z - low.z, height);
  camera.near = std::max(distance - 2.0f * depth, 0.02f * distance);
  camera.far = distance + 2.0f * depth;
  return camera;
}

}  // namespace mien::render
