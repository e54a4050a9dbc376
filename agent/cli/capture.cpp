// `mien capture import`: performances captured elsewhere as MPEG-4 FAP files: ARKit weights from a
// Live Link Face CSV (face/offline/live_link.h).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "config/error.h"
#include "face/arkit.h"
#include "face/fap_file.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/live_link.h"

namespace mien::agent::cli {

void addCaptureCommands(CLI::App& app) {
  auto* capture = app.add_subcommand("capture", "Import captured performances as MPEG-4 FAP files");
  capture->require_subcommand(1);
  struct Options {
    std::string input, output, map;
    double fps = 60;
  };
  auto options = std::make_shared<Options>();
  auto* import = capture->add_subcommand("import", "A Live Link Face CSV (ARKit weights) as a .fap file");
  import->add_option("INPUT", options->input, "The Live Link Face CSV (columns: face/offline/live_link.h)")
      ->required();
  import->add_option("-o,--output", options->output, "The .fap file to write")->required();
  import->add_option("--arkit-map", options->map,
                     "The ARKit -> FAP map (default: config/faces/arkit_faps.yaml)");
  import->add_option("--fps", options->fps, "Frame rate of the take (Live Link Face records at 60)")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  import->footer(
      "Weights become FAPs through the map measured on the ICT FaceKit (face/arkit.h); HeadYaw/Pitch/Roll\n"
      "become FAPs 49, 48, 50 and the eye angles FAPs 23-26. Prints frames and FAPs used as JSON.");
  import->callback([options] {
    const face::ArkitFapMap map(face::offline::loadArkitFapRows(
        options->map.empty() ? face::offline::shippedArkitFapFile() : std::filesystem::path(options->map)));
  const face::offline::LiveLinkTake take = face::offline::readLiveLinkCsv(options->input);
  face::FapSequence sequence = face::offline::liveLinkToFaps(take, map, options->fps);
  sequence.name = std::filesystem::path(options->input).stem().string();
  face::writeFapFile(options->output, sequence);
  nlohmann::ordered_json out;
  out["input"] = options->input;
  out["format"] = "live-link-face";
  out["frames"] = sequence.frames.size();
  out["fps"] = sequence.fps;
  out["head"] = take.has_head;
  out["eyes"] = take.has_eyes;
  out["faps"] = sequence.fapsUsed();
  out["fap_file"] = options->output;
  std::cout << out.dump() << "\n";
});
}  // namespace mien::agent::cli

}  // namespace mien::agent::cli
