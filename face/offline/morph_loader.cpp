#include "face/offline/morph_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

#include "config/error.h"
#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/mesh_check.h"

namespace mien::face::offline {
namespace {

constexpr std::string_view kWriter = "face::offline::writeMorphGltf";

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Ready Player Me's (and TalkingHead's) spellings of Oculus's ih, oh, ou.
std::string_view readyPlayerMeViseme(std::string_view oculus) {
  if (oculus == "ih") return "viseme_I";
  if (oculus == "oh") return "viseme_O";
  if (oculus == "ou") return "viseme_U";
  return {};
}

bool isArkitOrOculus(std::string_view name) {
  if (std::find(kArkitBlendshapeNames.begin(), kArkitBlendshapeNames.end(), name) !=
      kArkitBlendshapeNames.end())
    return true;
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) {
    if (name == oculusTargetName(v) || name == readyPlayerMeViseme(kOculusVisemeNames[v])) return true;
  }
  return false;
}

}  // namespace

std::string oculusTargetName(std::size_t index) {
  return "viseme_" + std::string(kOculusVisemeNames[index]);
}

MorphBinding bindArkitBlendshapes(const MorphFace& face) {
  return MorphBinding(face, kArkitBlendshapeNames);
}

MorphBinding bindOculusVisemes(const MorphFace& face) {
  std::vector<std::string> names;
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) {
    const std::string_view alias = readyPlayerMeViseme(kOculusVisemeNames[v]);
    names.push_back(face.findTarget(oculusTargetName(v)) < 0 && !alias.empty() && face.findTarget(alias) >= 0
                        ? std::string(alias)
                        : oculusTargetName(v));
  }
  return MorphBinding(face, names);
}

std::shared_ptr<const MorphFace> loadMorphFace(const std::string& spec, std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  std::vector<std::string>& out = warnings ? *warnings : local;
  const std::filesystem::path file(spec);
  const std::string extension = lower(file.extension().string());
  std::error_code error;
  if ((extension != ".gltf" && extension != ".glb") || !std::filesystem::is_regular_file(file, error))
    return nullptr;
  std::filesystem::path sidecar = file;
  sidecar.replace_extension(".fdp.json");
  if (std::filesystem::exists(sidecar, error)) return nullptr;
  GltfMorphTargets morphs;
  FaceModel model = readGltf(file, morphs);
  if (morphs.names.empty()) return nullptr;
  // The finishing steps of loadFaceModel a face without feature points needs.
  std::vector<std::string> mesh_warnings;
  for (SubMesh& mesh : model.meshes) {
    mesh.role = guessRole(mesh.name).value_or(PartRole::kSkin);
    checkMesh(mesh, spec, mesh_warnings);
    mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  }
  auto face =
      std::make_shared<const MorphFace>(std::move(model), morphs.names, std::move(morphs.mesh_targets), spec);

  const MorphBinding arkit = bindArkitBlendshapes(*face), oculus = bindOculusVisemes(*face);
  if (arkit.bound() > 0 && !arkit.missing().empty()) {
    out.push_back(spec + ": no morph target " + joinNames(arkit.missing()) + " (" +
                  std::to_string(arkit.missing().size()) + " of ARKit's 52): their weights do nothing");
  }
  if (oculus.bound() > 0 && !oculus.missing().empty()) {
    out.push_back(spec + ": no morph target " + joinNames(oculus.missing()) + " (" +
                  std::to_string(oculus.missing().size()) +
                  " of Oculus's 15 visemes): their weights do nothing");
  }
  if (arkit.bound() == 0 && oculus.bound() == 0) {
    out.push_back(
        spec +
        ": no morph target is named after an ARKit blendshape or an Oculus viseme (viseme_*): the face "
        "does not move");
  }
  std::vector<std::string> other;
  for (const std::string& name : face->targetNames()) {
    if (!isArkitOrOculus(name)) other.push_back(name);
  }
  if (!other.empty())
    out.push_back(spec + ": morph target " + joinNames(other) +
                  " is neither an ARKit blendshape nor an Oculus viseme: not driven");
  if (morphs.unnamed > 0)
    out.push_back(spec + ": " + std::to_string(morphs.unnamed) +
                  " morph target(s) without a name in extras.targetNames: skipped");
  out.insert(out.end(), mesh_warnings.begin(), mesh_warnings.end());
  return face;
}

MorphFace poseArkitTargets(const FaceModel& model, const InfluenceTable& table, const ArkitFapRows& rows) {
  FaceDeformer deformer(model, table);
  std::vector<std::string> names(kArkitBlendshapeNames.begin(), kArkitBlendshapeNames.end());
  std::vector<std::vector<MeshMorphTarget>> targets(model.meshes.size());
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    deformer.apply(rows[b]);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      const auto posed = deformer.positions(m);
      MeshMorphTarget target{.target = static_cast<std::uint32_t>(b)};
      for (std::uint32_t v = 0; v < posed.size(); ++v) {
        const glm::vec3 d = posed[v] - model.meshes[m].positions[v];
        if (d != glm::vec3(0.0f)) target.deltas.push_back({v, d});
      }
      targets[m].push_back(std::move(target));
    }
  }
  return MorphFace(model, std::move(names), std::move(targets), model.name);
}

