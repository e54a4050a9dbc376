// The `mien` command line: one function per module adds that module's subcommands.
// Every command returns through main(), which maps exceptions to the documented exit codes
// (0 ok, 1 runtime failure, 2 bad input or usage; see config/error.h).
#pragma once

#include <CLI/CLI.hpp>

#include "agent/config_kinds.h"

namespace mien::agent {

// `mien config ...`: list, dump and check config kinds.
void addConfigCommands(CLI::App& app, const ConfigKinds& kinds);
// `mien fap ...`: inspect and convert MPEG-4 FAP files.
void addFapCommands(CLI::App& app);
// `mien face ...`: inspect face models (agent/cli_face.cpp).
void addFaceCommands(CLI::App& app);
// The face's config kinds (influence-overrides).
void addFaceConfigKinds(ConfigKinds& kinds);
// `mien render`: headless video of a face from a FAP file and a WAV (render/).
void addRenderCommands(CLI::App& app);

// `mien fap encode|decode`, `mien behave`, `mien script check|run`; registers the behaviour and
// dialogue-script config kinds (agent/cli_agent.cpp). Needs addFapCommands() first.
void addAgentCommands(CLI::App& app, ConfigKinds& kinds);
// `mien script check|run`: dialogue scripts on a live agent (agent/cli_script.cpp).
void addScriptCommands(CLI::App& app);
// `mien emotion ...`: list models, simulate event logs; and the emotion config kinds.
void addEmotionCommands(CLI::App& app);
void addEmotionConfigKinds(ConfigKinds& kinds);

// `mien speech ...`: speak text into WAV + FAP track + timings, animate external timings, train the PCA.
void addSpeechCommands(CLI::App& app);
// Registers speech-phonemes, speech-visemes and speech-articulation.
void addSpeechConfigKinds(ConfigKinds& kinds);

// `mien say TEXT -o OUT.mp4`: the main job, every module together (agent/cli_say.cpp).
void addSayCommand(CLI::App& app);

// Builds the whole CLI. `kinds` must outlive `app`.
void buildCli(CLI::App& app, ConfigKinds& kinds);

}  // namespace mien::agent
