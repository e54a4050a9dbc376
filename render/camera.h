// A perspective camera, and the framing of a face from its MPEG-4 feature points.
//
// Model coordinates follow MPEG-4 (face/face_model.h): +y up, +z out of the face, so the default
// camera sits on +z looking down -z at the face.
#pragma once

#include <glm/glm.hpp>

#include "face/face_model.h"

namespace mien::render {

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 1.0f};  // model units
  glm::vec3 target{0.0f};           // model units
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y = 0.44f;  // vertical field of view, radians (about 25 degrees: a portrait lens)
  float near = 0.01f;   // model units
  float far = 100.0f;   // model units

  glm::mat4 view() const;
  // `aspect` = width / height of the viewport.
  glm::mat4 projection(float aspect) const;
  // The camera turned about `target`: `yaw` about +y, then `pitch` about the camera's right axis
  // (radians, positive pitch looks from above). The distance to the target is kept.
  Camera orbited(float yaw, float pitch) const;
  // The camera moved along its line of sight; `factor` < 1 comes closer.
  Camera zoomed(float factor) const;
};

// Frames the head for a portrait from the feature points: horizontally centred between the pupils
// (3.5, 3.6), vertically from below the chin (2.1) to the top of the skull (11.4; else the hairline
// 11.1 raised by a third of the face height; else the skin's bounding box), seen from the front
// with a small margin. Falls back to the bounding box of all meshes when the FDPs are missing, so
// any model can be looked at. `aspect` = width / height of the image.
Camera frameFace(const face::FaceModel& model, float aspect = 1.0f);

// A portrait of the box [low, high] (model units): its height from `bottom` to `top` with the same
// margins as frameFace, horizontally centred on `centre_x`. frameFace's last step; also the framing
// of a face without feature points from the region its morph targets move.
Camera frameRegion(glm::vec3 low, glm::vec3 high, float centre_x, float bottom, float top, float aspect = 1.0f);

}  // namespace mien::render
