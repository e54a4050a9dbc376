#include "face/offline/face_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "config/json_input.h"
#include "face/offline/ict_head.h"
#include "face/offline/mesh_check.h"
#include "face/offline/procedural_head.h"

namespace mien::face::offline {
namespace {

constexpr const char* kSidecarReader = "face::offline::applyFdpSidecar";

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool contains(const std::string& text, std::initializer_list<const char*> words) {
  return std::any_of(words.begin(), words.end(),
                     [&](const char* w) { return text.find(w) != std::string::npos; });
}

[[noreturn]] void sidecarError(const std::filesystem::path& sidecar, const std::string& field,
                               std::string_view expected, std::string_view got) {
  throw InputError(sidecar.string() + ": " + errorText(kSidecarReader, "field " + field, expected, got));
}

// Assigns roles: explicit ones were set by the reader or the sidecar (`fixed`), the rest guessed.
void assignRoles(FaceModel& model, const std::vector<bool>& fixed, std::vector<std::string>& warnings,
                 const std::string& source) {
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    SubMesh& mesh = model.meshes[m];
    if (fixed[m]) continue;
    mesh.role = guessRole(mesh.name).value_or(PartRole::kSkin);
    if (mesh.role == PartRole::kLeftEye || mesh.role == PartRole::kRightEye) {
      // The name may not say which side, or say the viewer's: the centre decides (+x = face's left).
      glm::vec3 centre(0.0f);
      for (const glm::vec3& p : mesh.positions) centre += p;
      if (!mesh.positions.empty()) centre /= static_cast<float>(mesh.positions.size());
      const PartRole by_side = centre.x >= 0 ? PartRole::kLeftEye : PartRole::kRightEye;
      const std::string name = lower(mesh.name);
      const bool named = contains(name, {"left", "right"});
      if (named && by_side != mesh.role) {
        warnings.push_back(source + ": mesh " + mesh.name + " is named " + std::string(roleName(mesh.role)) +
                           " but lies at x " + (centre.x >= 0 ? ">= 0" : "< 0") + ", the face's " +
                           (centre.x >= 0 ? "left" : "right") + ": taken as " +
                           std::string(roleName(by_side)));
      }
      mesh.role = by_side;
    }
  }
}

// MPEG-4 needs 9.15 (the base of the nose) for ENS0 and MNS0, but Xface does not (it stores FAPU),
// so Xface faces such as Song lack it. It is found as the subnasale: of the midline vertices between
// the nose tip 9.3 and the upper lip (8.1, else 2.2), the one deepest below the chord joining them,
// i.e. where the underside of the nose turns into the upper lip.
void placeSubnasale(FaceModel& model, const std::string& source, std::vector<std::string>& warnings) {
  if (model.find({9, 15})) return;
  const FeaturePoint* tip = model.find({9, 3});
  const FeaturePoint* lip = model.find({8, 1}) ? model.find({8, 1}) : model.find({2, 2});
  if (!tip || !lip || tip->mesh != lip->mesh) return;
  const SubMesh& mesh = model.meshes[tip->mesh];
  const glm::vec3 a = mesh.positions[tip->vertex], b = mesh.positions[lip->vertex];
  const float span = a.y - b.y;
  if (!(span > 0)) return;
  const glm::vec2 chord = glm::normalize(glm::vec2(b.y - a.y, b.z - a.z));
  std::optional<std::uint32_t> best;
  float best_depth = 0;
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    if (std::abs(p.x - 0.5f * (a.x + b.x)) > 0.02f * span || p.y >= a.y || p.y <= b.y || p.z < b.z - span)
      continue;
    const glm::vec2 d(p.y - a.y, p.z - a.z);
    const float depth = chord.x * d.y - chord.y * d.x;  // distance below the chord (toward -z)
    if (depth > best_depth) best_depth = depth, best = v;
  }
  if (!best) return;
  model.feature_points.push_back({{9, 15}, tip->mesh, *best});
  warnings.push_back(source + ": no feature point 9.15 (needed for FAPU): placed at vertex " +
                     std::to_string(*best) + " of " + mesh.name +
                     ", the base of the nose on the midline between 9.3 and the upper lip");
}

