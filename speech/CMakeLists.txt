# mien::speech: TTS (espeak-ng, behind an interface), audio files, phonemes to visemes, PCA co-articulation,
# expression-aware lip shapes. espeak-ng and PocketSphinx are linked here and nowhere else.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
# Audio files: libsndfile decodes (WAV, FLAC, Ogg Vorbis/Opus, MP3), libsamplerate resamples.
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
# English forced alignment and phone recognition: PocketSphinx with Debian's US English model.
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which the packages do not create (sphinxbase's
# headers are in the multiarch folder it also names): only the folders that exist are used.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
set(POCKETSPHINX_INCLUDES "")
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND POCKETSPHINX_INCLUDES "${dir}")
  endif()
endforeach()
find_package(Eigen3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
mien_module(speech SOURCES tts.cpp espeak_engine.cpp speech_config.cpp mouth_pca.cpp lipsync.cpp wav.cpp audio_file.cpp
            timings.cpp speak.cpp mfcc.cpp align.cpp
            viseme_recognizer.cpp sphinx.cpp lip_metrics.cpp ssml.cpp loudness.cpp streaming_lipsync.cpp
            LIBS mien::config mien::face Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::ESPEAK
                 PkgConfig::SNDFILE PkgConfig::SAMPLERATE)
# Private: its include folders (sphinxbase's err.h, matrix.h ...) stay out of other modules' paths.
target_include_directories(mien_speech SYSTEM PRIVATE ${POCKETSPHINX_INCLUDES})
target_link_libraries(mien_speech PRIVATE ${POCKETSPHINX_LINK_LIBRARIES})