namespace {

// Appends `bytes` to the buffer (4-byte aligned, as accessors of floats need) and a bufferView on
// them; returns the view's index.
int addView(tinygltf::Model& gltf, const void* bytes, std::size_t size, int target) {
  std::vector<unsigned char>& data = gltf.buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  data.insert(data.end(), static_cast<const unsigned char*>(bytes),
              static_cast<const unsigned char*>(bytes) + size);
  gltf.bufferViews.push_back(view);
  return static_cast<int>(gltf.bufferViews.size() - 1);
}

int addAccessor(tinygltf::Model& gltf, const void* bytes, std::size_t count, int type, int component,
                int target, bool bounds) {
  const std::size_t components = static_cast<std::size_t>(tinygltf::GetNumComponentsInType(type));
  const std::size_t size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(component));
  tinygltf::Accessor accessor;
  accessor.bufferView = addView(gltf, bytes, count * components * size, target);
  accessor.componentType = component;
  accessor.count = count;
  accessor.type = type;
  if (bounds && component == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    // glTF 2.0 §3.6.2.5: POSITION accessors (and animation inputs) must give min and max.
    const auto* values = static_cast<const float*>(bytes);
    accessor.minValues.assign(components, count > 0 ? std::numeric_limits<double>::max() : 0.0);
    accessor.maxValues.assign(components, count > 0 ? std::numeric_limits<double>::lowest() : 0.0);
    for (std::size_t i = 0; i < count; ++i) {
      for (std::size_t c = 0; c < components; ++c) {
        accessor.minValues[c] = std::min<double>(accessor.minValues[c], values[i * components + c]);
        accessor.maxValues[c] = std::max<double>(accessor.maxValues[c], values[i * components + c]);
      }
    }
  }
  gltf.accessors.push_back(accessor);
  return static_cast<int>(gltf.accessors.size() - 1);
}

// A VEC3 float accessor of `count` elements, zero but for `deltas` (glTF 2.0 §3.6.2.3: no
// bufferView, sparse indices and values), with its min and max.
int addSparseAccessor(tinygltf::Model& gltf, const std::vector<MorphDelta>& deltas, std::size_t count) {
  std::vector<std::uint32_t> indices;
  std::vector<glm::vec3> values;
  for (const MorphDelta& d : deltas) {
    indices.push_back(d.vertex);
    values.push_back(d.offset);
  }
  tinygltf::Accessor accessor;
  accessor.bufferView = -1;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.count = count;
  accessor.type = TINYGLTF_TYPE_VEC3;
  accessor.minValues.assign(3, 0.0);  // the elements not listed are zero
  accessor.maxValues.assign(3, 0.0);
  for (const glm::vec3& v : values) {
    for (int c = 0; c < 3; ++c) {
      accessor.minValues[c] = std::min<double>(accessor.minValues[c], v[c]);
      accessor.maxValues[c] = std::max<double>(accessor.maxValues[c], v[c]);
    }
  }
  accessor.sparse.isSparse = true;
  accessor.sparse.count = static_cast<int>(indices.size());
  accessor.sparse.indices.bufferView = addView(gltf, indices.data(), indices.size() * 4, 0);
  accessor.sparse.indices.byteOffset = 0;
  accessor.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  accessor.sparse.values.bufferView = addView(gltf, values.data(), values.size() * 12, 0);
  accessor.sparse.values.byteOffset = 0;
  gltf.accessors.push_back(accessor);
  return static_cast<int>(gltf.accessors.size() - 1);
}

}  // namespace

