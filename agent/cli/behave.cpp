// `mien behave`: non-verbal behaviour (blinks, gaze, head motion) to a .fap file; registers the
// behaviour config kind.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "agent/behaviour.h"
#include "agent/cli/commands.h"
#include "agent/timeline.h"
#include "config/schema.h"
#include "face/fap_file.h"

namespace mien::agent::cli {

void addBehaveCommand(CLI::App& app, ConfigKinds& kinds) {
  kinds.add({"behaviour", "Non-verbal behaviour: blinks, gaze, head motion, liveliness (agent/behaviour.h)",
             [] { return config::dump(BehaviourConfig{}, "mien behaviour config (agent/behaviour.h)."); },
             [](const std::filesystem::path& file) { (void)config::load<BehaviourConfig>(file); }});

  struct Options {
    std::string config, speech, out;
    double seconds = 10.0;
    int fps = 25;
    std::optional<double> liveliness;
    std::optional<std::uint64_t> seed;
  };
  auto options = std::make_shared<Options>();
  auto* behave =
      app.add_subcommand("behave", "Run non-verbal behaviour (blinks, gaze, head) and write the FAP frames");
  behave->add_option("-o,--output", options->out, ".fap file to write")->required()->check(outputFile());
  behave->add_option("--seconds", options->seconds, "Seconds to simulate")->check(finiteNumber(0.0, 86400.0));
  behave->add_option("--fps", options->fps, "Frame rate: 25, 30 or 60");
  behave->add_option("--config", options->config, "Behaviour config (`mien config dump behaviour`)");
  behave->add_option("--liveliness", options->liveliness, "Overrides liveliness.overall, 0..1")
      ->check(finiteNumber(0.0, 1.0));
  behave->add_option("--seed", options->seed, "Overrides the config's seed")
      ->check(wholeNumber(0, std::numeric_limits<std::int64_t>::max()));
  behave->add_option("--speech", options->speech, ".fap file whose mouth FAPs play as speech from t = 0");
  behave->callback([options] {
    TimelineConfig config{.fps = options->fps};
    if (!options->config.empty()) config.behaviour = config::load<BehaviourConfig>(options->config);
    if (options->liveliness) config.behaviour.liveliness.overall = *options->liveliness;
    if (options->seed) config.behaviour.seed = *options->seed;
    Timeline timeline(config);
    std::unique_ptr<FapSequenceSpeech> speech;
    if (!options->speech.empty()) {
      // No audio here: the mouth plays, and the speaking state raises the blink rate.
      speech = std::make_unique<FapSequenceSpeech>(readFapFileWarning(options->speech),
                                                   std::span<const float>(), 0);
      timeline.attachSpeech(speech.get());
    }
    face::FapSequence sequence =
        timeline.run(static_cast<std::int64_t>(std::llround(options->seconds * options->fps)));
    sequence.name = "mien-behave";
    face::writeFapFile(options->out, sequence);
  });
}

}  // namespace mien::agent::cli
