#include "face/influence_table.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "config/error.h"

namespace mien::face {
namespace {

constexpr std::string_view kParse = "face::parseInfluenceTable";

struct Fnv {
  std::uint64_t value = 1469598103934665603ull;
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) value = (value ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& item) {
    bytes(&item, sizeof(T));
  }
};

std::string floatText(float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string hexText(std::uint64_t value) {
  char buffer[17];
  const auto result = std::to_chars(buffer, buffer + 16, value, 16);
  std::string text(buffer, result.ptr);
  return std::string(16 - text.size(), '0') + text;
}

// A whitespace tokenizer that knows its line and skips `#` comments.
class Tokens {
 public:
  Tokens(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  bool atEnd() {
    skip();
    return pos_ >= text_.size();
  }
  int line() const { return line_; }

  std::string_view next(std::string_view what) {
    skip();
    if (pos_ >= text_.size()) fail(what, "a value", "the end of the file");
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) && text_[pos_] != '#') ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void expect(std::string_view word) {
    if (atEnd()) fail("keyword", quote(word), "the end of the file");
    const std::string_view token = next(word);
    if (token != word) fail("keyword", quote(word), quote(token));
  }
  template <class T>
  T number(std::string_view what, int base = 10) {
    const std::string_view token = next(what);
    T value{};
    std::from_chars_result result;
    if constexpr (std::is_floating_point_v<T>) {
      result = std::from_chars(token.data(), token.data() + token.size(), value);
    } else {
      result = std::from_chars(token.data(), token.data() + token.size(), value, base);
    }
    if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
      fail(what, std::is_floating_point_v<T> ? "a number" : "an integer", quote(token));
    }
    return value;
  }
  [[noreturn]] void fail(std::string_view what, std::string_view expected, std::string_view got) const {
    throw InputError(placeText(source_, line_, 0, errorText(kParse, what, expected, got)));
  }

 private:
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

glm::vec3 readVec(Tokens& tokens, std::string_view what) {
  glm::vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = tokens.number<float>(what);
  return v;
}

std::string vecText(const glm::vec3& v) {
  return floatText(v.x) + " " + floatText(v.y) + " " + floatText(v.z);
}

}  // namespace

std::string_view axisName(int axis) {
  static constexpr std::string_view kNames[] = {"x", "y", "z"};
  return axis >= 0 && axis < 3 ? kNames[axis] : "?";
}

const InfluenceRegion* InfluenceTable::find(FdpId fdp, int axis, std::uint32_t mesh) const {
  const auto key = std::tuple(fdp, axis, mesh);
  const auto it = std::lower_bound(regions_.begin(), regions_.end(), key, [](const InfluenceRegion& r, const auto& k) {
    return std::tuple(r.fdp, static_cast<int>(r.axis), r.mesh) < k;
  });
  if (it == regions_.end() || it->fdp != fdp || it->axis != axis || it->mesh != mesh) return nullptr;
  return &*it;
}

std::uint64_t meshHash(const FaceModel& model) {
  Fnv fnv;
  fnv.add(static_cast<std::uint64_t>(model.meshes.size()));
  for (const SubMesh& mesh : model.meshes) {
    fnv.add(mesh.role);
    fnv.add(static_cast<std::uint64_t>(mesh.positions.size()));
    fnv.bytes(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    fnv.add(static_cast<std::uint64_t>(mesh.triangles.size()));
    fnv.bytes(mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
  }
  for (const FeaturePoint& point : model.feature_points) {
    fnv.add(point.id.group);
    fnv.add(point.id.index);
    fnv.add(point.mesh);
    fnv.add(point.vertex);
  }
  return fnv.value;
}

std::string formatInfluenceTable(const InfluenceTable& table) {
  std::string out;
  out += "# mien influence table: for each feature point and axis, its vertices with weights.\n";
  out += "# Format documented in face/influence_table.h.\n";
  out += std::string(InfluenceTable::kTag) + " " + std::to_string(InfluenceTable::kFormatVersion) + "\n";
  out += "source_hash " + hexText(table.sourceHash()) + "\n";
  out += "meshes " + std::to_string(table.meshVertexCounts().size());
  for (std::uint32_t count : table.meshVertexCounts()) out += " " + std::to_string(count);
  out += "\n";
  const RigidParts& rigid = table.rigid();
  out += "eye_left " + std::to_string(rigid.has_left_eye) + " " + vecText(rigid.left_eye_centre) + "\n";
  out += "eye_right " + std::to_string(rigid.has_right_eye) + " " + vecText(rigid.right_eye_centre) + "\n";
  out += "jaw " + std::to_string(rigid.has_jaw) + " " + vecText(rigid.jaw_pivot) + "\n";
  out += "neck " + std::to_string(rigid.neck_from_fdp) + " " + vecText(rigid.neck_pivot) + "\n";
  out += "tongue " + std::to_string(rigid.tongue_mesh) + "\n";
  out += "regions " + std::to_string(table.regions().size()) + "\n";
  for (const InfluenceRegion& region : table.regions()) {
    out += "region " + region.fdp.text() + " " + std::string(axisName(region.axis)) + " " +
           std::to_string(region.mesh) + " " + std::to_string(region.end - region.begin) + "\n";
    int column = 0;
    for (const InfluenceEntry& entry : table.entries(region)) {
      out += std::to_string(entry.vertex) + " " + floatText(entry.weight);
      out += (++column % 8 == 0) ? "\n" : " ";
    }
    if (column % 8 != 0) out.back() = '\n';
  }
  out += "end\n";
  return out;
}

InfluenceTable parseInfluenceTable(std::string_view text, std::string_view source) {
  Tokens tokens(text, source);
  InfluenceTable table;
  const std::string_view tag = tokens.next("tag");
  if (tag != InfluenceTable::kTag) tokens.fail("file tag", quote(InfluenceTable::kTag), quote(tag));
  const int version = tokens.number<int>("format version");
  if (version != InfluenceTable::kFormatVersion) {
    tokens.fail("format version", std::to_string(InfluenceTable::kFormatVersion), std::to_string(version));
  }
  tokens.expect("source_hash");
  table.source_hash_ = tokens.number<std::uint64_t>("source_hash", 16);
  tokens.expect("meshes");
  const auto mesh_count = tokens.number<std::uint32_t>("mesh count");
  if (mesh_count > 4096) tokens.fail("mesh count", "at most 4096", std::to_string(mesh_count));
  for (std::uint32_t i = 0; i < mesh_count; ++i) {
    table.mesh_vertex_counts_.push_back(tokens.number<std::uint32_t>("vertex count of mesh " + std::to_string(i)));
  }
  RigidParts& rigid = table.rigid_;
  const auto flag = [&](std::string_view what) {
    const int value = tokens.number<int>(what);
    if (value != 0 && value != 1) tokens.fail(what, "0 or 1", std::to_string(value));
    return value == 1;
  };
  tokens.expect("eye_left");
  rigid.has_left_eye = flag("eye_left flag");
  rigid.left_eye_centre = readVec(tokens, "eye_left centre");
  tokens.expect("eye_right");
  rigid.has_right_eye = flag("eye_right flag");
  rigid.right_eye_centre = readVec(tokens, "eye_right centre");
  tokens.expect("jaw");
  rigid.has_jaw = flag("jaw flag");
  rigid.jaw_pivot = readVec(tokens, "jaw pivot");
  tokens.expect("neck");
  rigid.neck_from_fdp = flag("neck flag");
  rigid.neck_pivot = readVec(tokens, "neck pivot");
  tokens.expect("tongue");
  rigid.tongue_mesh = tokens.number<std::int32_t>("tongue mesh");
  if (rigid.tongue_mesh < -1 || rigid.tongue_mesh >= static_cast<std::int32_t>(mesh_count)) {
    tokens.fail("tongue mesh", "-1 or a mesh index less than " + std::to_string(mesh_count),
                std::to_string(rigid.tongue_mesh));
  }
  tokens.expect("regions");
  const auto region_count = tokens.number<std::uint32_t>("region count");
  for (std::uint32_t r = 0; r < region_count; ++r) {
    tokens.expect("region");
    const std::string_view id_text = tokens.next("feature point");
    const auto id = parseFdpId(id_text);
    if (!id) tokens.fail("feature point of region " + std::to_string(r + 1), "an MPEG-4 id such as 2.1", quote(id_text));
    const std::string_view axis_text = tokens.next("axis");
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (axis_text == axisName(a)) axis = a;
    }
    if (axis < 0) tokens.fail("axis of region " + id->text(), "x, y or z", quote(axis_text));
    const std::string what = "region " + id->text() + " " + std::string(axis_text);
    const auto mesh = tokens.number<std::uint32_t>("mesh of " + what);
    if (mesh >= mesh_count) tokens.fail("mesh of " + what, "less than " + std::to_string(mesh_count), std::to_string(mesh));
    InfluenceRegion region{*id, static_cast<std::uint8_t>(axis), mesh, 0, 0};
    if (!table.regions_.empty()) {
      const InfluenceRegion& last = table.regions_.back();
      if (std::tuple(last.fdp, last.axis, last.mesh) >= std::tuple(region.fdp, region.axis, region.mesh)) {
        tokens.fail("order of " + what, "regions sorted by feature point, axis and mesh, each once",
                    "it after region " + last.fdp.text() + " " + std::string(axisName(last.axis)) + " " +
                        std::to_string(last.mesh));
      }
    }
    const auto count = tokens.number<std::uint32_t>("entry count of " + what);
    const std::uint32_t vertex_count = table.mesh_vertex_counts_[mesh];
    if (count > vertex_count) {
      tokens.fail("entry count of " + what, "at most " + std::to_string(vertex_count), std::to_string(count));
    }
    region.begin = static_cast<std::uint32_t>(table.entries_.size());
    for (std::uint32_t i = 0; i < count; ++i) {
      InfluenceEntry entry;
      entry.vertex = tokens.number<std::uint32_t>("vertex of " + what);
      if (entry.vertex >= vertex_count) {
        tokens.fail("vertex of " + what, "less than " + std::to_string(vertex_count), std::to_string(entry.vertex));
      }
      if (i > 0 && entry.vertex <= table.entries_.back().vertex) {
        tokens.fail("vertex of " + what, "more than " + std::to_string(table.entries_.back().vertex) + " (ascending)",
                    std::to_string(entry.vertex));
      }
      entry.weight = tokens.number<float>("weight of " + what);
      if (!(entry.weight > 0.0f && entry.weight <= 1.0f)) {
        tokens.fail("weight of vertex " + std::to_string(entry.vertex) + " in " + what, "a number in (0, 1]",
                    floatText(entry.weight));
      }
      table.entries_.push_back(entry);
    }
    region.end = static_cast<std::uint32_t>(table.entries_.size());
    table.regions_.push_back(region);
  }
  tokens.expect("end");
  if (!tokens.atEnd()) tokens.fail("text after end", "nothing", quote(tokens.next("text")));
  return table;
}

void writeInfluenceTable(const std::filesystem::path& file, const InfluenceTable& table) {
  std::ofstream stream(file, std::ios::binary);
  stream << formatInfluenceTable(table);
  stream.close();
  if (!stream) {
    throw RuntimeError(errorText("face::writeInfluenceTable", "cannot write file " + quote(file.string())));
  }
}

InfluenceTable readInfluenceTable(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw InputError(errorText("face::readInfluenceTable", "cannot read file \"" + file.string() + "\""));
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return parseInfluenceTable(buffer.str(), file.string());
}

void checkTableMatches(const InfluenceTable& table, const FaceModel& model, std::string_view source) {
  std::vector<std::uint32_t> counts;
  for (const SubMesh& mesh : model.meshes) counts.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
  const auto countsText = [](std::span<const std::uint32_t> values) {
    std::string text;
    for (std::uint32_t v : values) text += (text.empty() ? "" : " ") + std::to_string(v);
    return "vertex counts [" + text + "]";
  };
  const std::string where = std::string(source) + ": ";
  if (!std::ranges::equal(counts, table.meshVertexCounts())) {
    throw InputError(where + errorText("face::checkTableMatches", "influence table for model " + quote(model.name),
                                       countsText(counts), countsText(table.meshVertexCounts())));
  }
  const std::uint64_t hash = meshHash(model);
  if (hash != table.sourceHash()) {
    throw InputError(where + errorText("face::checkTableMatches",
                                       "source hash of the influence table for model " + quote(model.name),
                                       hexText(hash) + " (rebuild the table)", hexText(table.sourceHash())));
  }
}

}  // namespace mien::face
