// Xface face packages: the XML FDP file (XfaceEd, version 0.2) and the VRML mesh it names.
//
// Conventions (docs/mpeg4.md §8; Xface's FDPLoader.cpp):
// - <fapu ES0 IRISD0 ENS0 MNS0 MW0> are FAPU0 in model units; FAPU = FAPU0 / 1024. They become
//   FaceModel::declared_fapu (see modelFapu() for why they win over the standard measurement).
// - <source><entity alias="Rest"> is the neutral face: its <mesh file> elements are loaded. Other
//   entities are morph targets for FAPs 1 and 2 (visemes, expressions): not loaded, one warning.
// - <bind item="LeftEye|RightEye|UpperTeeth|LowerTeeth|Tongue|Hair" submesh=...> gives roles; eye
//   binds carry pivotX/Y/Z, kept as SubMesh::pivot when they lie inside the eye mesh's bounds.
// - <fdp name="2.1" index="23" affects="mesh"> places a feature point on vertex `index` of the mesh
//   whose IndexedFaceSet DEF (or "<file>_<k>" alias) is `affects`. Xface may list one id on several
//   meshes (Song: 3.1 on the head and on the eyelashes); we keep the first on a skin mesh, and say so.
// - <influence fap=...> counts FAPs from 0 (fap="2" is FAP 3, open_jaw). Influences are Xface's own
//   deformation recipe; we compute ours, so they are only checked (fap 0..67, a finite weight), as
//   is <indices> (each a vertex of the `affects` mesh).
// - Song (Crystal TTVS) is already in MPEG-4 axes: +y up, +z out of the face, its left eye at +x.
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "config/error.h"
#include "face/offline/face_loader.h"
#include "face/offline/vrml.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readXfacePackage";

std::optional<PartRole> bindRole(std::string_view item) {
  if (item == "LeftEye") return PartRole::kLeftEye;
  if (item == "RightEye") return PartRole::kRightEye;
  if (item == "UpperTeeth") return PartRole::kUpperTeeth;
  if (item == "LowerTeeth") return PartRole::kLowerTeeth;
  if (item == "Tongue") return PartRole::kTongue;
  if (item == "Hair") return PartRole::kOther;
  return std::nullopt;
}

}  // namespace