void writeMorphGltf(const std::filesystem::path& file, const MorphFace& face,
                    const MorphAnimation* animation) {
  const std::size_t targets = face.targetCount();
  if (animation) {
    if (!(std::isfinite(animation->fps) && animation->fps > 0))
      throw InputError(errorText(kWriter, "animation fps", "a positive number", numberText(animation->fps)));
    if (targets == 0 || animation->weights.empty() || animation->weights.size() % targets != 0)
      throw InputError(errorText(kWriter, "animation weights",
                                 "one or more frames of " + std::to_string(targets) + " weights",
                                 std::to_string(animation->weights.size()) + " weights"));
  }
  tinygltf::Model gltf;
  gltf.asset.version = "2.0";
  gltf.asset.generator = "mien";
  gltf.buffers.emplace_back();
  std::vector<tinygltf::Value> names;
  for (const std::string& name : face.targetNames()) names.emplace_back(name);
  tinygltf::Scene scene;
  std::vector<int> animated;  // nodes whose mesh has the targets
  std::vector<glm::vec3> dense;
  for (std::size_t m = 0; m < face.model().meshes.size(); ++m) {
    const SubMesh& sub = face.model().meshes[m];
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes["POSITION"] =
        addAccessor(gltf, sub.positions.data(), sub.positions.size(), TINYGLTF_TYPE_VEC3,
                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    const std::vector<glm::vec3> normals = sub.normals.size() == sub.positions.size()
                                               ? sub.normals
                                               : computeNormals(sub.positions, sub.triangles);
    primitive.attributes["NORMAL"] =
        addAccessor(gltf, normals.data(), normals.size(), TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                    TINYGLTF_TARGET_ARRAY_BUFFER, false);
    if (sub.colors.size() == sub.positions.size())
      primitive.attributes["COLOR_0"] =
          addAccessor(gltf, sub.colors.data(), sub.colors.size(), TINYGLTF_TYPE_VEC3,
                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    primitive.indices =
        addAccessor(gltf, sub.triangles.data(), sub.triangles.size() * 3, TINYGLTF_TYPE_SCALAR,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false);
    tinygltf::Mesh mesh;
    mesh.name = sub.name;
    // A sub-mesh that some target moves gets every target (so that one sampler of all the weights
    // drives each such node), zeros where it does not move; the others get none.
    std::vector<const MeshMorphTarget*> by_target(targets, nullptr);
    bool moves = false;
    for (const MeshMorphTarget& target : face.meshTargets(m)) {
      by_target[target.target] = &target;
      moves = moves || !target.deltas.empty();
    }
    for (std::size_t t = 0; moves && t < targets; ++t) {
      const std::vector<MorphDelta> none{{0, glm::vec3(0.0f)}};  // a sparse accessor lists at least one
      const std::vector<MorphDelta>& deltas =
          by_target[t] && !by_target[t]->deltas.empty() ? by_target[t]->deltas : none;
      int accessor = 0;
      if (deltas.size() * 2 > sub.positions.size()) {
        dense.assign(sub.positions.size(), glm::vec3(0.0f));
        for (const MorphDelta& d : deltas) dense[d.vertex] = d.offset;
        accessor = addAccessor(gltf, dense.data(), dense.size(), TINYGLTF_TYPE_VEC3,
                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      } else {
        accessor = addSparseAccessor(gltf, deltas, sub.positions.size());
      }
      primitive.targets.push_back({{"POSITION", accessor}});
    }
    if (moves) {
      mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
      mesh.weights.assign(targets, 0.0);
    }
    tinygltf::Material material;
    material.name = sub.name;
    material.pbrMetallicRoughness.baseColorFactor = {sub.base_color.r, sub.base_color.g, sub.base_color.b,
                                                     1.0};
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.6;
    gltf.materials.push_back(material);
    primitive.material = static_cast<int>(gltf.materials.size() - 1);
    mesh.primitives.push_back(primitive);
    gltf.meshes.push_back(mesh);
    tinygltf::Node node;
    node.mesh = static_cast<int>(gltf.meshes.size() - 1);
    node.name = sub.name;
    gltf.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(gltf.nodes.size() - 1));
    if (moves) animated.push_back(scene.nodes.back());
  }
  scene.name = face.model().name;
  gltf.scenes.push_back(scene);
  gltf.defaultScene = 0;
  if (animation && !animated.empty()) {
    const std::size_t frames = animation->weights.size() / targets;
    std::vector<float> times(frames);
    for (std::size_t k = 0; k < frames; ++k)
      times[k] = static_cast<float>(static_cast<double>(k) / animation->fps);
    tinygltf::AnimationSampler sampler;
    sampler.input =
        addAccessor(gltf, times.data(), frames, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0, true);
    sampler.output = addAccessor(gltf, animation->weights.data(), animation->weights.size(),
                                 TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0, false);
    sampler.interpolation = "LINEAR";
    tinygltf::Animation clip;
    clip.name = "mien";
    clip.samplers.push_back(sampler);
    for (int node : animated) {
      tinygltf::AnimationChannel channel;
      channel.sampler = 0;
      channel.target_node = node;
      channel.target_path = "weights";
      clip.channels.push_back(channel);
    }
    gltf.animations.push_back(clip);
  }
  gltf.buffers[0].data.resize((gltf.buffers[0].data.size() + 3) / 4 * 4);
  tinygltf::TinyGLTF io;
  if (!io.WriteGltfSceneToFile(&gltf, file.string(), /*embedImages=*/true, /*embedBuffers=*/true,
                               /*prettyPrint=*/false, /*writeBinary=*/true)) {
    throw RuntimeError(errorText(kWriter, "cannot write " + file.string(), "a writable path", "an error"));
  }
}

}  // namespace mien::face::offline
