mien_test(face_fap_test face SOURCES fap_table_test.cpp fap_file_test.cpp face_model_test.cpp LIBS mien::face)
mien_benchmark(fap_file_bench face SOURCES fap_file_bench.cpp LIBS mien::face)
# face-influence: geodesics, the influence builder, tables, overrides, the deformer.
mien_test(face_influence_test face SOURCES geodesic_test.cpp influence_test.cpp influence_table_test.cpp
          influence_overrides_test.cpp LIBS mien::face_offline)
mien_test(face_deformer_test face SOURCES deformer_test.cpp high_level_test.cpp ../support/allocation_counter.cpp
          LIBS mien::face_offline)
mien_test(face_real_rig_test face SOURCES real_faces_test.cpp LIBS mien::face_offline)
mien_benchmark(face_influence_bench face SOURCES influence_bench.cpp LIBS mien::face_offline)
mien_test(face_cli_test face SOURCES cli_face_test.cpp LIBS mien::face_offline)
if(TARGET face_cli_test)
  add_dependencies(face_cli_test mien)
endif()
# face-assets: loaders and the default head (mien::face_offline).
mien_test(face_build_test face SOURCES face_loader_test.cpp procedural_head_test.cpp default_head_test.cpp face_cli_test.cpp
          LIBS mien::face_offline)
if(TARGET face_build_test)
  add_dependencies(face_build_test mien)
endif()
mien_benchmark(face_loader_bench face OWN_MAIN SOURCES face_loader_bench.cpp LIBS mien::face_offline)
# Parts that ride on the skin (eyelashes ...).
mien_test(face_attachment_test face SOURCES skin_attachment_test.cpp LIBS mien::face_offline)
# Feature points from 68 landmarks (the ICT FaceKit head on shared data).
mien_test(face_fdp_test face SOURCES fdp_placement_test.cpp LIBS mien::face_offline)
# Realism against the ICT FaceKit's scanned expressions (shared data).
find_package(meshoptimizer CONFIG REQUIRED)  # the realism study's re-meshed head
mien_benchmark(face_realism_bench face SOURCES face_realism_bench.cpp LIBS mien::face_offline meshoptimizer::meshoptimizer)
mien_test(face_realism_test face SOURCES face_realism_test.cpp LIBS mien::face_offline)
find_package(Eigen3 CONFIG REQUIRED)  # the diagnosis's radial-basis fits
mien_benchmark(face_realism_diagnosis_bench face SOURCES face_realism_diagnosis_bench.cpp LIBS mien::face_offline Eigen3::Eigen)
# The spring correction between FDPs (face/spring_network.h, face/offline/spring_fit.h) and its CLI.
mien_test(face_springs_test face SOURCES springs_test.cpp ../support/allocation_counter.cpp LIBS mien::face_offline)
if(TARGET face_springs_test)
  add_dependencies(face_springs_test mien)
endif()
# ARKit's 52 weights and Oculus's visemes <-> FAPs, the map measured on the ICT scans.
mien_benchmark(face_arkit_bench face SOURCES arkit_bench.cpp LIBS mien::face_offline)
mien_test(face_arkit_test face SOURCES arkit_test.cpp live_link_test.cpp ../support/allocation_counter.cpp LIBS mien::face_offline mien::speech)
# Optical capture to FAPs: file readers, and the import on synthetic truth from the ICT scans.
mien_test(face_capture_test face SOURCES marker_capture_test.cpp LIBS mien::face_offline)
mien_test(face_capture_cli_test face SOURCES cli_capture_test.cpp LIBS mien::face_offline)
if(TARGET face_capture_cli_test)
  add_dependencies(face_capture_cli_test mien)
endif()
# Morph-target faces: the poser, glTF morph targets in (a tiny head built in the test) and out.
mien_test(face_morph_test face SOURCES morph_face_test.cpp ../support/allocation_counter.cpp LIBS mien::face_offline)
mien_benchmark(face_morph_bench face SOURCES morph_bench.cpp LIBS mien::face_offline)
