mien_test(speech_test speech SOURCES tts_test.cpp config_test.cpp pca_test.cpp lipsync_test.cpp quality_test.cpp
          timings_test.cpp cli_speech_test.cpp ../support/allocation_counter.cpp LIBS mien::speech mien::emotion)
# espeak-ng's one-time initialisation (missing data, LC_CTYPE) needs a fresh process of its own.
mien_test(speech_espeak_init_test speech SOURCES espeak_init_test.cpp LIBS mien::speech)
mien_benchmark(speech_bench speech SOURCES speech_bench.cpp LIBS mien::speech mien::emotion)
# On the default head through the real deformer (face_offline: loader and influence builder).
mien_test(speech_head_test speech SOURCES default_head_test.cpp LIBS mien::speech mien::face_offline mien::emotion)
# Forced alignment and recognition from audio, on espeak-ng audio and the Crystal TTVS demo.
mien_test(speech_align_test speech SOURCES align_test.cpp sphinx_test.cpp LIBS mien::speech)
mien_test(speech_recognition_test speech SOURCES recognition_test.cpp streaming_lipsync_test.cpp LIBS mien::speech mien::emotion)
mien_benchmark(speech_voice_bench speech SOURCES voice_bench.cpp LIBS mien::speech)
# Audio files of every format, written by libsndfile itself.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
mien_test(speech_audio_file_test speech SOURCES audio_file_test.cpp LIBS mien::speech PkgConfig::SNDFILE)
