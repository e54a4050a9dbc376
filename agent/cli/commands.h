// The `mien` command line: one file per command group adds its subcommands, and the config kinds
// it owns. Every command returns through main(), which maps exceptions to the documented exit codes
// (0 ok, 1 runtime failure, 2 bad input or usage; see config/error.h).
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>

#include "agent/cli/config_kinds.h"
#include "face/fap_file.h"

namespace mien::agent::cli {

// `mien say TEXT -o OUT.mp4`: the main job, every module together (say.cpp).
void addSayCommand(CLI::App& app);
// `mien view [MODEL]`: the agent live in a GLFW window with sound (view.cpp).
void addViewCommand(CLI::App& app);
// `mien config kinds|dump|check` (config.cpp).
void addConfigCommands(CLI::App& app, const ConfigKinds& kinds);
// `mien fap info|encode|decode|export-gltf`: MPEG-4 FAP files, the compact FAP stream, glTF weights
// (fap.cpp).
void addFapCommands(CLI::App& app);
// `mien behave`, and the behaviour config kind (behave.cpp).
void addBehaveCommand(CLI::App& app, ConfigKinds& kinds);
// `mien script check|run`, and the dialogue-script config kind (script.cpp).
void addScriptCommands(CLI::App& app, ConfigKinds& kinds);
// `mien serve`, and the serve config kind (serve.cpp).
void addServeCommand(CLI::App& app, ConfigKinds& kinds);
// `mien face info|influence|pose`, and the influence-overrides config kind (face.cpp).
void addFaceCommands(CLI::App& app);
void addFaceConfigKinds(ConfigKinds& kinds);
// `mien capture import`: captured performances as .fap files, and the capture-markers config kind
// (capture.cpp).
void addCaptureCommands(CLI::App& app);
void addCaptureConfigKinds(ConfigKinds& kinds);
// `mien render`: headless video of a face from a FAP file and a WAV (render.cpp).
void addRenderCommands(CLI::App& app);
// `mien emotion models|simulate`, and the emotion config kinds (emotion.cpp).
void addEmotionCommands(CLI::App& app);
void addEmotionConfigKinds(ConfigKinds& kinds);
// `mien speech say|animate|train-pca`, and the speech config kinds (speech.cpp).
void addSpeechCommands(CLI::App& app);
void addSpeechConfigKinds(ConfigKinds& kinds);

// Option checks that CLI::Range lacks: NaN and infinity are rejected (NaN passes every comparison),
// and so is an empty value. finiteNumber accepts [lo, hi], or (lo, hi] when `above_lo`;
// wholeNumber accepts the integers in [lo, hi].
CLI::Validator finiteNumber(double lo, double hi, bool above_lo = false);
CLI::Validator wholeNumber(long long lo, long long hi);

// The text a command speaks: anything but nothing (empty, or only spaces and line breaks).
CLI::Validator wordsToSay();

// Options that name what a command writes, checked before it runs so that a path it cannot write
// is a usage error (exit 2) naming the option, not a failure after the work: outputFile rejects an
// empty path, a folder, and a file in a folder that does not exist (with `makes_folders`, the
// command makes the missing ones, so the nearest that exists must be a folder) or that the user
// may not write to; outputFolder rejects a path that is a file, or under one.
CLI::Validator outputFile(bool makes_folders = false);
CLI::Validator outputFolder();
// std::filesystem::create_directories for the folders an output path needs; a failure (a file
// in the way, a file system that refuses) is an InputError naming `option` and the folder.
void makeFolders(const std::filesystem::path& folder, std::string_view option);

// face::readFapFile, with the reader's warnings (a frame count other than the header's, a cut
// last frame) printed on stderr, one line each: "mien: warning: FILE:LINE: ...".
face::FapSequence readFapFileWarning(const std::filesystem::path& file);

// Builds the whole CLI. `kinds` must outlive `app`.
void buildCli(CLI::App& app, ConfigKinds& kinds);

}  // namespace mien::agent::cli