void finish(FaceModel& model, const std::vector<bool>& fixed_roles, const std::string& source,
            std::vector<std::string>& warnings) {
  assignRoles(model, fixed_roles, warnings, source);
  model.validateFeaturePoints(source);
  placeSubnasale(model, source, warnings);
  for (SubMesh& mesh : model.meshes) {
    checkMesh(mesh, source, warnings);
    mesh.normals = computeNormals(mesh.positions, mesh.triangles);
    if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) mesh.colors.clear();
  }
  model.validateFeaturePoints(source);
  std::string missing;
  for (PartRole role : {PartRole::kLeftEye, PartRole::kRightEye, PartRole::kUpperTeeth, PartRole::kLowerTeeth,
                        PartRole::kTongue}) {
    if (!model.part(role)) missing += (missing.empty() ? "" : ", ") + std::string(roleName(role));
  }
  if (!missing.empty()) {
    warnings.push_back(source + ": no " + missing + " mesh: the FAPs that move " +
                       (missing.find(',') == std::string::npos ? "it" : "them") + " do nothing");
  }
}

std::filesystem::path defaultSidecar(const std::filesystem::path& model_file) {
  std::filesystem::path sidecar = model_file;
  sidecar.replace_extension(".fdp.json");
  return sidecar;
}

}  // namespace

std::optional<PartRole> guessRole(std::string_view mesh_name) {
  const std::string name = lower(mesh_name);
  if (contains(name, {"hair", "brow", "blow", "lash", "lid", "throat", "cavity", "beard"}))
    return PartRole::kOther;
  if (contains(name, {"tongue"})) return PartRole::kTongue;
  if (contains(name, {"teeth", "tooth"})) {
    if (contains(name, {"up", "top"})) return PartRole::kUpperTeeth;
    if (contains(name, {"low", "bot"})) return PartRole::kLowerTeeth;
    return std::nullopt;
  }
  if (contains(name, {"eye", "pupil", "iris", "sclera"})) {
    const bool ends_l = name.size() > 1 && name.back() == 'l' &&
                        !std::isalpha(static_cast<unsigned char>(name[name.size() - 2]));
    const bool ends_r = name.size() > 1 && name.back() == 'r' &&
                        !std::isalpha(static_cast<unsigned char>(name[name.size() - 2]));
    if (contains(name, {"right"}) || ends_r) return PartRole::kRightEye;
    return contains(name, {"left"}) || ends_l ? PartRole::kLeftEye : PartRole::kLeftEye;
  }
  return std::nullopt;
}

