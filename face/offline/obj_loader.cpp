// Wavefront OBJ: positions (with the common `v x y z r g b` vertex colours) and faces; `o` or `g`
// starts a sub-mesh, or, in a file without either, `usemtl`. Everything else (vt, vn, material
// libraries, smoothing groups) is skipped: the face rig needs only the surface.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <unordered_map>

#include "config/error.h"
#include "face/offline/face_loader.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readObj";

[[noreturn]] void fail(const std::filesystem::path& file, int line, std::string_view what, std::string_view expected,
                       std::string_view got) {
  throw InputError(placeText(file.string(), line, 0, errorText(kReader, what, expected, got)));
}

// The whitespace-separated tokens of one line, into `tokens` (reused from line to line).
void split(std::string_view text, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r') ++j;
    if (j > i) tokens.push_back(text.substr(i, j - i));
    i = j;
  }
}

// Whether any line of the file is an `o` or `g` line. Rewinds the stream.
bool hasGroupLines(std::ifstream& stream) {
  std::string line;
  std::vector<std::string_view> tokens;
  bool found = false;
  while (!found && std::getline(stream, line)) {
    split(line, tokens);
    found = !tokens.empty() && (tokens[0] == "o" || tokens[0] == "g");
  }
  stream.clear();
  stream.seekg(0);
  return found;
}

