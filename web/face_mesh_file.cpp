#include "web/face_mesh_file.h"

#include <cstring>
#include <string>

#include "config/error.h"

namespace mien::web {
namespace {

constexpr std::uint8_t kHasPivot = 1, kHasNormals = 2, kHasColors = 4;
constexpr std::uint8_t kRoleCount = 7;  // face::PartRole::kOther + 1

class Writer {
 public:
  std::vector<std::uint8_t> bytes;
  template <class T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void text(std::string_view s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  template <class T>
  void array(const std::vector<T>& values) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
    bytes.insert(bytes.end(), p, p + values.size() * sizeof(T));
  }
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> bytes, std::string_view source) : bytes_(bytes), source_(source) {}

  template <class T>
  T get(std::string_view what) {
    need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string text(std::string_view what) {
    const std::uint32_t size = get<std::uint32_t>(what);
    need(size, what);
    std::string out(reinterpret_cast<const char*>(bytes_.data() + at_), size);
    at_ += size;
    return out;
  }
  template <class T>
  std::vector<T> array(std::uint32_t count, std::string_view what) {
    const std::size_t size = static_cast<std::size_t>(count) * sizeof(T);
    need(size, what);
    std::vector<T> out(count);
    std::memcpy(out.data(), bytes_.data() + at_, size);
    at_ += size;
    return out;
  }
  bool atEnd() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(std::string_view what, std::string_view expected, std::string_view got) const {
    throw InputError(std::string(source_) + ": byte " + std::to_string(at_) + ": " +
                     errorText("web::parseFaceMesh", what, expected, got));
  }

 private:
  void need(std::size_t size, std::string_view what) const {
    if (bytes_.size() - at_ < size) {
      fail(what, std::to_string(size) + " more bytes",
           std::to_string(bytes_.size() - at_) + " (truncated file)");
    }
  }
  std::span<const std::uint8_t> bytes_;
  std::string_view source_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<std::uint8_t> formatFaceMesh(const face::FaceModel& model) {
  Writer out;
  out.bytes.insert(out.bytes.end(), kFaceMeshMagic.begin(), kFaceMeshMagic.end());
  out.put(kFaceMeshVersion);
  out.text(model.name);
  out.put(static_cast<std::uint32_t>(model.meshes.size()));
  for (const face::SubMesh& mesh : model.meshes) {
    const bool normals = mesh.normals.size() == mesh.positions.size() && !mesh.positions.empty();
    const bool colors = mesh.colors.size() == mesh.positions.size() && !mesh.positions.empty();
    out.text(mesh.name);
    out.put(static_cast<std::uint8_t>(mesh.role));
    out.put(static_cast<std::uint8_t>((mesh.pivot ? kHasPivot : 0) | (normals ? kHasNormals : 0) |
                                      (colors ? kHasColors : 0)));
    out.put(std::uint16_t{0});
    out.put(mesh.base_color);
    out.put(mesh.pivot.value_or(glm::vec3(0.0f)));
    out.put(static_cast<std::uint32_t>(mesh.positions.size()));
    out.put(static_cast<std::uint32_t>(mesh.triangles.size()));
    out.array(mesh.positions);
    if (normals) out.array(mesh.normals);
    if (colors) out.array(mesh.colors);
    out.array(mesh.triangles);
  }
  out.put(static_cast<std::uint32_t>(model.feature_points.size()));
  for (const face::FeaturePoint& point : model.feature_points) {
    out.put(point.id.group);
    out.put(point.id.index);
    out.put(std::uint16_t{0});
    out.put(point.mesh);
    out.put(point.vertex);
  }
  out.put(static_cast<std::uint8_t>(model.declared_fapu ? 1 : 0));
  if (model.declared_fapu) {
    const face::Fapu& fapu = *model.declared_fapu;
    for (float unit : {fapu.irisd, fapu.es, fapu.ens, fapu.mns, fapu.mw}) out.put(unit);
  }
  return out.bytes;
}

face::FaceModel parseFaceMesh(std::span<const std::uint8_t> bytes, std::string_view source) {
  Reader in(bytes, source);
  const auto magic = in.array<char>(static_cast<std::uint32_t>(kFaceMeshMagic.size()), "magic");
  if (std::string_view(magic.data(), magic.size()) != kFaceMeshMagic) {
    in.fail("magic", quote(kFaceMeshMagic), quote(std::string_view(magic.data(), magic.size())));
  }
  const auto version = in.get<std::uint32_t>("version");
  if (version != kFaceMeshVersion)
    in.fail("version", std::to_string(kFaceMeshVersion), std::to_string(version));
  face::FaceModel model;
  model.name = in.text("model name");
  const auto meshes = in.get<std::uint32_t>("mesh count");
  for (std::uint32_t m = 0; m < meshes; ++m) {
    const std::string what = "mesh " + std::to_string(m);
    face::SubMesh& mesh = model.meshes.emplace_back();
    mesh.name = in.text(what + " name");
    const auto role = in.get<std::uint8_t>(what + " role");
    if (role >= kRoleCount)
      in.fail(what + " role", "0.." + std::to_string(kRoleCount - 1), std::to_string(role));
    mesh.role = static_cast<face::PartRole>(role);
    const auto flags = in.get<std::uint8_t>(what + " flags");
    if (flags & ~(kHasPivot | kHasNormals | kHasColors))
      in.fail(what + " flags", "bits 0-2 only", std::to_string(flags));
    in.get<std::uint16_t>(what + " padding");
    mesh.base_color = in.get<glm::vec3>(what + " base colour");
    const auto pivot = in.get<glm::vec3>(what + " pivot");
    if (flags & kHasPivot) mesh.pivot = pivot;
    const auto vertices = in.get<std::uint32_t>(what + " vertex count");
    const auto triangles = in.get<std::uint32_t>(what + " triangle count");
    mesh.positions = in.array<glm::vec3>(vertices, what + " positions");
    if (flags & kHasNormals) mesh.normals = in.array<glm::vec3>(vertices, what + " normals");
    if (flags & kHasColors) mesh.colors = in.array<glm::vec3>(vertices, what + " colours");
    mesh.triangles = in.array<glm::uvec3>(triangles, what + " triangles");
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const glm::uvec3& tri = mesh.triangles[t];
      if (tri.x >= vertices || tri.y >= vertices || tri.z >= vertices) {
        in.fail(what + " triangle " + std::to_string(t), "vertices below " + std::to_string(vertices),
                std::to_string(tri.x) + " " + std::to_string(tri.y) + " " + std::to_string(tri.z));
      }
    }
  }
  const auto points = in.get<std::uint32_t>("feature point count");
  for (std::uint32_t p = 0; p < points; ++p) {
    face::FeaturePoint point;
    point.id.group = in.get<std::uint8_t>("feature point group");
    point.id.index = in.get<std::uint8_t>("feature point index");
    in.get<std::uint16_t>("feature point padding");
    point.mesh = in.get<std::uint32_t>("feature point mesh");
    point.vertex = in.get<std::uint32_t>("feature point vertex");
    if (!face::findFdp(point.id)) {
      in.fail("feature point " + std::to_string(p), "an MPEG-4 FDP", point.id.text());
    }
    model.feature_points.push_back(point);
  }
  model.validateFeaturePoints(source);
  if (in.get<std::uint8_t>("declared FAPU flag")) {
    face::Fapu fapu;
    for (float* unit : {&fapu.irisd, &fapu.es, &fapu.ens, &fapu.mns, &fapu.mw})
      *unit = in.get<float>("declared FAPU");
    model.declared_fapu = fapu;
  }
  if (!in.atEnd()) in.fail("end of file", "no more bytes", "more");
  return model;
}

}  // namespace mien::web
