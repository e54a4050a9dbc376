# mien::speech: TTS (espeak-ng, behind an interface), phonemes to visemes, PCA co-articulation,
# expression-aware lip shapes. espeak-ng is linked here and nowhere else.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
find_package(Eigen3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
mien_module(speech SOURCES tts.cpp espeak_engine.cpp speech_config.cpp mouth_pca.cpp lipsync.cpp wav.cpp timings.cpp
            speak.cpp ssml.cpp
            LIBS mien::config mien::face Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::ESPEAK)