// Reads `file`; the file's whole vertex list goes to `all_positions`. With `faces_required` false a
// file of `v` lines only is accepted (and gives a model without meshes).
FaceModel parseObj(const std::filesystem::path& file, std::vector<glm::vec3>& all_positions,
                   bool faces_required) {
  std::vector<glm::vec3> colors;  // per `v` line, its colour (when it has one)
  std::vector<char> colored;      // per `v` line, whether it has one
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(errorText(kReader, "cannot read file " + file.string(), "a readable .obj file", "no such file"));
  }
  const bool split_by_material = !hasGroupLines(stream);
  FaceModel model;
  model.name = file.stem().string();
  std::vector<glm::vec3>& positions = all_positions;  // the file's global vertex list
  positions.clear();
  // Per sub-mesh: global index -> local index.
  struct Open {  // only the vertices the sub-mesh uses
    std::unordered_map<std::uint32_t, std::uint32_t> local;
  };
  std::vector<Open> open;
  std::size_t current = 0;  // the sub-mesh faces go to
  const auto startMesh = [&](std::string name) {
    model.meshes.push_back(SubMesh{.name = std::move(name)});
    open.push_back({});
    current = model.meshes.size() - 1;
  };
  std::string line;
  std::vector<std::string_view> tokens;
  std::vector<std::uint32_t> corner;  // a face's vertices, as local indices
  int number = 0;
  while (std::getline(stream, line)) {
    ++number;
    split(line, tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view kind = tokens[0];
    if (kind == "v") {
      if (tokens.size() < 4) fail(file, number, "vertex", "3 coordinates", std::to_string(tokens.size() - 1));
      glm::vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view t = tokens[k + 1];
        const auto result = std::from_chars(t.data(), t.data() + t.size(), p[k]);
        if (result.ec != std::errc() || result.ptr != t.data() + t.size()) fail(file, number, "vertex coordinate", "a number", quote(t));
        if (!std::isfinite(p[k])) fail(file, number, "vertex coordinate", "a finite number", quote(t));
      }
      positions.push_back(p);
      glm::vec3 c(0.0f);
      if (tokens.size() == 7) {
        for (int k = 0; k < 3; ++k) {
          const std::string_view t = tokens[k + 4];
          const auto result = std::from_chars(t.data(), t.data() + t.size(), c[k]);
          if (result.ec != std::errc() || result.ptr != t.data() + t.size() || !(c[k] >= 0.0f && c[k] <= 1.0f))
            fail(file, number, "vertex colour", "a number from 0 to 1 (linear RGB)", quote(t));
        }
      }
      colors.push_back(c);
      colored.push_back(tokens.size() == 7);
    } else if (kind == "o" || kind == "g") {
      std::string name =
          tokens.size() > 1 ? std::string(tokens[1]) : "mesh" + std::to_string(model.meshes.size());
      if (!validUtf8(name)) fail(file, number, std::string(kind) + " name", "UTF-8 text", "ill-formed UTF-8");
      // A `g` right after an `o` (or a repeated name) continues the same sub-mesh.
      if (!model.meshes.empty() && (model.meshes.back().triangles.empty() || model.meshes.back().name == name)) {
        if (model.meshes.back().triangles.empty()) model.meshes.back().name = name;
        continue;
      }
      startMesh(name);
    } else if (kind == "usemtl" && split_by_material) {
      // One sub-mesh per material, named after it; a material used again continues its sub-mesh.
      std::string name =
          tokens.size() > 1 ? std::string(tokens[1]) : "mesh" + std::to_string(model.meshes.size());
      if (!validUtf8(name)) fail(file, number, "usemtl name", "UTF-8 text", "ill-formed UTF-8");
      const auto same = std::find_if(model.meshes.begin(), model.meshes.end(),
                                     [&](const SubMesh& mesh) { return mesh.name == name; });
      if (same != model.meshes.end()) {
        current = static_cast<std::size_t>(same - model.meshes.begin());
      } else if (!model.meshes.empty() && model.meshes[current].triangles.empty()) {
        model.meshes[current].name = std::move(name);
      } else {
        startMesh(std::move(name));
      }
    } else if (kind == "f") {
      if (tokens.size() < 4) fail(file, number, "face", "at least 3 vertices", std::to_string(tokens.size() - 1));
      if (model.meshes.empty()) startMesh(model.name);
      SubMesh& mesh = model.meshes[current];
      std::unordered_map<std::uint32_t, std::uint32_t>& local = open[current].local;
      corner.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view t = tokens[k].substr(0, tokens[k].find('/'));
        long long index = 0;
        const auto result = std::from_chars(t.data(), t.data() + t.size(), index);
        if (result.ec != std::errc() || result.ptr != t.data() + t.size() || index == 0) {
          fail(file, number, "face vertex", "a vertex number (1-based, or negative from the end)", quote(tokens[k]));
        }
        const long long global = index > 0 ? index - 1 : static_cast<long long>(positions.size()) + index;
        if (global < 0 || global >= static_cast<long long>(positions.size())) {
          fail(file, number, "face vertex index", "1.." + std::to_string(positions.size()) + " (vertices so far)",
               std::to_string(index));
        }
        const auto [at, added] = local.try_emplace(static_cast<std::uint32_t>(global),
                                                   static_cast<std::uint32_t>(mesh.positions.size()));
        if (added) {
          mesh.positions.push_back(positions[global]);
          mesh.source_vertices.push_back(static_cast<std::uint32_t>(global));
        }
        corner.push_back(at->second);
      }
      for (std::size_t k = 1; k + 1 < corner.size(); ++k) mesh.triangles.push_back({corner[0], corner[k], corner[k + 1]});
    }
  }
  std::erase_if(model.meshes, [](const SubMesh& mesh) { return mesh.positions.empty(); });
  // A sub-mesh keeps vertex colours when every one of its vertices has one.
  for (SubMesh& mesh : model.meshes) {
    const bool all = std::all_of(mesh.source_vertices.begin(), mesh.source_vertices.end(),
                                 [&](std::uint32_t v) { return colored[v] != 0; });
    if (!all) continue;
    mesh.colors.reserve(mesh.source_vertices.size());
    for (std::uint32_t v : mesh.source_vertices) mesh.colors.push_back(colors[v]);
  }
  if (model.meshes.empty() && faces_required)
    fail(file, number, "geometry", "at least one face (f line)", "none");
  model.source_vertex_count = static_cast<std::uint32_t>(positions.size());
  return model;
}

}  // namespace

FaceModel readObj(const std::filesystem::path& file) {
  std::vector<glm::vec3> positions;
  return parseObj(file, positions, true);
}

FaceModel readObjPose(const FaceModel& model, const std::filesystem::path& pose_file) {
  constexpr const char* kPoseReader = "face::offline::readObjPose";
  std::vector<glm::vec3> positions;
  parseObj(pose_file, positions, false);
  if (model.source_vertex_count == 0) {
    throw InputError(errorText(kPoseReader, "pose " + pose_file.string() + " of model " + model.name,
                               "a model read from an OBJ file (its vertex order)",
                               "a model of another format"));
  }
  if (positions.size() != model.source_vertex_count) {
    throw InputError(
        errorText(kPoseReader, "vertex count of pose " + pose_file.string(),
                  std::to_string(model.source_vertex_count) + " vertices (as model " + model.name + ")",
                  std::to_string(positions.size())));
  }
  FaceModel posed = model;
  for (SubMesh& mesh : posed.meshes) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
      mesh.positions[v] = positions[mesh.source_vertices[v]];
    mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  }
  return posed;
}

}  // namespace mien::face::offline
