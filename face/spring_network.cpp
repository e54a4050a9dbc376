#include "face/spring_network.h"

#include <string>

#include "config/error.h"

namespace mien::face {

glm::mat3 faceFrame(const FaceModel& model) {
  const auto left = model.fdpPosition({3, 5}), right = model.fdpPosition({3, 6}),
             chin = model.fdpPosition({2, 1});
  const auto fail = [&](std::string_view got) {
    throw InputError(errorText("face::faceFrame", "feature points of " + quote(model.name),
                               "2.1, 3.5 and 3.6 spanning a frame (springs are stated in it)", got));
  };
  if (!left || !right || !chin) fail("a model without them");
  const glm::vec3 across = *left - *right;
  const glm::vec3 up = (*left + *right) * 0.5f - *chin;
  if (!(glm::length(across) > 0)) fail("3.5 on 3.6");
  const glm::vec3 x = glm::normalize(across);
  const glm::vec3 y_raw = up - glm::dot(up, x) * x;
  if (!(glm::length(y_raw) > 1e-6f * glm::length(across))) fail("2.1 on the line of the pupils");
  const glm::vec3 y = glm::normalize(y_raw);
  return glm::mat3(x, y, glm::cross(x, y));
}

}  // namespace mien::face