void applyFdpSidecar(FaceModel& model, const std::filesystem::path& sidecar) {
  std::error_code folder_error;
  const bool folder = std::filesystem::is_directory(sidecar, folder_error);
  std::ifstream stream(sidecar, std::ios::binary);
  if (!stream || folder) {
    throw InputError(errorText(kSidecarReader, "cannot read FDP sidecar " + sidecar.string(),
                               "a readable JSON file (see face/offline/face_loader.h)",
                               folder ? "a folder" : "no such file"));
  }
  const std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  const std::string source = sidecar.string();
  const nlohmann::json doc = JsonInput{source, kSidecarReader}.parse(text);
  if (!doc.is_object()) sidecarError(sidecar, "(top level)", "an object", doc.type_name());
  for (const auto& [key, value] : doc.items()) {
    if (key != "feature_points" && key != "roles" && key != "pivots" && key != "springs")
      sidecarError(sidecar, key, "one of: feature_points, roles, pivots, springs", quote(key));
  }
  if (doc.contains("springs")) {
    const nlohmann::json& springs = doc["springs"];
    constexpr std::string_view kSprings = "a springs file, relative to the sidecar's folder";
    if (!springs.is_string() || springs.get<std::string>().empty())
      sidecarError(sidecar, "springs", kSprings, springs.dump());
    const std::filesystem::path file = sidecar.parent_path() / springs.get<std::string>();
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error))
      sidecarError(sidecar, "springs", kSprings, "no such file " + file.string());
    model.springs_file = file.string();
  }
  const auto meshIndex = [&](const nlohmann::json& ref, const std::string& field) -> std::uint32_t {
    if (ref.is_number_unsigned()) {
      const auto index = ref.get<std::uint64_t>();
      if (index >= model.meshes.size()) {
        sidecarError(sidecar, field, "a mesh index below " + std::to_string(model.meshes.size()),
                     std::to_string(index));
      }
      return static_cast<std::uint32_t>(index);
    }
    if (ref.is_string()) {
      const std::string name = ref.get<std::string>();
      for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        if (model.meshes[m].name == name) return static_cast<std::uint32_t>(m);
      }
      sidecarError(sidecar, field, "a mesh of the model (" + joinNames(model.meshes, &SubMesh::name) + ")",
                   quote(name));
    }
    sidecarError(sidecar, field, "a mesh name or index", ref.type_name());
  };
  if (doc.contains("roles")) {
    const nlohmann::json& roles = doc["roles"];
    if (!roles.is_object()) sidecarError(sidecar, "roles", "an object of mesh name: role", roles.type_name());
    for (const auto& [name, role] : roles.items()) {
      const std::string field = "roles." + name;
      const std::uint32_t m = meshIndex(nlohmann::json(name), field);
      const auto parsed = role.is_string() ? parseRole(role.get<std::string>()) : std::nullopt;
      if (!parsed) {
        sidecarError(sidecar, field,
                     "one of: skin, left_eye, right_eye, upper_teeth, lower_teeth, tongue, other",
                     role.is_string() ? quote(role.get<std::string>()) : std::string(role.type_name()));
      }
      model.meshes[m].role = *parsed;
      model.meshes[m].name = model.meshes[m].name;  // role fixed; see fixed_roles in loadFaceModel
    }
  }
  if (doc.contains("pivots")) {
    const nlohmann::json& pivots = doc["pivots"];
    if (!pivots.is_object())
      sidecarError(sidecar, "pivots", "an object of mesh name: [x, y, z]", pivots.type_name());
    for (const auto& [name, value] : pivots.items()) {
      const std::string field = "pivots." + name;
      const std::uint32_t m = meshIndex(nlohmann::json(name), field);
      const bool numbers = value.is_array() && value.size() == 3 &&
                           std::all_of(value.begin(), value.end(), [](const nlohmann::json& v) {
                             return v.is_number() && std::isfinite(v.get<double>());
                           });
      if (!numbers)
        sidecarError(sidecar, field, "[x, y, z], three finite numbers (model units)", value.dump());
      model.meshes[m].pivot = glm::vec3(value[0].get<float>(), value[1].get<float>(), value[2].get<float>());
    }
  }
  if (!doc.contains("feature_points")) return;
  const nlohmann::json& points = doc["feature_points"];
  if (!points.is_object())
    sidecarError(sidecar, "feature_points", "an object of FDP id: vertex", points.type_name());
  for (const auto& [id_text, ref] : points.items()) {
    const std::string field = "feature_points." + id_text;
    const auto id = parseFdpId(id_text);
    if (!id)
      sidecarError(sidecar, field, "an MPEG-4 feature point id such as 2.1 (one of the 84 in fdp.csv)",
                   quote(id_text));
    FeaturePoint point{*id, 0, 0};
    nlohmann::json vertex;
    if (ref.is_number_unsigned()) {
      if (model.meshes.size() != 1) {
        sidecarError(sidecar, field,
                     "{\"mesh\": name or index, \"vertex\": index} for a model of " +
                         std::to_string(model.meshes.size()) + " meshes",
                     "a plain vertex index");
      }
      vertex = ref;
    } else if (ref.is_object()) {
      for (const auto& [key, unused] : ref.items()) {
        if (key != "mesh" && key != "vertex")
          sidecarError(sidecar, field + "." + key, "one of: mesh, vertex", quote(key));
      }
      if (!ref.contains("vertex")) sidecarError(sidecar, field + ".vertex", "a vertex index", "nothing");
      if (!ref.contains("mesh") && model.meshes.size() != 1) {
        sidecarError(sidecar, field + ".mesh", "a mesh name or index", "nothing");
      }
      if (ref.contains("mesh")) point.mesh = meshIndex(ref["mesh"], field + ".mesh");
      vertex = ref["vertex"];
    } else {
      sidecarError(sidecar, field, "a vertex index or {\"mesh\": ..., \"vertex\": ...}", ref.type_name());
    }
    if (!vertex.is_number_unsigned()) {
      sidecarError(sidecar, field, "a vertex index (a whole number >= 0)", vertex.dump());
    }
    const auto index = vertex.get<std::uint64_t>();
    const std::size_t count = model.meshes[point.mesh].positions.size();
    if (index >= count) {
      sidecarError(sidecar, field,
                   "a vertex index below " + std::to_string(count) + " (vertices of " +
                       model.meshes[point.mesh].name + ")",
                   std::to_string(index));
    }
    point.vertex = static_cast<std::uint32_t>(index);
    model.feature_points.push_back(point);
  }
}