FaceModel readXfacePackage(const std::filesystem::path& fdp_file, std::vector<std::string>& warnings) {
  const std::string source = fdp_file.string();
  const auto fail = [&](int line, std::string_view what, std::string_view expected, std::string_view got) {
    throw InputError(placeText(source, line, 0, errorText(kReader, what, expected, got)));
  };
  std::error_code exists_error;
  if (!std::filesystem::exists(fdp_file, exists_error)) {
    throw InputError(errorText(kReader, "cannot read file " + source, "a readable Xface .fdp file", "no such file"));
  }
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(source.c_str()) != tinyxml2::XML_SUCCESS) {
    if (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND || doc.ErrorID() == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
      throw InputError(errorText(kReader, "cannot read file " + source, "a readable Xface .fdp file", "an error"));
    }
    fail(doc.ErrorLineNum(), "XML", "well-formed XML", doc.ErrorName());
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("xfdp");
  if (!root) fail(1, "root element", "<xfdp>", doc.RootElement() ? quote(doc.RootElement()->Name()) : "none");
  const auto attribute = [&](const tinyxml2::XMLElement* e, const char* name) -> std::string {
    const char* value = e->Attribute(name);
    if (!value) fail(e->GetLineNum(), std::string("<") + e->Name() + "> attribute " + name, "a value", "none");
    return value;
  };
  const auto number = [&](const tinyxml2::XMLElement* e, const char* name) {
    const std::string text = attribute(e, name);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') fail(e->GetLineNum(), std::string("<") + e->Name() + "> attribute " + name, "a number", quote(text));
    if (!std::isfinite(static_cast<float>(value))) {
      fail(e->GetLineNum(), std::string("<") + e->Name() + "> attribute " + name, "a finite number",
           quote(text));
    }
    return value;
  };
  const auto whole = [&](const tinyxml2::XMLElement* e, const char* name) {
    const double value = number(e, name);
    // Compared before the cast: a double past the range of long long does not convert.
    if (!(value >= 0 && value <= 4294967295.0) || value != std::floor(value)) {
      fail(e->GetLineNum(), std::string("<") + e->Name() + "> attribute " + name,
           "a whole number in [0, 4294967295]", attribute(e, name));
    }
    return static_cast<long long>(value);
  };

  FaceModel model;
  model.name = fdp_file.stem().string();
  // Header.
  if (const tinyxml2::XMLElement* head = root->FirstChildElement("head")) {
    if (const tinyxml2::XMLElement* file = head->FirstChildElement("file")) {
      if (attribute(file, "version") != "0.2") {
        warnings.push_back(placeText(source, file->GetLineNum(), 0,
                                     "FDP file version " + quote(attribute(file, "version")) + ", read as 0.2"));
      }
    }
    if (const tinyxml2::XMLElement* fapu = head->FirstChildElement("fapu")) {
      Fapu declared;
      for (auto [name, slot] : {std::pair{"ES0", &declared.es}, {"IRISD0", &declared.irisd}, {"ENS0", &declared.ens},
                                {"MNS0", &declared.mns}, {"MW0", &declared.mw}}) {
        const double value = number(fapu, name);
        if (!(value > 0)) fail(fapu->GetLineNum(), std::string("<fapu> attribute ") + name, "a positive length", attribute(fapu, name));
        *slot = static_cast<float>(value / 1024.0);
      }
      model.declared_fapu = declared;
    }
  }
  // The neutral entity's meshes, and binds.
  const tinyxml2::XMLElement* src = root->FirstChildElement("source");
  if (!src) fail(root->GetLineNum(), "<xfdp>", "a <source> element", "none");
  const tinyxml2::XMLElement* rest = nullptr;
  int morph_targets = 0;
  for (const auto* entity = src->FirstChildElement("entity"); entity; entity = entity->NextSiblingElement("entity")) {
    if (attribute(entity, "alias") == "Rest" && !rest) {
      rest = entity;
    } else {
      ++morph_targets;
    }
  }
  if (!rest) fail(src->GetLineNum(), "<source>", "an <entity alias=\"Rest\"> (the neutral face)", "none");
  if (morph_targets > 0) {
    warnings.push_back(source + ": " + std::to_string(morph_targets) +
                       " morph-target entities (visemes, expressions) not loaded: mien drives the face with its own deformer");
  }
  std::vector<VrmlMesh> meshes;
  for (const auto* mesh = rest->FirstChildElement("mesh"); mesh; mesh = mesh->NextSiblingElement("mesh")) {
    std::string format = attribute(mesh, "format");
    for (char& c : format) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (format != "wrl") fail(mesh->GetLineNum(), "<mesh> format", "wrl (VRML 2.0)", quote(attribute(mesh, "format")));
    const std::filesystem::path file = fdp_file.parent_path() / attribute(mesh, "file");
    if (!std::filesystem::exists(file, exists_error)) {
      fail(mesh->GetLineNum(), "<mesh> file", "a VRML file next to the .fdp", "no " + file.string());
    }
    for (VrmlMesh& m : readVrml(file, warnings)) meshes.push_back(std::move(m));
  }
  if (meshes.empty()) fail(rest->GetLineNum(), "<entity alias=\"Rest\">", "at least one <mesh>", "none");
  const auto findMesh = [&](const std::string& name) -> std::optional<std::uint32_t> {
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      if (meshes[m].name == name || meshes[m].alias == name) return static_cast<std::uint32_t>(m);
    }
    return std::nullopt;
  };
  const auto meshNames = [&] { return joinNames(meshes, &VrmlMesh::name); };
  for (VrmlMesh& m : meshes) {
    SubMesh mesh{.name = m.name, .positions = std::move(m.positions), .triangles = std::move(m.triangles)};
    mesh.role = guessRole(mesh.name).value_or(PartRole::kSkin);
    if (m.has_color) mesh.base_color = glm::pow(glm::clamp(m.color, 0.0f, 1.0f), glm::vec3(2.2f));
    model.meshes.push_back(std::move(mesh));
  }
  for (const auto* bind = rest->FirstChildElement("bind"); bind; bind = bind->NextSiblingElement("bind")) {
    const std::string item = attribute(bind, "item"), submesh = attribute(bind, "submesh");
    const auto role = bindRole(item);
    if (!role) fail(bind->GetLineNum(), "<bind> item", "LeftEye, RightEye, UpperTeeth, LowerTeeth, Tongue or Hair", quote(item));
    const auto m = findMesh(submesh);
    if (!m) fail(bind->GetLineNum(), "<bind> submesh", "a mesh of the model (" + meshNames() + ")", quote(submesh));
    SubMesh& mesh = model.meshes[*m];
    mesh.role = *role;
    if ((*role == PartRole::kLeftEye || *role == PartRole::kRightEye) && bind->Attribute("pivotX")) {
      const glm::vec3 pivot(number(bind, "pivotX"), number(bind, "pivotY"), number(bind, "pivotZ"));
      glm::vec3 lo(1e30f), hi(-1e30f);
      for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
      const glm::vec3 margin = 0.25f * (hi - lo);
      if (glm::all(glm::greaterThanEqual(pivot, lo - margin)) && glm::all(glm::lessThanEqual(pivot, hi + margin))) {
        mesh.pivot = pivot;
      } else {
        warnings.push_back(placeText(source, bind->GetLineNum(), 0,
                                     "pivot of " + item + " lies outside mesh " + mesh.name + ": ignored"));
      }
    }
  }
  // Feature points.
  std::string extra;
  for (const auto* fdp = root->FirstChildElement("fdp"); fdp; fdp = fdp->NextSiblingElement("fdp")) {
    const int line = fdp->GetLineNum();
    const std::string name = attribute(fdp, "name");
    const auto id = parseFdpId(name);
    if (!id) fail(line, "<fdp> name", "an MPEG-4 feature point id such as 2.1 (one of the 84 in fdp.csv)", quote(name));
    const std::string affects = attribute(fdp, "affects");
    const auto m = findMesh(affects);
    if (!m) fail(line, "<fdp name=\"" + name + "\"> affects", "a mesh of the model (" + meshNames() + ")", quote(affects));
    const long long index = whole(fdp, "index");
    const std::size_t count = model.meshes[*m].positions.size();
    if (index >= static_cast<long long>(count)) {
      fail(line, "<fdp name=\"" + name + "\"> index",
           "a vertex index below " + std::to_string(count) + " (vertices of " + affects + ")", std::to_string(index));
    }
    // <indices> (the vertices Xface's own recipe moves) and each influence's weight are not used,
    // but checked: a file that names vertices its mesh lacks is a broken file.
    for (const auto* list = fdp->FirstChildElement("indices"); list;
         list = list->NextSiblingElement("indices")) {
      const char* text = list->GetText();
      for (const char* at = text ? text : ""; *at;) {
        if (std::isspace(static_cast<unsigned char>(*at))) {
          ++at;
          continue;
        }
        char* end = nullptr;
        const unsigned long long vertex = std::strtoull(at, &end, 10);
        const bool digits = std::isdigit(static_cast<unsigned char>(*at)) && end != at;
        if (!digits || vertex >= count || (*end && !std::isspace(static_cast<unsigned char>(*end)))) {
          const char* stop = at;
          while (*stop && !std::isspace(static_cast<unsigned char>(*stop))) ++stop;
          fail(list->GetLineNum(), "<fdp name=\"" + name + "\"> indices",
               "vertex indices below " + std::to_string(count) + " (vertices of " + affects + ")",
               quote(std::string_view(at, static_cast<std::size_t>(stop - at))));
        }
        at = end;
      }
    }
    for (const auto* influence = fdp->FirstChildElement("influence"); influence;
         influence = influence->NextSiblingElement("influence")) {
      const long long fap = whole(influence, "fap");
      if (fap > 67)
        fail(influence->GetLineNum(), "<influence> fap", "0..67 (Xface counts FAPs from 0)",
             std::to_string(fap));
      if (influence->Attribute("weight")) number(influence, "weight");
    }
    const FeaturePoint point{*id, *m, static_cast<std::uint32_t>(index)};
    auto existing = std::find_if(model.feature_points.begin(), model.feature_points.end(),
                                 [&](const FeaturePoint& p) { return p.id == *id; });
    if (existing == model.feature_points.end()) {
      model.feature_points.push_back(point);
      continue;
    }
    // Prefer the copy on a skin mesh; report the other.
    const bool new_is_skin = model.meshes[*m].role == PartRole::kSkin;
    const bool old_is_skin = model.meshes[existing->mesh].role == PartRole::kSkin;
    const FeaturePoint dropped = (new_is_skin && !old_is_skin) ? *existing : point;
    if (new_is_skin && !old_is_skin) *existing = point;
    extra += (extra.empty() ? "" : ", ") + name + " on " + model.meshes[dropped.mesh].name;
  }
  if (!extra.empty()) {
    warnings.push_back(source + ": feature points listed on several meshes, kept once (on the skin): dropped " + extra);
  }
  return model;
}

}  // namespace mien::face::offline
