// glTF 2.0 through Debian's tinygltf (shared library; no TINYGLTF_IMPLEMENTATION here).
#include <tiny_gltf.h>

#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "config/error.h"
#include "face/offline/face_loader.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readGltf";

glm::mat4 nodeMatrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(node.matrix[i]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3) m = glm::translate(m, glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    m *= glm::mat4_cast(glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                                  static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2])));
  }
  if (node.scale.size() == 3) m = glm::scale(m, glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

struct Reader {
  const tinygltf::Model& gltf;
  const std::string source;
  FaceModel model;

  [[noreturn]] void fail(const std::string& field, std::string_view expected, std::string_view got) const {
    throw InputError(source + ": " + errorText(kReader, field, expected, got));
  }

  // Reads accessor `index` as `components` floats (or integers) per element.
  template <typename T>
  std::vector<T> read(int index, int components, const std::string& field) const {
    if (index < 0 || index >= static_cast<int>(gltf.accessors.size())) fail(field, "an accessor index", std::to_string(index));
    const tinygltf::Accessor& accessor = gltf.accessors[index];
    if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type)) != components) {
      fail(field, std::to_string(components) + " components per element", std::to_string(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type))));
    }
    if (accessor.bufferView < 0) fail(field, "an accessor with a bufferView (sparse-only accessors are not supported)", "none");
    const tinygltf::BufferView& view = gltf.bufferViews.at(accessor.bufferView);
    const tinygltf::Buffer& buffer = gltf.buffers.at(view.buffer);
    const int stride = accessor.ByteStride(view);
    const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
    const std::size_t start = view.byteOffset + accessor.byteOffset;
    if (stride <= 0 || size <= 0 || start + (accessor.count ? (accessor.count - 1) * stride + size * components : 0) > buffer.data.size()) {
      fail(field, "data inside its buffer", "an accessor past the end");
    }
    std::vector<T> out;
    out.reserve(accessor.count * components);
    for (std::size_t i = 0; i < accessor.count; ++i) {
      const unsigned char* element = buffer.data.data() + start + i * stride;
      for (int c = 0; c < components; ++c) {
        const unsigned char* p = element + c * size;
        double v = 0;
        switch (accessor.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); v = f; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p, 4); v = u; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t u; std::memcpy(&u, p, 2); v = accessor.normalized ? u / 65535.0 : u; break; }
          case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, p, 2); v = accessor.normalized ? std::max(s / 32767.0, -1.0) : s; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = accessor.normalized ? *p / 255.0 : *p; break;
          case TINYGLTF_COMPONENT_TYPE_BYTE: { const auto s = static_cast<std::int8_t>(*p); v = accessor.normalized ? std::max(s / 127.0, -1.0) : s; break; }
          default: fail(field, "a float or integer component type", std::to_string(accessor.componentType));
        }
        out.push_back(static_cast<T>(v));
      }
    }
    return out;
  }

  void addNode(int index, const glm::mat4& parent, int depth) {
    if (index < 0 || index >= static_cast<int>(gltf.nodes.size()) || depth > 64) fail("nodes", "a node tree", "a bad node index or a cycle");
    const tinygltf::Node& node = gltf.nodes[index];
    const glm::mat4 m = parent * nodeMatrix(node);
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(gltf.meshes.size())) fail("node " + std::to_string(index) + " mesh", "a mesh index", std::to_string(node.mesh));
      const tinygltf::Mesh& mesh = gltf.meshes[node.mesh];
      const std::string base = !node.name.empty() ? node.name : !mesh.name.empty() ? mesh.name : "mesh" + std::to_string(node.mesh);
      for (std::size_t k = 0; k < mesh.primitives.size(); ++k) {
        const tinygltf::Primitive& primitive = mesh.primitives[k];
        const std::string field = "meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(k) + "]";
        if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) continue;  // points, lines: not a surface
        const auto position = primitive.attributes.find("POSITION");
        if (position == primitive.attributes.end()) fail(field, "a POSITION attribute", "none");
        SubMesh sub{.name = mesh.primitives.size() > 1 ? base + "_" + std::to_string(k) : base};
        const auto xyz = read<float>(position->second, 3, field + ".POSITION");
        for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) sub.positions.emplace_back(m * glm::vec4(xyz[i], xyz[i + 1], xyz[i + 2], 1));
        std::vector<std::uint32_t> indices;
        if (primitive.indices >= 0) {
          indices = read<std::uint32_t>(primitive.indices, 1, field + ".indices");
        } else {
          for (std::uint32_t i = 0; i < sub.positions.size(); ++i) indices.push_back(i);
        }
        if (indices.size() % 3 != 0) fail(field + ".indices", "a multiple of 3", std::to_string(indices.size()));
        for (std::size_t i = 0; i < indices.size(); i += 3) {
          for (int c = 0; c < 3; ++c) {
            if (indices[i + c] >= sub.positions.size()) {
              fail(field + ".indices", "indices below " + std::to_string(sub.positions.size()), std::to_string(indices[i + c]));
            }
          }
          sub.triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
        }
        // A mirroring transform turns the winding inside out.
        if (glm::determinant(glm::mat3(m)) < 0) {
          for (glm::uvec3& t : sub.triangles) std::swap(t.y, t.z);
        }
        if (primitive.material >= 0 && primitive.material < static_cast<int>(gltf.materials.size())) {
          const auto& factor = gltf.materials[primitive.material].pbrMetallicRoughness.baseColorFactor;
          if (factor.size() >= 3) sub.base_color = glm::vec3(factor[0], factor[1], factor[2]);
        }
        model.meshes.push_back(std::move(sub));
      }
    }
    for (int child : node.children) addNode(child, m, depth + 1);
  }
};

}  // namespace

FaceModel readGltf(const std::filesystem::path& file) {
  tinygltf::TinyGLTF io;
  // Images are not needed for the rig; never fail a load on one (KTX2, WebP ...).
  io.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                       void*) { return true; },
                    nullptr);
  tinygltf::Model gltf;
  std::string error, warning;
  const bool binary = file.extension() == ".glb" || file.extension() == ".GLB";
  const bool ok = binary ? io.LoadBinaryFromFile(&gltf, &error, &warning, file.string())
                         : io.LoadASCIIFromFile(&gltf, &error, &warning, file.string());
  if (!ok) {
    throw InputError(file.string() + ": " + errorText(kReader, "glTF", "a valid glTF 2.0 file", error.empty() ? "an error" : error));
  }
  Reader reader{gltf, file.string(), {}};
  reader.model.name = file.stem().string();
  const int scene = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
  if (!gltf.scenes.empty() && scene < static_cast<int>(gltf.scenes.size())) {
    for (int node : gltf.scenes[scene].nodes) reader.addNode(node, glm::mat4(1), 0);
  } else {
    for (std::size_t n = 0; n < gltf.nodes.size(); ++n) reader.addNode(static_cast<int>(n), glm::mat4(1), 0);
  }
  if (reader.model.meshes.empty()) reader.fail("meshes", "at least one triangle mesh", "none");
  return std::move(reader.model);
}

}  // namespace mien::face::offline
