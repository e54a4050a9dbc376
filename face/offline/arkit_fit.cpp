// The ARKit -> FAP map from the ICT scans, and its file; the rules are in arkit_fit.h.
#include "face/offline/arkit_fit.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "config/paths.h"
#include "config/schema.h"
#include "face/offline/face_loader.h"
#include "face/offline/fap_fit.h"
#include "face/offline/fdp_placement.h"

#include <glm/geometric.hpp>

namespace mien::face::offline {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kWhere = "face::offline::fitArkitFaps";

// One entry of the file.
struct ArkitFapEntry {
  std::string name;
  std::vector<std::string> scans;
  config::OrderedMap<double> faps;
  void describe(config::Schema& s) {
    s.field("name", name, "ARKit blendshape name (face/arkit.h, canonical order)", {.required = true});
    s.field("scans", scans, "The ICT FaceKit scans it was measured on (summed as deltas); [] for none");
    s.field("faps", faps, "Low-level FAP name -> value in FAPU at weight 1; unlisted FAPs are 0");
    if (!s.loading()) return;
    for (const auto& entry : faps) {
      const std::string& fap = entry.first;
      const auto number = findFap(fap);
      s.check(number && *number >= 3, "faps." + fap, "a low-level FAP name such as open_jaw", quote(fap));
    }
  }
};

struct ArkitFapFile {
  std::vector<ArkitFapEntry> blendshapes;
  void describe(config::Schema& s) {
    s.field("blendshapes", blendshapes, "ARKit's 52 blendshapes in canonical order, each a FAP vector",
            {.required = true});
    if (!s.loading()) return;
    s.check(blendshapes.size() == kArkitBlendshapeCount, "blendshapes",
            std::to_string(kArkitBlendshapeCount) + " entries", std::to_string(blendshapes.size()));
    for (std::size_t b = 0; b < blendshapes.size(); ++b) {
      s.check(blendshapes[b].name == kArkitBlendshapeNames[b], "blendshapes[" + std::to_string(b) + "].name",
              quote(kArkitBlendshapeNames[b]) + " (canonical order, face/arkit.h)",
              quote(blendshapes[b].name));
    }
  }
};

std::string withoutSide(std::string_view name, std::string_view side) {
  return std::string(name.substr(0, name.size() - side.size()));
}

}  // namespace

std::vector<std::string> ictScansOf(std::string_view arkit) {
  if (arkit == "tongueOut") return {};
  if (arkit == "browInnerUp" || arkit == "cheekPuff")
    return {std::string(arkit) + "_L", std::string(arkit) + "_R"};
  // jawLeft/Right and mouthLeft/Right are motions toward a side, spelt alike in ICT.
  const bool motion =
      arkit == "jawLeft" || arkit == "jawRight" || arkit == "mouthLeft" || arkit == "mouthRight";
  if (!motion && arkit.ends_with("Left")) return {withoutSide(arkit, "Left") + "_L"};
  if (!motion && arkit.ends_with("Right")) return {withoutSide(arkit, "Right") + "_R"};
  return {std::string(arkit)};
}

ArkitFit fitArkitFaps(const fs::path& ict_dir) {
  const fs::path neutral_file = ict_dir / "generic_neutral_mesh.obj";
  const fs::path expressions = ict_dir / "expressions";
  if (!fs::exists(neutral_file) || !fs::is_directory(expressions)) {
    throw InputError(errorText(kWhere, "ICT FaceKit folder \"" + ict_dir.string() + "\"",
                               "generic_neutral_mesh.obj and expressions/ in it", "a folder without them"));
  }
  const Landmarks landmarks = readLandmarks(ict_dir / "vertex_indices.json");
  FaceModel neutral = loadFaceModel(neutral_file.string(), {}, nullptr);
  const FdpPlacement placement = placeFdps(neutral, landmarks);
  neutral.feature_points = placement.placed;
  for (const auto& [m, role] : placement.roles) neutral.meshes[m].role = role;
  neutral.validateFeaturePoints(neutral.name);

  ArkitFit fit;
  fit.fapu = modelFapu(neutral);
  std::set<std::string> used;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    fit.scans[b] = ictScansOf(kArkitBlendshapeNames[b]);
    if (fit.scans[b].empty()) continue;
    FaceModel target = neutral;
    for (const std::string& scan : fit.scans[b]) {
      const fs::path file = expressions / (scan + ".obj");
      if (!fs::exists(file)) {
        throw InputError(errorText(kWhere, "scan of " + std::string(kArkitBlendshapeNames[b]),
                                   "the file " + file.string(), "no such file"));
      }
      const FaceModel shape = readObjPose(neutral, file);
      if (kArkitBlendshapeNames[b].starts_with("eyeLook")) {
        fit.eyeball_vertices = 0;
        for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
          const PartRole role = neutral.meshes[m].role;
          if (role != PartRole::kLeftEye && role != PartRole::kRightEye) continue;
          fit.eyeball_vertices += neutral.meshes[m].positions.size();
          for (std::size_t v = 0; v < neutral.meshes[m].positions.size(); ++v) {
            const float moved = glm::length(shape.meshes[m].positions[v] - neutral.meshes[m].positions[v]);
            fit.eyeball_motion = std::max(fit.eyeball_motion, moved);
          }
        }
      }
      for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
        for (std::size_t v = 0; v < neutral.meshes[m].positions.size(); ++v)
          target.meshes[m].positions[v] += shape.meshes[m].positions[v] - neutral.meshes[m].positions[v];
      }
      used.insert(scan);
    }
    fit.rows[b] = fitFaps(neutral, target);
  }
  for (const auto& entry : fs::directory_iterator(expressions)) {
    if (entry.path().extension() != ".obj") continue;
    const std::string stem = entry.path().stem().string();
    if (!used.contains(stem)) fit.skipped.push_back(stem);
  }
  std::sort(fit.skipped.begin(), fit.skipped.end());
  return fit;
}

