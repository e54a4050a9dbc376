# mien::face: the run-time half of the face (FAP and FDP tables, FAP files, the rig, the deformer,
# the ARKit <-> FAP map).
# It needs GLM (and threads: FaceDeformer::setThreads) and nothing else of mien's but the shared
# error wording (mien::errors).
find_package(glm CONFIG REQUIRED)
find_package(Threads REQUIRED)
mien_module(face SOURCES feature_points.cpp fap_table.cpp fap_file.cpp face_model.cpp
            influence_table.cpp deform_kernels.cpp chunk_runner.cpp
            spring_network.cpp deform_plan.cpp fold_guard.cpp deformer.cpp high_level.cpp arkit.cpp morph_face.cpp
            LIBS mien::errors glm::glm Threads::Threads)

# mien::face_offline: the offline half (loaders, geodesics, the influence builder and its overrides).
# The WebAssembly build (web/) takes the run-time half only.
if(NOT EMSCRIPTEN)
  add_subdirectory(offline)
endif()
