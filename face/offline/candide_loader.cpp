// Candide-3 (Ahlberg 2001, LiTH-ISY-R-2326): the .wfm text model (vertex and face lists; the
// animation and shape units after them are not read) and its MPEG-4 FDP table, a CSV
// "fdp,candide_vertices,note" whose vertices may be several joined by "/" (Appendix B defines
// 3.5/3.6 as the mean of the iris box corners, 11.1 as the mean of two vertices).
#include <charconv>
#include <fstream>
#include <sstream>

#include "config/error.h"
#include "face/offline/face_loader.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readCandide";

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return std::string(text.substr(first, last - first + 1));
}

}  // namespace

FaceModel readCandide(const std::filesystem::path& wfm, const std::filesystem::path& table,
                      std::vector<std::string>& warnings) {
  std::ifstream stream(wfm, std::ios::binary);
  if (!stream) throw InputError(errorText(kReader, "cannot read file " + wfm.string(), "a readable .wfm file", "no such file"));
  const auto fail = [&](const std::filesystem::path& file, int line, std::string_view what, std::string_view expected,
                        std::string_view got) {
    throw InputError(placeText(file.string(), line, 0, errorText(kReader, what, expected, got)));
  };
  SubMesh mesh{.name = "candide", .role = PartRole::kSkin};
  std::string line;
  int number = 0;
  enum class Section { kNone, kVertices, kFaces, kDone } section = Section::kNone;
  long long expected = -1;
  while (section != Section::kDone && std::getline(stream, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty()) continue;
    if (text[0] == '#') {
      if (text.find("VERTEX LIST") != std::string::npos) section = Section::kVertices, expected = -1;
      else if (text.find("FACE LIST") != std::string::npos) section = Section::kFaces, expected = -1;
      else if (section != Section::kNone && expected == 0) section = Section::kDone;
      continue;
    }
    if (section == Section::kNone) continue;
    std::istringstream fields(text);
    if (expected < 0) {
      if (!(fields >> expected) || expected < 0) fail(wfm, number, "list length", "a count", quote(text));
      continue;
    }
    if (expected == 0) {
      if (section == Section::kFaces) section = Section::kDone;
      continue;
    }
    if (section == Section::kVertices) {
      glm::vec3 p;
      if (!(fields >> p.x >> p.y >> p.z)) fail(wfm, number, "vertex", "3 coordinates", quote(text));
      mesh.positions.push_back(p);
    } else {
      long long a, b, c;
      if (!(fields >> a >> b >> c)) fail(wfm, number, "face", "3 vertex indices", quote(text));
      for (long long v : {a, b, c}) {
        if (v < 0 || v >= static_cast<long long>(mesh.positions.size())) {
          fail(wfm, number, "face vertex", "0.." + std::to_string(mesh.positions.size() - 1), std::to_string(v));
        }
      }
      // Candide's faces wind clockwise seen from the front: reversed to ours.
      mesh.triangles.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(b)});
    }
    --expected;
  }
  if (mesh.positions.empty() || mesh.triangles.empty()) fail(wfm, number, "model", "a VERTEX LIST and a FACE LIST", "none");
  FaceModel model;
  model.name = wfm.stem().string();
  model.meshes.push_back(std::move(mesh));
  const std::vector<glm::vec3>& positions = model.meshes[0].positions;

  std::ifstream csv(table, std::ios::binary);
  if (!csv) {
    throw InputError(errorText(kReader, "cannot read FDP table " + table.string(),
                               "a CSV fdp,candide_vertices,note next to the .wfm", "no such file"));
  }
  number = 0;
  while (std::getline(csv, line)) {
    ++number;
    if (number == 1 || trim(line).empty()) continue;
    const auto comma = line.find(',');
    const auto second = comma == std::string::npos ? std::string::npos : line.find(',', comma + 1);
    const std::string id_text = trim(line.substr(0, comma));
    const auto id = parseFdpId(id_text);
    if (!id) fail(table, number, "fdp", "an MPEG-4 feature point id such as 2.1", quote(id_text));
    const std::string list = trim(line.substr(comma + 1, second == std::string::npos ? std::string::npos : second - comma - 1));
    std::vector<std::uint32_t> vertices;
    std::istringstream parts(list);
    for (std::string part; std::getline(parts, part, '/');) {
      unsigned v = 0;
      const auto result = std::from_chars(part.data(), part.data() + part.size(), v);
      if (result.ec != std::errc() || result.ptr != part.data() + part.size() || v >= positions.size()) {
        fail(table, number, "candide_vertices of " + id_text, "vertex numbers below " + std::to_string(positions.size()),
             quote(part));
      }
      vertices.push_back(v);
    }
    if (vertices.empty()) fail(table, number, "candide_vertices of " + id_text, "a vertex number", "none");
    std::uint32_t chosen = vertices[0];
    if (vertices.size() > 1) {
      glm::vec3 mean(0);
      for (std::uint32_t v : vertices) mean += positions[v];
      mean /= static_cast<float>(vertices.size());
      for (std::uint32_t v = 0; v < positions.size(); ++v) {
        if (glm::distance(positions[v], mean) < glm::distance(positions[chosen], mean)) chosen = v;
      }
      warnings.push_back(placeText(table.string(), number, 0,
                                   id_text + " is the mean of vertices " + list + ": placed at vertex " +
                                       std::to_string(chosen) + ", the nearest"));
    }
    model.feature_points.push_back({*id, 0, chosen});
  }
  return model;
}

}  // namespace mien::face::offline
