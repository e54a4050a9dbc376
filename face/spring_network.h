// The mass-spring correction between feature points (Garchery, Egges and Magnenat-Thalmann 2005 §3.3):
// the run-time data the deformer applies before deformation (face/deformer.h, "Springs").
//
// MPEG-4 FAPs move each FDP along one axis (ISO/IEC 14496-2 Annex C), so what a real face moves along
// the others is lost: the brows with the head border in z, the mouth corners with the cheeks and chin.
// A network of linear springs between FDPs whose driven ends are displaced by the FAPs settles in a
// steady state that is a linear function of those displacements: d = u + G u, u the FAP-driven FDP
// displacements (each FDP along its FAP axes), d the corrected 3-D ones. The network is stored as that
// steady state: one spring per (driven FDP `from`, its axis, moved FDP `to`) with a gain vector: `to`
// moves by gain * (the displacement of `from` along `axis`). A spring from an FDP to itself gives it
// the axes its FAPs lack (a brow's y drags it in z). Which FDPs connect, the directions and the gains
// are fitted from example poses by face/offline/spring_fit.h (`mien face fit-springs`).
//
// Units: a gain is a ratio of displacements, so it is dimensionless and carries to a face of any
// size; both displacements are in FAPU of the face in the fit, which makes the ratio the same. The
// gains' directions are in the face's frame (faceFrame), so they carry to a face modelled at another
// orientation; the deformer turns them into the model's axes (the FAPs' axes) once, when it plans.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "face/face_model.h"
#include "face/feature_points.h"

namespace mien::face {

struct FdpSpring {
  FdpId from;             // the FDP whose FAP-driven displacement pulls
  std::uint8_t axis = 0;  // the axis of that displacement, 0 = x, 1 = y, 2 = z (the model's FAP axes)
  FdpId to;               // the FDP it moves (may be `from`)
  glm::vec3 gain{0.0f};   // face frame; displacement of `to` per unit displacement of `from`
  bool operator==(const FdpSpring&) const = default;
};

// Immutable once built; applied by DeformPlan (face/deform_plan.h) when a face asks for it.
struct SpringNetwork {
  std::vector<FdpSpring> springs;
  bool operator==(const SpringNetwork&) const = default;
};

// The face's frame from its FDPs, as the columns of a rotation: x from the right pupil 3.6 to the
// left 3.5 (the face's own left, MPEG-4's +x), y from the chin 2.1 towards the pupils' midpoint made
// orthogonal to x, z = x cross y (out of the face). On a model built in MPEG-4's axes it is the
// identity up to the face's tilt. Throws InputError naming the model when it lacks 2.1, 3.5 or 3.6 or
// they do not span a frame.
glm::mat3 faceFrame(const FaceModel& model);

}  // namespace mien::face