FaceModel loadFaceModel(const std::string& spec, std::vector<std::string>* warnings) {
  return loadFaceModel(spec, FaceLoadOptions{}, warnings);
}

FaceModel loadFaceModel(const std::string& spec, const FaceLoadOptions& options,
                        std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  std::vector<std::string>& out = warnings ? *warnings : local;
  if (spec == "procedural") return makeProceduralHead();
  if (spec == "default") {
    FaceModel model = loadFaceModel(defaultHeadFile().string(), options, &out);
    model.name = "default";
    return model;
  }
  const std::filesystem::path file(spec);
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(
        errorText("face::offline::loadFaceModel", "cannot read model " + spec,
                  "\"default\", \"procedural\" or a readable .gltf, .glb, .obj, .fdp, .wrl or .wfm file",
                  std::filesystem::exists(file, error) ? "not a regular file" : "no such file"));
  }
  const std::string extension = lower(file.extension().string());
  FaceModel model;
  std::vector<bool> fixed;
  if (extension == ".gltf" || extension == ".glb" || extension == ".obj") {
    model = extension == ".obj" ? readObj(file) : readGltf(file);
    // Roles the sidecar sets are fixed; remember them by comparing before/after.
    std::vector<PartRole> before;
    for (SubMesh& mesh : model.meshes) {
      before.push_back(mesh.role);
      mesh.role = static_cast<PartRole>(255);  // "unset" marker, replaced below
    }
    const std::filesystem::path sidecar =
        options.fdp_sidecar.empty() ? defaultSidecar(file) : options.fdp_sidecar;
    if (options.fdp_sidecar.empty() && !std::filesystem::exists(sidecar, error)) {
      out.push_back(spec + ": no FDP sidecar " + sidecar.string() + ": the model has no feature points");
    } else {
      applyFdpSidecar(model, sidecar);
    }
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      const bool set = model.meshes[m].role != static_cast<PartRole>(255);
      fixed.push_back(set);
      if (!set) model.meshes[m].role = before[m];
    }
  } else if (extension == ".fdp" || extension == ".wrl") {
    std::filesystem::path fdp = file;
    if (extension == ".wrl") {
      fdp.replace_extension(".fdp");
      if (!std::filesystem::exists(fdp, error)) {
        throw InputError(errorText("face::offline::loadFaceModel", "FDP file for " + spec,
                                   "an Xface .fdp of the same name next to it", "no " + fdp.string()));
      }
    }
    model = readXfacePackage(fdp, out);
    fixed.assign(model.meshes.size(), false);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) fixed[m] = model.meshes[m].role != PartRole::kSkin;
  } else if (extension == ".wfm") {
    const std::filesystem::path table = options.fdp_sidecar.empty()
                                            ? file.parent_path() / "mpeg4_fdp_to_candide3_vertex.csv"
                                            : options.fdp_sidecar;
    model = readCandide(file, table, out);
    fixed.assign(model.meshes.size(), true);
  } else {
    throw InputError(errorText("face::offline::loadFaceModel", "model format of " + spec,
                               "\"default\", \"procedural\" or one of .gltf, .glb, .obj, .fdp, .wrl, .wfm",
                               quote(file.extension().string())));
  }
  if (model.name.empty()) model.name = file.stem().string();
  finish(model, fixed, spec, out);
  return model;
}

void writeObj(const FaceModel& model, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  if (!out) {
    throw RuntimeError(
        errorText("face::offline::writeObj", "cannot write " + file.string(), "a writable path", "an error"));
  }
  out << "# mien face model " << model.name << ": one object per sub-mesh, MPEG-4 axes, model units\n";
  std::size_t base = 1;
  for (const SubMesh& mesh : model.meshes) {
    out << "o " << mesh.name << "\n";
    for (const glm::vec3& p : mesh.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << "\n";
    for (const glm::uvec3& t : mesh.triangles) {
      out << "f " << base + t.x << ' ' << base + t.y << ' ' << base + t.z << "\n";
    }
    base += mesh.positions.size();
  }
  if (!out)
    throw RuntimeError(errorText("face::offline::writeObj", "cannot write " + file.string(),
                                 "a writable path", "a write error"));
}

}  // namespace mien::face::offline
