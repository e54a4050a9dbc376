// glTF 2.0 through Debian's tinygltf (shared library; no TINYGLTF_IMPLEMENTATION here).
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "config/error.h"
#include "config/json_input.h"
#include "face/offline/face_loader.h"
#include "face/offline/morph_loader.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readGltf";
// Elements of an accessor whose values are all sparse (no bufferView): it allocates count elements
// that the file does not pay for, so it is bounded.
constexpr std::size_t kMaxSparseOnlyElements = 1u << 22;

static_assert(kMaxGltfJsonNesting == kMaxJsonNesting, "the glTF's JSON is read by config/json_input.h");

// The largest file a glTF's buffer `uri` may name.
constexpr std::uintmax_t kMaxGltfBufferFileBytes = std::uintmax_t{1} << 31;

// tinygltf's file access for the buffers a glTF names: only regular files (a folder, /dev/zero or
// a FIFO would be read without end), at most kMaxGltfBufferFileBytes.
bool gltfFileExists(const std::string& path, void*) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}
bool readGltfBufferFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    if (err) *err += "buffer file " + path + ", expected a regular file but got none";
    return false;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size > kMaxGltfBufferFileBytes) {
    if (err) *err += "buffer file " + path + ", expected at most 2 GiB but got more";
    return false;
  }
  std::ifstream stream(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!stream.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err += "buffer file " + path + ", expected a readable file but got a failed read";
    return false;
  }
  return true;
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
  GltfMorphTargets* morphs = nullptr;  // filled beside model.meshes when given

  [[noreturn]] void fail(const std::string& field, std::string_view expected, std::string_view got) const {
    throw InputError(source + ": " + errorText(kReader, field, expected, got));
  }

  // Reads accessor `index` as `components` floats (or integers) per element, its sparse
  // substitution (glTF 2.0 section 3.6.2.3) applied; an accessor without a bufferView starts as zeros.
  template <typename T>
  std::vector<T> read(int index, int components, const std::string& field) const {
    if (index < 0 || index >= static_cast<int>(gltf.accessors.size())) fail(field, "an accessor index", std::to_string(index));
    const tinygltf::Accessor& accessor = gltf.accessors[index];
    if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type)) != components) {
      fail(field, std::to_string(components) + " components per element", std::to_string(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type))));
    }
    std::vector<T> out;
    if (accessor.bufferView >= 0) {
      out = readView<T>(accessor.bufferView, accessor.byteOffset, accessor.count, accessor.componentType,
                        accessor.normalized, components, 0, field);
    } else if (!accessor.sparse.isSparse) {
      fail(field, "an accessor with a bufferView or sparse values", "neither");
    } else if (accessor.count > kMaxSparseOnlyElements) {
      fail(field, "a sparse-only accessor of at most " + std::to_string(kMaxSparseOnlyElements) + " elements",
           std::to_string(accessor.count));
    } else {
      out.assign(accessor.count * components, T{});
    }
    if (!accessor.sparse.isSparse) return out;
    const auto& sparse = accessor.sparse;
    const std::string sparse_field = field + " sparse";
    if (sparse.count < 1 || static_cast<std::size_t>(sparse.count) > accessor.count)
      fail(sparse_field + ".count", "1.." + std::to_string(accessor.count), std::to_string(sparse.count));
    const auto count = static_cast<std::size_t>(sparse.count);
    if (sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        sparse.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sparse_field + ".indices.componentType", "an unsigned integer type (5121, 5123, 5125)",
           std::to_string(sparse.indices.componentType));
    const auto at =
        readView<std::uint32_t>(sparse.indices.bufferView, sparse.indices.byteOffset, count,
                                sparse.indices.componentType, false, 1, 1, sparse_field + ".indices");
    const auto values =
        readView<T>(sparse.values.bufferView, sparse.values.byteOffset, count, accessor.componentType,
                    accessor.normalized, components, 0, sparse_field + ".values");
    for (std::size_t k = 0; k < count; ++k) {
      if (at[k] >= accessor.count || (k > 0 && at[k] <= at[k - 1]))
        fail(sparse_field + ".indices[" + std::to_string(k) + "]",
             "strictly increasing indices below " + std::to_string(accessor.count), std::to_string(at[k]));
      std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(k * components), components,
                  out.begin() + static_cast<std::ptrdiff_t>(at[k] * components));
    }
    return out;
  }

  // `count` elements of `components` values of `component_type` from bufferView `view_index` at
  // `offset`, strided as the view says (tightly packed when `tight` or the view has no stride).
  template <typename T>
  std::vector<T> readView(int view_index, std::size_t offset, std::size_t count, int component_type,
                          bool normalized, int components, int tight, const std::string& field) const {
    if (view_index < 0 || view_index >= static_cast<int>(gltf.bufferViews.size())) {
      fail(field + " bufferView", "a bufferView index below " + std::to_string(gltf.bufferViews.size()),
           std::to_string(view_index));
    }
    const tinygltf::BufferView& view = gltf.bufferViews[view_index];
    const std::string view_field = "bufferViews[" + std::to_string(view_index) + "]";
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
    const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type));
    // A stride must be a multiple of the component size (glTF 2.0 section 3.6.2.4).
    const int stride = tight || view.byteStride == 0             ? size * components
                       : size > 0 && view.byteStride % size == 0 ? static_cast<int>(view.byteStride)
                                                                 : -1;
    if (stride <= 0 || size <= 0 ||
        !fitsIn(offset, count, static_cast<std::size_t>(stride), static_cast<std::size_t>(size) * components,
                view.byteLength)) {
      fail(field,
           "count " + std::to_string(count) + " elements from byteOffset " + std::to_string(offset) +
               " within the " + std::to_string(view.byteLength) + " bytes of " + view_field,
           "an accessor past the end");
    }
    const std::size_t start = view.byteOffset + offset;
    std::vector<T> out;
    out.reserve(count * components);
    for (std::size_t i = 0; i < count; ++i) {
      const unsigned char* element = buffer.data.data() + start + i * stride;
      for (int c = 0; c < components; ++c) {
        const unsigned char* p = element + c * size;
        double v = 0;
        switch (component_type) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            v = f;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t u;
            std::memcpy(&u, p, 4);
            v = u;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t u;
            std::memcpy(&u, p, 2);
            v = normalized ? u / 65535.0 : u;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t s;
            std::memcpy(&s, p, 2);
            v = normalized ? std::max(s / 32767.0, -1.0) : s;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = normalized ? *p / 255.0 : *p;
            break;
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto s = static_cast<std::int8_t>(*p);
            v = normalized ? std::max(s / 127.0, -1.0) : s;
            break;
          }
          default:
            fail(field, "a float or integer component type", std::to_string(component_type));
        }
        out.push_back(static_cast<T>(v));
      }
    }
    return out;
  }

  // The names of `primitive`'s morph targets: its own extras.targetNames, else its mesh's (the
  // convention of Blender, three.js and Ready Player Me); "" for a target without one.
  std::vector<std::string> targetNames(const tinygltf::Mesh& mesh, int mesh_index,
                                       const tinygltf::Primitive& primitive, const std::string& field) const {
    const bool own = primitive.extras.IsObject() && primitive.extras.Has("targetNames");
    const tinygltf::Value* names = nullptr;
    std::string names_field;
    if (own) {
      names = &primitive.extras.Get("targetNames");
      names_field = field + ".extras.targetNames";
    } else if (mesh.extras.IsObject() && mesh.extras.Has("targetNames")) {
      names = &mesh.extras.Get("targetNames");
      names_field = "meshes[" + std::to_string(mesh_index) + "].extras.targetNames";
    }
    std::vector<std::string> out(primitive.targets.size());
    if (!names) return out;
    if (!names->IsArray()) fail(names_field, "an array of names", "another JSON type");
    if (names->ArrayLen() != primitive.targets.size()) {
      fail(names_field,
           std::to_string(primitive.targets.size()) + " names (one per morph target of " + field + ")",
           std::to_string(names->ArrayLen()));
    }
    for (std::size_t t = 0; t < out.size(); ++t) {
      const tinygltf::Value& name = names->Get(static_cast<int>(t));
      if (!name.IsString())
        fail(names_field + "[" + std::to_string(t) + "]", "a string", "another JSON type");
      out[t] = name.Get<std::string>();
    }
    return out;
  }

  // The morph targets of `primitive` (glTF 2.0 section 3.7.2.2): their POSITION displacements,
  // turned by the node's transform `m`, under the target names gathered so far.
  std::vector<MeshMorphTarget> readTargets(const tinygltf::Mesh& mesh, int mesh_index,
                                           const tinygltf::Primitive& primitive, const std::string& field,
                                           const glm::mat4& m, std::size_t vertices) {
    const std::vector<std::string> names = targetNames(mesh, mesh_index, primitive, field);
    const glm::mat3 turn(m);
    std::vector<MeshMorphTarget> out;
    std::set<std::string> here;
    for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
      const std::string target_field = field + ".targets[" + std::to_string(t) + "]";
      if (names[t].empty()) {
        ++morphs->unnamed;
        continue;
      }
      if (!here.insert(names[t]).second)
        fail(target_field, "a name of its own within the primitive", quote(names[t]) + " again");
      const auto position = primitive.targets[t].find("POSITION");
      if (position == primitive.targets[t].end()) continue;  // normals or tangents only: no motion
      // The count first: a sparse accessor's elements cost the file nothing.
      if (position->second >= 0 && position->second < static_cast<int>(gltf.accessors.size()) &&
          gltf.accessors[position->second].count != vertices) {
        fail(target_field + ".POSITION", std::to_string(vertices) + " elements (as the primitive's POSITION)",
             std::to_string(gltf.accessors[position->second].count));
      }
      const auto xyz = read<float>(position->second, 3, target_field + ".POSITION");
      if (xyz.size() != vertices * 3) {
        fail(target_field + ".POSITION", std::to_string(vertices) + " elements (as the primitive's POSITION)",
             std::to_string(xyz.size() / 3));
      }
      const auto found = std::find(morphs->names.begin(), morphs->names.end(), names[t]);
      MeshMorphTarget target{.target = static_cast<std::uint32_t>(found - morphs->names.begin())};
      if (found == morphs->names.end()) morphs->names.push_back(names[t]);
      for (std::uint32_t i = 0; i < vertices; ++i) {
        const glm::vec3 d = turn * glm::vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) {
          fail(target_field + ".POSITION[" + std::to_string(i) + "]",
               "finite displacements (after the node transforms)", "NaN or infinity");
        }
        if (d != glm::vec3(0.0f)) target.deltas.push_back({i, d});
      }
      out.push_back(std::move(target));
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
        // Vertex colours (glTF 2.0 §3.7.2.1: linear RGB or RGBA, float or normalized integers).
        if (const auto color = primitive.attributes.find("COLOR_0"); color != primitive.attributes.end()) {
          const int colour = color->second;
          const int components = colour >= 0 && colour < static_cast<int>(gltf.accessors.size()) &&
                                         gltf.accessors[colour].type == TINYGLTF_TYPE_VEC4
                                     ? 4
                                     : 3;
          const auto rgb = read<float>(colour, components, field + ".COLOR_0");
          if (rgb.size() != sub.positions.size() * components) {
            fail(field + ".COLOR_0", std::to_string(sub.positions.size()) + " elements (as POSITION)",
                 std::to_string(rgb.size() / components));
          }
          for (std::size_t i = 0; i < sub.positions.size(); ++i) {
            const glm::vec3 c(rgb[i * components], rgb[i * components + 1], rgb[i * components + 2]);
            if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) {
              fail(field + ".COLOR_0[" + std::to_string(i) + "]", "finite colours", "NaN or infinity");
            }
            sub.colors.push_back(glm::clamp(c, 0.0f, 1.0f));
          }
        }
        if (primitive.material >= 0 && primitive.material < static_cast<int>(gltf.materials.size())) {
          const auto& factor = gltf.materials[primitive.material].pbrMetallicRoughness.baseColorFactor;
          if (factor.size() >= 3) sub.base_color = glm::vec3(factor[0], factor[1], factor[2]);
        }
        if (morphs)
          morphs->mesh_targets.push_back(
              readTargets(mesh, node.mesh, primitive, field, m, sub.positions.size()));
        model.meshes.push_back(std::move(sub));
      }
    }
    for (int child : node.children) addNode(child, m, depth + 1);
  }
};