std::string arkitFapMapText(const ArkitFit& fit) {
  std::ostringstream out;
  out << "# ARKit's 52 blendshapes as MPEG-4 FAP vectors (face/arkit.h), measured on the ICT FaceKit\n"
         "# (USC ICT Vision and Graphics Lab, MIT licence: config/faces/ICT-FaceKit-LICENSE).\n"
         "# Row b: the FAPs 3-68 of ICT's scan of blendshape b at weight 1, by the MPEG-4 definition\n"
         "# (fitFaps, face/offline/fap_fit.h): displacement of each FAP's FDP along its axis, in FAPU of\n"
         "# the ICT neutral, the FDPs placed from its 68 landmarks (mien face place-fdp). Translations "
         "only:\n"
         "# ICT's scans leave the eyeballs still, so eyeball rotations (23-26) are 0 and eyeLook* carry the\n"
         "# lids alone; head rotations are 0. How names are matched: face/offline/arkit_fit.h.\n"
         "# Largest motion of an eyeball vertex (sclera and iris meshes) in the eyeLook* scans: "
      << numberText(fit.eyeball_motion) << " cm (" << fit.eyeball_vertices
      << " vertices).\n"
         "# Generated by `mien face fit-arkit --ict ../shared/data/ict-facekit -o "
         "config/faces/arkit_faps.yaml`;\n"
         "# edit by regenerating. Values rounded to 0.01 FAPU; unlisted FAPs are 0.\n"
         "# FAPU of the ICT neutral (cm per FAPU): IRISD "
      << numberText(fit.fapu.irisd) << ", ES " << numberText(fit.fapu.es) << ", ENS "
      << numberText(fit.fapu.ens) << ", MNS " << numberText(fit.fapu.mns) << ", MW "
      << numberText(fit.fapu.mw) << ".\n";
  out << "# ICT scans not among the 52, skipped: " << (fit.skipped.empty() ? "none" : joinNames(fit.skipped))
      << ".\n";
  out << "blendshapes:\n";
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    out << "  # " << b << " " << kArkitBlendshapeNames[b];
    if (fit.scans[b].empty()) out << ": no ICT scan, all FAPs 0";
    out << "\n  - name: " << kArkitBlendshapeNames[b] << "\n    scans: [" << joinNames(fit.scans[b])
        << "]\n    faps: {";
    bool first = true;
    for (int k = 3; k <= kFapCount; ++k) {
      const double value =
          std::round(static_cast<double>(fit.rows[b][static_cast<std::size_t>(k - 1)]) * 100) / 100;
      if (value == 0) continue;
      out << (first ? "" : ", ") << fapInfo(k).name << ": " << numberText(value);
      first = false;
    }
    out << "}\n";
  }
  return out.str();
}

ArkitFapRows arkitFapRowsFromText(std::string_view text, std::string_view source) {
  const auto file = config::loadText<ArkitFapFile>(text, source);
  // An empty document keeps the defaults (config::loadNode), required keys included.
  if (file.blendshapes.size() != kArkitBlendshapeCount) {
    throw InputError(std::string(source) + ": " +
                     errorText("face::offline::arkitFapRowsFromText", "blendshapes",
                               std::to_string(kArkitBlendshapeCount) + " entries",
                               std::to_string(file.blendshapes.size())));
  }
  ArkitFapRows rows{};
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    for (const auto& [fap, value] : file.blendshapes[b].faps)
      rows[b][static_cast<std::size_t>(*findFap(fap) - 1)] = static_cast<float>(value);
  }
  return rows;
}

ArkitFapRows loadArkitFapRows(const fs::path& file) {
  return arkitFapRowsFromText(config::readFile(file, "face::offline::loadArkitFapRows"), file.string());
}

fs::path shippedArkitFapFile() {
  return config::shippedConfigDir() / "faces" / "arkit_faps.yaml";
}

}  // namespace mien::face::offline
