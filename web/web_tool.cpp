// mien_web_tool: the native side of web/ (web/README.md).
//
//   mien_web_tool pack MODEL -o FACE.mesh
//       writes MODEL ("default" or any file `mien face` reads) as a face-mesh file
//       (web/face_mesh_file.h), what the WebAssembly runtime loads beside `mien face influence -o`
//   mien_web_tool bench FACE.mesh TABLE STREAM [--passes N] [--dump-frame K --dump OUT.f32]
//       plays a FAP stream file (`mien fap encode`) through web/face_wasm.h natively, on one thread,
//       the code the browser runs; prints {"frames", "passes", "ms_per_frame"} as JSON, where
//       ms_per_frame is decode + pose per frame, the best mean of N passes (5), each timed whole,
//       after a first pass that makes the dump. --dump writes frame K's
//       posed positions (every sub-mesh in order, 3 float32 per vertex, little-endian).
//
// Exit codes as `mien`'s: 0 ok, 1 runtime failure, 2 bad input or usage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "config/error.h"
#include "face/offline/face_loader.h"
#include "web/face_mesh_file.h"
#include "web/face_wasm.h"

namespace {

using mien::errorText;
using mien::InputError;
using mien::quote;
using mien::RuntimeError;

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(errorText("web::readFile", "cannot open file " + quote(path)));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw RuntimeError(errorText("web::writeFile", "cannot write file " + quote(path)));
}

// The packets of a length-prefixed stream file (unsigned LEB128 lengths, agent/fap_stream.h).
std::vector<std::vector<std::uint8_t>> packets(const std::vector<std::uint8_t>& bytes,
                                               const std::string& source) {
  std::vector<std::vector<std::uint8_t>> out;
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::uint64_t size = 0;
    int shift = 0;
    while (true) {
      if (at >= bytes.size() || shift > 28) {
        throw InputError(source + ": " +
                         errorText("web::packets", "packet length", "an LEB128 varint", "a truncated one"));
      }
      const std::uint8_t byte = bytes[at++];
      size |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      shift += 7;
      if (!(byte & 0x80)) break;
    }
    if (size > bytes.size() - at) {
      throw InputError(source + ": " +
                       errorText("web::packets", "packet " + std::to_string(out.size()),
                                 std::to_string(size) + " bytes", std::to_string(bytes.size() - at)));
    }
    out.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                     bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
    at += size;
  }
  return out;
}

int pack(const std::vector<std::string>& args) {
  if (args.size() != 3 || args[1] != "-o") {
    throw InputError(
        errorText("web::pack", "arguments", "MODEL -o FACE.mesh", std::to_string(args.size()) + " words"));
  }
  const mien::face::FaceModel model = mien::face::offline::loadFaceModel(args[0]);
  const std::vector<std::uint8_t> bytes = mien::web::formatFaceMesh(model);
  writeFile(args[2], bytes.data(), bytes.size());
  std::cout << "{\"model\": \"" << model.name << "\", \"meshes\": " << model.meshes.size()
            << ", \"vertices\": " << model.vertexCount() << ", \"bytes\": " << bytes.size() << "}\n";
  return 0;
}

int bench(const std::vector<std::string>& args) {
  if (args.size() < 3) {
    throw InputError(errorText("web::bench", "arguments", "FACE.mesh TABLE STREAM [options]",
                               std::to_string(args.size()) + " words"));
  }
  int passes = 5;
  long dump_frame = -1;
  std::string dump;
  for (std::size_t i = 3; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--passes" && has_value) {
      passes = std::max(1, std::stoi(args[++i]));
    } else if (args[i] == "--dump-frame" && has_value) {
      dump_frame = std::stol(args[++i]);
    } else if (args[i] == "--dump" && has_value) {
      dump = args[++i];
    } else {
      throw InputError(
          errorText("web::bench", "option", "--passes N, --dump-frame K or --dump FILE", quote(args[i])));
    }
  }
  const std::vector<std::uint8_t> mesh = readFile(args[0]), table = readFile(args[1]);
  const auto stream = packets(readFile(args[2]), args[2]);
  MienFace* face =
      mien_face_create(mesh.data(), static_cast<std::uint32_t>(mesh.size()),
                       reinterpret_cast<const char*>(table.data()), static_cast<std::uint32_t>(table.size()));
  if (!face) throw InputError(mien_last_error());
  MienFapDecoder* decoder = mien_fap_decoder_create();
  std::uint8_t* packet = mien_fap_decoder_packet(decoder);
  long frames = 0;
  for (const auto& bytes : stream) {  // the first pass: the dump
    std::copy(bytes.begin(), bytes.end(), packet);
    const int kind = mien_fap_decoder_decode(decoder, static_cast<std::uint32_t>(bytes.size()));
    if (kind == 0) throw InputError(args[2] + ": " + mien_fap_decoder_error(decoder));
    if (kind != 2) continue;
    mien_face_apply_frame(face, decoder);
    if (frames == dump_frame && !dump.empty()) {
      std::vector<float> out;
      for (std::uint32_t m = 0; m < mien_face_mesh_count(face); ++m) {
        const float* p = mien_face_positions(face, m);
        out.insert(out.end(), p, p + 3 * static_cast<std::size_t>(mien_face_vertex_count(face, m)));
      }
      writeFile(dump, out.data(), out.size() * sizeof(float));
    }
    ++frames;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < passes;
       ++pass) {  // the timed passes, each timed whole (as web/test/parity_core.js)
    const auto start = std::chrono::steady_clock::now();
    for (const auto& bytes : stream) {
      std::copy(bytes.begin(), bytes.end(), packet);
      if (mien_fap_decoder_decode(decoder, static_cast<std::uint32_t>(bytes.size())) == 2) {
        mien_face_apply_frame(face, decoder);
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (frames) best = std::min(best, 1000.0 * seconds / static_cast<double>(frames));
  }
  mien_fap_decoder_destroy(decoder);
  mien_face_destroy(face);
  std::cout << "{\"frames\": " << frames << ", \"passes\": " << passes << ", \"ms_per_frame\": " << best
            << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && args[0] == "pack") return pack({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "bench") return bench({args.begin() + 1, args.end()});
    throw InputError(
        errorText("web::main", "command", "pack or bench", args.empty() ? "nothing" : quote(args[0])));
  } catch (const InputError& error) {
    std::cerr << "mien_web_tool: " << error.what() << "\n";
    return static_cast<int>(mien::ExitCode::kBadInput);
  } catch (const std::exception& error) {
    std::cerr << "mien_web_tool: " << error.what() << "\n";
    return static_cast<int>(mien::ExitCode::kRuntimeFailure);
  }
}
