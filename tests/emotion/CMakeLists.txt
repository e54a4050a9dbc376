mien_test(emotion_test emotion SOURCES appraisal_test.cpp engine_test.cpp model_test.cpp ../support/allocation_counter.cpp LIBS mien::emotion)
mien_test(emotion_cli_test emotion SOURCES cli_test.cpp)
if(TARGET emotion_cli_test)
  add_dependencies(emotion_cli_test mien)
endif()
mien_benchmark(emotion_bench emotion SOURCES emotion_bench.cpp LIBS mien::emotion)
# The shipped expression profiles posed on real faces (the default head, Song) by face/.
mien_test(emotion_pose_test emotion SOURCES expression_pose_test.cpp LIBS mien::emotion mien::face_offline)
