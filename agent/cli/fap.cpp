// `mien fap info|encode|decode|export-gltf`: inspect MPEG-4 FAP files, convert them to and from the
// compact FAP stream (agent/docs/fap-stream.md), and bake them into a glTF of morph-target weights.
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/played_face.h"
#include "agent/fap_stream.h"
#include "config/error.h"
#include "face/fap_file.h"

namespace mien::agent::cli {
namespace {

std::vector<std::uint8_t> readBytes(const std::string& file, std::string_view where) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(errorText(where, "cannot read file " + file, "a readable file", "no such file"));
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& file, std::span<const std::uint8_t> bytes, std::string_view where) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw RuntimeError(errorText(where, "cannot write file " + file));
}

void addFapStreamCommands(CLI::App* fap) {
  struct Options {
    std::string in, out;
    int fap_quant = FapStreamConfig{}.fap_quant;
    int intra_period = FapStreamConfig{}.intra_period;
  };
  auto options = std::make_shared<Options>();
  auto* encode =
      fap->add_subcommand("encode", "Encode a .fap file as a compact FAP stream (agent/docs/fap-stream.md)");
  encode->add_option("FILE", options->in, ".fap file")->required();
  encode->add_option("-o,--output", options->out, "Stream file to write (length-prefixed packets)")
      ->required()
      ->check(outputFile());
  encode->add_option("--quant", options->fap_quant, "fap_quant, 1..31: multiplies each FAP's quant_step");
  encode->add_option("--intra", options->intra_period, "Frames between I frames");
  encode->footer("Prints {\"frames\", \"bytes\", \"bytes_per_frame\", \"kbps\", \"fap_bytes\"} as JSON.");
  encode->callback([options] {
    const face::FapSequence sequence = readFapFileWarning(options->in);
    const auto bytes =
        encodeFapStream(sequence, {.fap_quant = options->fap_quant, .intra_period = options->intra_period});
    writeBytes(options->out, bytes, "agent::fapEncode");
    const double frames = static_cast<double>(sequence.frames.size());
    nlohmann::ordered_json out;
    out["frames"] = sequence.frames.size();
    out["bytes"] = bytes.size();
    out["bytes_per_frame"] =
        frames > 0 ? std::round(static_cast<double>(bytes.size()) / frames * 100) / 100 : 0.0;
    out["kbps"] =
        frames > 0 ? std::round(static_cast<double>(bytes.size()) * 8 * sequence.fps / frames) / 1000 : 0.0;
    out["fap_bytes"] = face::formatFap(sequence).size();
    std::cout << out.dump() << "\n";
  });

  auto decode_options = std::make_shared<Options>();
  auto* decode = fap->add_subcommand("decode", "Decode a compact FAP stream into a .fap file");
  decode->add_option("FILE", decode_options->in, "Stream file")->required();
  decode->add_option("-o,--output", decode_options->out, ".fap file to write (version 2.1)")
      ->required()
      ->check(outputFile());
  decode->callback([decode_options] {
    const auto bytes = readBytes(decode_options->in, "agent::fapDecode");
    const face::FapSequence sequence = decodeFapStream(bytes, decode_options->in);
    face::writeFapFile(decode_options->out, sequence);
  });
}

void addFapExportGltf(CLI::App* fap) {
  struct Options {
    std::string in, out, model = "default";
  };
  auto options = std::make_shared<Options>();
  auto* command = fap->add_subcommand(
      "export-gltf",
      "Bake a .fap file into a GLB: the face with ARKit-named morph targets and their weights animation");
  command->add_option("FILE", options->in, ".fap file")->required();
  command->add_option("-o,--output", options->out, "GLB to write")->required()->check(outputFile(true));
  command
      ->add_option(
          "--model", options->model,
          "\"default\" (the built-in head), an FDP face file, or a glTF with ARKit morph targets (its own "
          "targets are kept)")
      ->capture_default_str();
  command->footer("Prints {\"file\", \"face\", \"targets\", \"frames\", \"max_weight\"} as JSON.");
  command->callback([options] {
    const face::FapSequence sequence = readFapFileWarning(options->in);
    std::cout << exportMorphGltf(options->model, sequence, options->out).json(options->out).dump() << "\n";
  });
}

}  // namespace

face::FapSequence readFapFileWarning(const std::filesystem::path& file) {
  face::FapSequence sequence = face::readFapFile(file);
  for (const std::string& warning : sequence.warnings) std::cerr << "mien: warning: " << warning << "\n";
  return sequence;
}

// `mien fap info|encode|decode|export-gltf`.
void addFapCommands(CLI::App& app) {
  auto* fap = app.add_subcommand("fap", "Inspect MPEG-4 FAP files");
  fap->require_subcommand(1);

  auto file = std::make_shared<std::string>();
  auto* info = fap->add_subcommand("info", "Print a FAP file's header and the FAPs it uses, as JSON");
  info->add_option("FILE", *file, ".fap file (versions 2.0-2.2)")->required();
  info->footer(
      "Prints {\"version\", \"name\", \"fps\", \"frames\", \"faps_used\"} as JSON, and \"warnings\" when "
      "the\n"
      "reader tolerated something (a frame count other than the header's, a cut last frame).");
  info->callback([file] {
    const face::FapSequence sequence = readFapFileWarning(*file);
    nlohmann::ordered_json out;
    out["version"] = sequence.version;
    out["name"] = sequence.name;
    out["fps"] = sequence.fps;
    out["frames"] = sequence.frames.size();
    out["faps_used"] = sequence.fapsUsed();
    if (!sequence.warnings.empty()) out["warnings"] = sequence.warnings;
    std::cout << out.dump() << "\n";
  });
  addFapStreamCommands(fap);
  addFapExportGltf(fap);
}

}  // namespace mien::agent::cli