// The file parsed by tinygltf, after the checks tinygltf lacks.
tinygltf::Model loadGltf(const std::filesystem::path& file) {
  const std::string source = file.string();
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(source + ": " + errorText(kReader, what, expected, got));
  };
  std::error_code folder_error;
  if (std::filesystem::is_directory(file, folder_error))
    fail("cannot read file", "a readable glTF file", "a folder");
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
  // mien's JSON reader first, so that what tinygltf's parser would say in its own words (a syntax
  // error, ill-formed UTF-8, a number past a double's range) is said in mien's, with a repeated key
  // and nesting deeper than kMaxGltfJsonNesting (tinygltf converts `extras` recursively).
  // (A .glb without a GLB header is left to tinygltf, which says so.)
  if (!binary || json.data() != bytes.data()) JsonInput{source, kReader}.parse(json);
  tinygltf::TinyGLTF io;
  io.SetFsCallbacks(
      {&gltfFileExists, &tinygltf::ExpandFilePath, &readGltfBufferFile, &tinygltf::WriteWholeFile, nullptr});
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
  return gltf;
}

FaceModel readGltfModel(const std::filesystem::path& file, GltfMorphTargets* morphs) {
  const tinygltf::Model gltf = loadGltf(file);
  const std::string source = file.string();
  Reader reader{gltf, source, {}, {}, morphs};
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

}  // namespace

