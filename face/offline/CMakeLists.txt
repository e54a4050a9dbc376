# mien::face_offline: the offline half of the face. Loaders (glTF, OBJ, Xface .fdp + VRML, the default
# head) turn files into a FaceModel; the influence builder turns a FaceModel into tables.
# It links the run-time mien::face, never the reverse.
find_package(TinyGLTF CONFIG REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)

# Loaders and the default head (face-assets).
set(mien_face_offline_sources
  candide_loader.cpp
  procedural_head.cpp
  face_loader.cpp
  mesh_check.cpp
  obj_loader.cpp
  gltf_loader.cpp
  morph_loader.cpp
  vrml.cpp
  xface_loader.cpp)
# Geodesics, the influence builder and its overrides (face-influence).
list(APPEND mien_face_offline_sources geodesic.cpp influence_builder.cpp influence_overrides.cpp procedural_face.cpp
     skin_attachment.cpp)
# Feature points from 68 landmarks and geometry; FAPs fitted to a posed face; the default head made
# from the ICT FaceKit, with baked ambient occlusion; the ARKit map from the ICT scans; captured
# performances (Live Link Face CSV, marker trajectories: Eigen for the rigid fits).
list(APPEND mien_face_offline_sources ambient_occlusion.cpp fap_fit.cpp fdp_placement.cpp ict_head.cpp arkit_fit.cpp
     live_link.cpp marker_capture.cpp spring_fit.cpp)
mien_module(face_offline SOURCES ${mien_face_offline_sources}
            LIBS mien::face mien::config Eigen3::Eigen TinyGLTF::TinyGLTF tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
