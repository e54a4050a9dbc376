// glTF 2.0 through Debian's tinygltf (shared library; no TINYGLTF_IMPLEMENTATION here).
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "config/error.h"
#include "face/offline/face_loader.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readGltf";

// The deepest nesting of JSON arrays and objects in `json` (strings skipped), or kMaxGltfJsonNesting + 1
// as soon as it is deeper: tinygltf converts `extras` and `extensions` recursively.
int jsonNesting(std::string_view json) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxGltfJsonNesting) break;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::uint32_t littleEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int k = 3; k >= 0; --k) value = value << 8 | static_cast<unsigned char>(bytes[at + k]);
  return value;
}

// True when `count` elements of `element` bytes, `stride` bytes apart from `offset`, end within
// `length` bytes; without overflow for any count and offset.
bool fitsIn(std::size_t offset, std::size_t count, std::size_t stride, std::size_t element,
            std::size_t length) {
  if (offset > length) return false;
  if (count == 0) return true;
  if (element > length - offset) return false;
  return count - 1 <= (length - offset - element) / stride;
}

bool finite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(static_cast<float>(v))) return false;
  }
  return true;
}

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
  std::set<int> visited;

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
    if (accessor.bufferView >= static_cast<int>(gltf.bufferViews.size())) {
      fail(field + " bufferView", "a bufferView index below " + std::to_string(gltf.bufferViews.size()),
           std::to_string(accessor.bufferView));
    }
    const tinygltf::BufferView& view = gltf.bufferViews[accessor.bufferView];
    const std::string view_field = "bufferViews[" + std::to_string(accessor.bufferView) + "]";
    if (view.buffer < 0 || view.buffer >= static_cast<int>(gltf.buffers.size())) {
      fail(view_field + ".buffer", "a buffer index below " + std::to_string(gltf.buffers.size()),
           std::to_string(view.buffer));
    }
    const tinygltf::Buffer& buffer = gltf.buffers[view.buffer];
    if (!fitsIn(view.byteOffset, 1, 1, view.byteLength, buffer.data.size())) {
      fail(
          view_field,
          "byteOffset + byteLength within the " + std::to_string(buffer.data.size()) + " bytes of its buffer",
          std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength));
    }
    const int stride = accessor.ByteStride(view);
    const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
    if (stride <= 0 || size <= 0 ||
        !fitsIn(accessor.byteOffset, accessor.count, static_cast<std::size_t>(stride),
                static_cast<std::size_t>(size) * components, view.byteLength)) {
      fail(field,
           "count " + std::to_string(accessor.count) + " elements from byteOffset " +
               std::to_string(accessor.byteOffset) + " within the " + std::to_string(view.byteLength) +
               " bytes of " + view_field,
           "an accessor past the end");
    }
    const std::size_t start = view.byteOffset + accessor.byteOffset;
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
    // glTF 2.0 section 3.5.3: the node hierarchy is a set of disjoint strict trees.
    if (!visited.insert(index).second)
      fail("nodes", "a node tree (each node with one parent)",
           "node " + std::to_string(index) + " reached twice");
    const tinygltf::Node& node = gltf.nodes[index];
    const std::string node_field = "nodes[" + std::to_string(index) + "]";
    for (const auto& [name, values] : {std::pair{"matrix", &node.matrix},
                                       {"translation", &node.translation},
                                       {"rotation", &node.rotation},
                                       {"scale", &node.scale}}) {
      if (!finite(*values))
        fail(node_field + "." + name, "finite single-precision numbers",
             "a number beyond 3.4e38, NaN or infinity");
    }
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
        for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) {
          const glm::vec3 p = m * glm::vec4(xyz[i], xyz[i + 1], xyz[i + 2], 1);
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            fail(field + ".POSITION[" + std::to_string(i / 3) + "]",
                 "finite coordinates (after the node transforms)", "NaN or infinity");
          }
          sub.positions.push_back(p);
        }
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
  const std::string source = file.string();
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(source + ": " + errorText(kReader, what, expected, got));
  };
  std::ifstream stream(file, std::ios::binary);
  if (!stream) fail("cannot read file", "a readable glTF file", "no such file");
  const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  const bool binary = file.extension() == ".glb" || file.extension() == ".GLB";
  // The GLB header (glTF 2.0 section 4.4), checked before tinygltf reads it (which rejects a file too
  // short for one, or without the magic).
  std::string_view json = bytes;
  if (binary && bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    if (const std::uint32_t version = littleEndian32(bytes, 4); version != 2) {
      fail("GLB header version", "2", std::to_string(version));
    }
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
      fail("GLB size", "under 4 GiB", std::to_string(bytes.size()) + " bytes");
    const std::uint32_t json_length = littleEndian32(bytes, 12);
    if (json_length > bytes.size() - 20) {
      fail("GLB JSON chunk length",
           "at most the " + std::to_string(bytes.size() - 20) + " bytes after the header",
           std::to_string(json_length));
    }
    json = std::string_view(bytes).substr(20, json_length);
  }
  if (jsonNesting(json) > kMaxGltfJsonNesting) {
    fail("JSON nesting", "arrays and objects at most " + std::to_string(kMaxGltfJsonNesting) + " deep",
         "deeper");
  }
  tinygltf::TinyGLTF io;
  // Images are not needed for the rig; never fail a load on one (KTX2, WebP ...).
  io.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                       void*) { return true; },
                    nullptr);
  tinygltf::Model gltf;
  std::string error, warning;
  const std::string base_dir = file.parent_path().string();
  const bool ok = binary ? io.LoadBinaryFromMemory(&gltf, &error, &warning,
                                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                                   static_cast<unsigned int>(bytes.size()), base_dir)
                         : io.LoadASCIIFromString(&gltf, &error, &warning, bytes.data(),
                                                  static_cast<unsigned int>(bytes.size()), base_dir);
  if (!ok) fail("glTF", "a valid glTF 2.0 file", error.empty() ? "an error" : error);
  Reader reader{gltf, source, {}};
  reader.model.name = file.stem().string();
  if (gltf.defaultScene >= static_cast<int>(gltf.scenes.size())) {
    reader.fail("scene", "a scene index below " + std::to_string(gltf.scenes.size()),
                std::to_string(gltf.defaultScene));
  }
  const int scene = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
  if (!gltf.scenes.empty()) {
    for (int node : gltf.scenes[scene].nodes) reader.addNode(node, glm::mat4(1), 0);
  } else {
    // No scene: every node that is no other node's child is a root.
    std::set<int> children;
    for (const tinygltf::Node& node : gltf.nodes) children.insert(node.children.begin(), node.children.end());
    for (std::size_t n = 0; n < gltf.nodes.size(); ++n) {
      if (!children.contains(static_cast<int>(n))) reader.addNode(static_cast<int>(n), glm::mat4(1), 0);
    }
  }
  if (reader.model.meshes.empty()) reader.fail("meshes", "at least one triangle mesh", "none");
  return std::move(reader.model);
}

}  // namespace mien::face::offline