FaceModel readGltf(const std::filesystem::path& file) {
  return readGltfModel(file, nullptr);
}

FaceModel readGltf(const std::filesystem::path& file, GltfMorphTargets& morphs) {
  morphs = {};
  return readGltfModel(file, &morphs);
}

GltfWeightsTrack readGltfWeightsAnimation(const std::filesystem::path& file) {
  const tinygltf::Model gltf = loadGltf(file);
  const Reader reader{gltf, file.string(), {}};
  for (std::size_t a = 0; a < gltf.animations.size(); ++a) {
    const tinygltf::Animation& animation = gltf.animations[a];
    for (std::size_t c = 0; c < animation.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      if (channel.target_path != "weights") continue;
      const std::string field = "animations[" + std::to_string(a) + "].channels[" + std::to_string(c) + "]";
      if (channel.target_node < 0 || channel.target_node >= static_cast<int>(gltf.nodes.size()) ||
          gltf.nodes[channel.target_node].mesh < 0 ||
          gltf.nodes[channel.target_node].mesh >= static_cast<int>(gltf.meshes.size())) {
        reader.fail(field + ".target.node", "a node with a mesh", std::to_string(channel.target_node));
      }
      const int mesh_index = gltf.nodes[channel.target_node].mesh;
      const tinygltf::Mesh& mesh = gltf.meshes[mesh_index];
      if (mesh.primitives.empty())
        reader.fail("meshes[" + std::to_string(mesh_index) + "]", "a primitive", "none");
      GltfWeightsTrack track;
      track.names = reader.targetNames(mesh, mesh_index, mesh.primitives[0],
                                       "meshes[" + std::to_string(mesh_index) + "].primitives[0]");
      if (channel.sampler < 0 || channel.sampler >= static_cast<int>(animation.samplers.size()))
        reader.fail(field + ".sampler", "a sampler index below " + std::to_string(animation.samplers.size()),
                    std::to_string(channel.sampler));
      const tinygltf::AnimationSampler& sampler = animation.samplers[channel.sampler];
      const std::string sampler_field =
          "animations[" + std::to_string(a) + "].samplers[" + std::to_string(channel.sampler) + "]";
      const bool cubic = sampler.interpolation == "CUBICSPLINE";
      if (sampler.interpolation == "LINEAR")
        track.interpolation = GltfWeightsTrack::Interpolation::kLinear;
      else if (sampler.interpolation == "STEP")
        track.interpolation = GltfWeightsTrack::Interpolation::kStep;
      else if (cubic)
        track.interpolation = GltfWeightsTrack::Interpolation::kLinear;  // through its values
      else
        reader.fail(sampler_field + ".interpolation", "LINEAR, STEP or CUBICSPLINE",
                    quote(sampler.interpolation));
      const auto times = reader.read<float>(sampler.input, 1, sampler_field + ".input");
      if (times.empty()) reader.fail(sampler_field + ".input", "at least one key time", "none");
      for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]) || times[k] < 0 || (k > 0 && times[k] <= times[k - 1]))
          reader.fail(sampler_field + ".input[" + std::to_string(k) + "]",
                      "finite, non-negative, strictly increasing seconds", numberText(times[k]));
      }
      const auto values = reader.read<float>(sampler.output, 1, sampler_field + ".output");
      const std::size_t per_key = track.names.size() * (cubic ? 3 : 1);
      if (per_key == 0 || values.size() != times.size() * per_key)
        reader.fail(sampler_field + ".output",
                    std::to_string(times.size() * per_key) + " values (" + std::to_string(times.size()) +
                        " keys x " + std::to_string(track.names.size()) + " morph targets" +
                        (cubic ? " x 3" : "") + ")",
                    std::to_string(values.size()));
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (!std::isfinite(values[k]))
          reader.fail(sampler_field + ".output[" + std::to_string(k) + "]", "a finite weight",
                      "NaN or infinity");
      }
      track.times.assign(times.begin(), times.end());
      track.weights.reserve(times.size() * track.names.size());
      for (std::size_t k = 0; k < times.size(); ++k) {
        // A cubic spline key is (in-tangent, value, out-tangent): its value is the middle third.
        const std::size_t from = k * per_key + (cubic ? track.names.size() : 0);
        track.weights.insert(track.weights.end(), values.begin() + static_cast<std::ptrdiff_t>(from),
                             values.begin() + static_cast<std::ptrdiff_t>(from + track.names.size()));
      }
      return track;
    }
  }
  reader.fail("animations", "an animation channel of morph target weights (target.path \"weights\")", "none");
}

void GltfWeightsTrack::sample(double seconds, std::span<float> out) const {
  const std::size_t n = names.size();
  if (out.size() != n || times.empty()) return;
  const auto after = std::upper_bound(times.begin(), times.end(), seconds);
  if (after == times.begin() || after == times.end()) {
    const std::size_t k = after == times.begin() ? 0 : times.size() - 1;
    std::copy_n(weights.begin() + static_cast<std::ptrdiff_t>(k * n), n, out.begin());
    return;
  }
  const std::size_t k1 = static_cast<std::size_t>(after - times.begin()), k0 = k1 - 1;
  const double u =
      interpolation == Interpolation::kStep ? 0.0 : (seconds - times[k0]) / (times[k1] - times[k0]);
  for (std::size_t t = 0; t < n; ++t) {
    const float a = weights[k0 * n + t], b = weights[k1 * n + t];
    out[t] = static_cast<float>(a + (b - a) * u);
  }
}

}  // namespace mien::face::offline
