// `mien face ...`: inspect face models (face-assets: `info`, `make-default`) and build / pose their
// rigs (face-influence: `influence`, `pose`). Each subcommand keeps to its own block below.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/played_face.h"
#include "config/error.h"
#include "face/arkit.h"
#include "face/deformer.h"
#include "face/fap_file.h"
#include "face/high_level.h"
#include "face/influence_table.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/face_loader.h"
#include "face/offline/fap_fit.h"
#include "face/offline/fdp_placement.h"
#include "face/offline/ict_head.h"
#include "face/offline/influence_builder.h"
#include "face/offline/spring_fit.h"

namespace mien::agent::cli {
namespace {

nlohmann::ordered_json fapuJson(const face::Fapu& fapu) {
  // FAPU0 (model units), as the MPEG-4 text and Xface's .fdp header state them.
  nlohmann::ordered_json out;
  out["IRISD0"] = fapu.irisd * 1024;
  out["ES0"] = fapu.es * 1024;
  out["ENS0"] = fapu.ens * 1024;
  out["MNS0"] = fapu.mns * 1024;
  out["MW0"] = fapu.mw * 1024;
  return out;
}

// ---- face info (face-assets) ----
void addFaceInfo(CLI::App& face) {
  struct Options {
    std::string model;
    std::string sidecar;
  };
  auto options = std::make_shared<Options>();
  auto* info = face.add_subcommand("info", "Print a face model's sub-meshes, feature points and FAPU, as JSON");
  info->add_option("MODEL", options->model, "\"default\" (the shipped scanned head), \"procedural\" or a .gltf, .glb, .obj, .fdp, .wrl or .wfm file")
      ->required();
  info->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of a glTF/OBJ model (default: MODEL's stem + .fdp.json), or the FDP table CSV of a .wfm");
  info->footer("Warnings about the model go to stderr, one line each.");
  info->callback([options] {
    std::vector<std::string> warnings;
    const face::FaceModel model = face::offline::loadFaceModel(options->model, {.fdp_sidecar = options->sidecar}, &warnings);
    for (const std::string& warning : warnings) std::cerr << "mien: warning: " << warning << "\n";
    nlohmann::ordered_json out;
    out["name"] = model.name;
    std::size_t triangles = 0;
    nlohmann::ordered_json meshes = nlohmann::json::array();
    for (const face::SubMesh& mesh : model.meshes) {
      meshes.push_back({{"name", mesh.name},
                        {"role", std::string(face::roleName(mesh.role))},
                        {"vertices", mesh.positions.size()},
                        {"triangles", mesh.triangles.size()}});
      triangles += mesh.triangles.size();
    }
    out["vertices"] = model.vertexCount();
    out["triangles"] = triangles;
    out["meshes"] = meshes;
    std::vector<std::string> found, missing;
    for (const face::FdpInfo& fdp : face::fdpTable()) (model.find(fdp.id) ? found : missing).push_back(fdp.id.text());
    out["fdps_found"] = found.size();
    out["fdps_missing"] = missing;
    std::optional<face::Fapu> measured;
    std::string why;
    try {
      measured = face::computeFapu(model);
    } catch (const InputError& error) {
      why = error.what();
    }
    if (model.declared_fapu) {
      out["fapu"] = fapuJson(*model.declared_fapu);
      out["fapu_source"] = "declared";
    } else if (measured) {
      out["fapu"] = fapuJson(*measured);
      out["fapu_source"] = "measured";
    } else {
      out["fapu"] = nullptr;
      out["fapu_source"] = why;
    }
    if (measured && model.declared_fapu) out["fapu_measured"] = fapuJson(*measured);
    std::cout << out.dump() << "\n";
  });
}
// ---- end face info ----

// ---- face influence, face pose (face-influence) ----
face::FaceModel loadModel(const std::string& spec, const std::string& sidecar) {
  std::vector<std::string> warnings;
  face::FaceModel model = face::offline::loadFaceModel(spec, {.fdp_sidecar = sidecar}, &warnings);
  for (const std::string& warning : warnings) std::cerr << "mien: warning: " << warning << "\n";
  return model;
}

// --weights: the default rig, or the paper's balanced distance (face/offline/influence_builder.h).
constexpr const char* kWeightsHelp =
    "Influence weights: nearest-fellow (default) or paper (the balanced distance of Garchery et al. 2005 §2.2)";

face::InfluenceTable buildTable(const face::FaceModel& model, const std::string& overrides_file, double* milliseconds,
                                const std::string& weights) {
  face::offline::InfluenceOptions options;
  options.weights = weights == "paper" ? face::offline::InfluenceOptions::Weights::kPaper
                                       : face::offline::InfluenceOptions::Weights::kNearestFellow;
  if (!overrides_file.empty()) options.overrides = face::offline::loadInfluenceOverrides(overrides_file);
  const auto start = std::chrono::steady_clock::now();
  face::InfluenceTable table = face::offline::buildInfluence(model, options);
  if (milliseconds) {
    *milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  for (const std::string& warning : table.warnings()) std::cerr << "mien: warning: " << warning << "\n";
  return table;
}

void addFaceInfluence(CLI::App& face) {
  struct Options {
    std::string model, sidecar, output, overrides;
    std::string weights = "nearest-fellow";
  };
  auto options = std::make_shared<Options>();
  auto* influence = face.add_subcommand(
      "influence",
      "Build a model's influence table (Garchery et al. 2005 §2.2) and print its statistics as JSON");
  influence
      ->add_option("MODEL", options->model,
                   "\"default\", \"procedural\" or a .gltf, .glb, .obj, .fdp or .wrl file")
      ->required();
  influence
      ->add_option("-o,--output", options->output, "Write the table (versioned text, face/influence_table.h)")
      ->check(outputFile());
  influence->add_option("--overrides", options->overrides,
                        "Designer edits (YAML, face/offline/influence_overrides.h)");
  influence->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of a glTF/OBJ model");
  influence->add_option("--weights", options->weights, kWeightsHelp)
      ->check(CLI::IsMember({"nearest-fellow", "paper"}));
  influence->callback([options] {
    const face::FaceModel model = loadModel(options->model, options->sidecar);
    double milliseconds = 0;
    const face::InfluenceTable table = buildTable(model, options->overrides, &milliseconds, options->weights);
    if (!options->output.empty()) face::writeInfluenceTable(options->output, table);
    const face::offline::InfluenceStats stats = face::offline::influenceStats(table);
    nlohmann::ordered_json out;
    out["model"] = model.name;
    out["vertices"] = model.vertexCount();
    out["regions"] = stats.regions;
    out["entries"] = stats.entries;
    out["influenced_vertices"] = stats.influenced_vertices;
    out["influences_per_vertex"] = stats.influences_per_vertex;
    out["max_influences_per_vertex"] = stats.max_influences;
    out["vertices_per_region"] = stats.vertices_per_region;
    out["max_region"] = stats.max_region;
    out["build_ms"] = milliseconds;
    out["warnings"] = std::vector<std::string>(table.warnings().begin(), table.warnings().end());
    if (!options->output.empty()) out["table"] = options->output;
    std::cout << out.dump() << "\n";
  });
}

// "N=VALUE" with N a low-level FAP (3..68) and VALUE in FAPU.
std::pair<int, float> parseFapAssignment(const std::string& text) {
  const auto fail = [&]() -> std::pair<int, float> {
    throw InputError(errorText("agent::face pose", "--fap", "N=VALUE with N a low-level FAP 3..68 and VALUE in FAPU",
                               quote(text)));
  };
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) return fail();
  int number = 0;
  float value = 0;
  const char* begin = text.data();
  const auto n = std::from_chars(begin, begin + equals, number);
  const auto v = std::from_chars(begin + equals + 1, begin + text.size(), value);
  if (n.ec != std::errc() || n.ptr != begin + equals || v.ec != std::errc() || v.ptr != begin + text.size() ||
      number < 3 || number > face::kFapCount || !std::isfinite(value)) {
    return fail();
  }
  return {number, value};
}

void addFacePose(CLI::App& face) {
  struct Options {
    std::string model, sidecar, table, overrides, fap_file, obj, fdp_json;
    std::vector<std::string> faps;
    int frame = 0;
    std::string weights = "nearest-fellow";
    std::string springs;
    bool no_springs = false;
    bool no_fold_guard = false;
  };
  auto options = std::make_shared<Options>();
  auto* pose = face.add_subcommand("pose", "Pose a model with FAP values; write the posed mesh and feature points");
  pose->add_option("MODEL", options->model, "\"default\", \"procedural\" or a .gltf, .glb, .obj, .fdp or .wrl file")->required();
  pose->add_option("--table", options->table, "Influence table written by `mien face influence -o` (else built now)");
  pose->add_option("--overrides", options->overrides, "Designer edits for the table built now (YAML)");
  pose->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of a glTF/OBJ model");
  pose->add_option("--weights", options->weights, std::string(kWeightsHelp) + ", for the table built now")
      ->check(CLI::IsMember({"nearest-fellow", "paper"}));
  pose->add_flag("--no-fold-guard", options->no_fold_guard,
                 "Pose the rig as built, without the deformer's fold guard (face/deformer.h)");
  auto* springs = pose->add_option("--springs", options->springs,
                                   "Correct the FDPs' motion with the springs of this file before deformation "
                                   "(written by `mien face fit-springs`; face/spring_network.h) instead of the "
                                   "face's own (its sidecar's `springs`)");
  pose->add_flag("--no-springs", options->no_springs, "Pose the face without its spring correction")
      ->excludes(springs);
  auto* fap = pose->add_option("--fap", options->faps, "A low-level FAP value N=VALUE (FAPU; AU for angles), repeatable");
  auto* file = pose->add_option("--fap-file", options->fap_file, "Take the FAP values from a .fap file ...");
  auto* frame_option = pose->add_option("--frame", options->frame,
                                        "... at this frame (0-based; default 0; without it, "
                                        "motion_kept_frames gives every frame's motion kept)");
  frame_option->needs(file)->check(wholeNumber(0, face::kMaxFapFrames - 1));
  fap->excludes(file);
  pose->add_option("--obj", options->obj,
                   "Write the posed geometry as OBJ (one object per sub-mesh, original order)")
      ->check(outputFile());
  pose->add_option("--fdp-json", options->fdp_json,
                   "Write the posed feature points as JSON {\"2.1\": [x, y, z], ...}")
      ->check(outputFile());
  pose->callback([options, frame_option] {
    if (options->faps.empty() && options->fap_file.empty()) {
      throw InputError(errorText("agent::face pose", "FAP values", "--fap N=VALUE ... or --fap-file F.fap", "neither"));
    }
    face::FapValues values{};
    face::FapSequence sequence;
    for (const std::string& text : options->faps) {
      const auto [number, value] = parseFapAssignment(text);
      values[static_cast<std::size_t>(number - 1)] = value;
    }
    if (!options->fap_file.empty()) {
      sequence = readFapFileWarning(options->fap_file);
      const int frames = static_cast<int>(sequence.frames.size());
      if (options->frame < 0 || options->frame >= frames) {
        throw InputError(errorText("agent::face pose", "--frame of " + options->fap_file,
                                   frames ? "0.." + std::to_string(frames - 1) : std::string("a file with frames"),
                                   std::to_string(options->frame)));
      }
      const face::FapFrame& frame = sequence.frames[static_cast<std::size_t>(options->frame)];
      if (frame.mask[0] || frame.mask[1]) {
        std::cerr << "mien: warning: FAPs 1 and 2 (viseme, expression) need viseme and expression tables; ignored\n";
      }
      values = face::expandHighLevel(frame, face::HighLevelTables{});
    }
    const face::FaceModel model = loadModel(options->model, options->sidecar);
    const face::InfluenceTable table =
        options->table.empty() ? buildTable(model, options->overrides, nullptr, options->weights)
                               : face::readInfluenceTable(options->table);
    if (!options->table.empty()) face::checkTableMatches(table, model, options->table);
    const std::string springs_file =
        SpringsChoice{.file = options->springs, .off = options->no_springs}.fileFor(model);
    face::FaceDeformer deformer = springs_file.empty()
                                      ? face::FaceDeformer(model, table)
                                      : face::FaceDeformer(model, table, face::offline::loadSprings(springs_file));
    deformer.setFoldGuard(!options->no_fold_guard);
    deformer.apply(values);

    face::FaceModel posed = model;
    float largest = 0;
    std::size_t moved = 0;
    for (std::size_t m = 0; m < posed.meshes.size(); ++m) {
      const auto positions = deformer.positions(m);
      const auto normals = deformer.normals(m);
      for (std::size_t v = 0; v < positions.size(); ++v) {
        const float d = glm::distance(positions[v], model.meshes[m].positions[v]);
        largest = std::max(largest, d);
        moved += d > 0;
      }
      posed.meshes[m].positions.assign(positions.begin(), positions.end());
      posed.meshes[m].normals.assign(normals.begin(), normals.end());
    }
    if (!options->obj.empty()) face::offline::writeObj(posed, options->obj);
    nlohmann::ordered_json fdps;
    for (const face::FeaturePoint& point : model.feature_points) {
      const glm::vec3 p = deformer.featurePoint(point.id);
      fdps[point.id.text()] = {p.x, p.y, p.z};
    }
    if (!options->fdp_json.empty()) {
      std::ofstream stream(options->fdp_json);
      stream << fdps.dump(2) << "\n";
      stream.close();
      if (!stream) {
        throw RuntimeError(errorText("agent::face pose", "cannot write file " + quote(options->fdp_json)));
      }
    }
    nlohmann::ordered_json out;
    out["model"] = model.name;
    nlohmann::ordered_json used;
    for (int k = 3; k <= face::kFapCount; ++k) {
      if (values[static_cast<std::size_t>(k - 1)] != 0)
        used[std::to_string(k)] = values[static_cast<std::size_t>(k - 1)];
    }
    out["faps"] = used;
    if (!springs_file.empty()) {
      out["springs"] = {{"file", springs_file},
                        {"terms", deformer.plan()->springTerms()},
                        {"unused", deformer.plan()->springsUnused()}};
    }
    out["moved_vertices"] = moved;
    out["max_displacement"] = largest;
    const face::FoldGuardReport& guard = deformer.lastFoldGuard();
    const mien::face::MotionKept& kept = deformer.lastMotionKept();
    out["motion_kept"] = kept.share;
    out["motion_kept_worst_fdp"] = {{"fdp", kept.worst_fdp.valid() ? kept.worst_fdp.text() : std::string()},
                                    {"share", kept.worst_fdp_share}};
    out["fold_guard"] = {{"on", deformer.foldGuard()},
                         {"rounds", guard.rounds},
                         {"limited_regions", guard.limited_regions},
                         {"smallest_scale", guard.smallest_scale}};
    if (!options->fap_file.empty() && frame_option->count() == 0) {
      // Every frame posed in turn (the outputs above are frame 0's): the mean and the worst, and
      // every frame in which the fold guard acted.
      double sum = 0;
      float worst = 1;
      std::size_t worst_frame = 0;
      nlohmann::ordered_json guarded = nlohmann::ordered_json::array();
      for (std::size_t k = 0; k < sequence.frames.size(); ++k) {
        const face::FapValues frame_values =
            face::expandHighLevel(sequence.frames[k], face::HighLevelTables{});
        deformer.apply(frame_values);
        const float share = deformer.lastMotionKept().share;
        sum += share;
        if (share < worst) worst = share, worst_frame = k;
        const face::FoldGuardReport& report = deformer.lastFoldGuard();
        if (report.rounds > 0) {
          guarded.push_back({{"frame", k},
                             {"motion_kept", share},
                             {"limited_regions", report.limited_regions},
                             {"smallest_scale", report.smallest_scale}});
        }
      }
      out["motion_kept_frames"] = {{"frames", sequence.frames.size()},
                                   {"mean", sum / static_cast<double>(sequence.frames.size())},
                                   {"worst", worst},
                                   {"worst_frame", worst_frame},
                                   {"guarded_frames", guarded}};
    }
    std::cout << out.dump() << "\n";
  });
}
// ---- end face influence, face pose ----

// ---- face place-fdp ----
void addFacePlaceFdp(CLI::App& face) {
  struct Options {
    std::string model, landmarks, output;
  };
  auto options = std::make_shared<Options>();
  auto* place = face.add_subcommand(
      "place-fdp",
      "Place a model's MPEG-4 feature points from 68 landmark vertices and its geometry; write the sidecar");
  place->add_option("MODEL", options->model, "A .gltf, .glb or .obj file (or anything loadFaceModel reads)")
      ->required();
  place
      ->add_option("--landmarks", options->landmarks,
                   "JSON: 68 Multi-PIE landmark vertex indices, or an object with idx_to_landmark_verts")
      ->required();
  place->add_option("-o,--output", options->output, "The FDP sidecar to write (MODEL.fdp.json)")
      ->required()
      ->check(outputFile());
  place->footer(
      "The rules (which FDPs come from landmarks, which from geometry) are in face/offline/fdp_placement.h.\n"
      "Prints the FDPs placed, each with its rule, and those missing with the reason, as JSON.");
  place->callback([options] {
    const face::offline::Landmarks landmarks = face::offline::readLandmarks(options->landmarks);
    std::vector<std::string> warnings;
    // The model's own sidecar, if any, is not wanted: place from scratch.
    face::FaceModel model = face::offline::loadFaceModel(options->model, {}, &warnings);
    // A landmark the model lacks is the landmark file's error: it names the file.
    const face::offline::FdpPlacement placement = [&] {
      try {
        return face::offline::placeFdps(model, landmarks);
      } catch (const InputError& error) {
        throw InputError(options->landmarks + ": " + error.what());
      }
    }();
    face::offline::writeFdpSidecar(model, placement, options->output);
    for (const std::string& warning : placement.warnings) std::cerr << "mien: warning: " << warning << "\n";
    nlohmann::ordered_json out;
    out["model"] = model.name;
    out["placed"] = placement.placed.size();
    nlohmann::ordered_json rules = nlohmann::ordered_json::object();
    for (const auto& [id, rule] : placement.rules) rules[id.text()] = rule;
    nlohmann::ordered_json missing = nlohmann::ordered_json::object();
    for (const auto& [id, why] : placement.missing) missing[id.text()] = why;
    out["rules"] = rules;
    out["missing"] = missing;
    out["sidecar"] = options->output;
    std::cout << out.dump() << "\n";
  });
}
// ---- end face place-fdp ----

// ---- face make-default ----
void addFaceMakeDefault(CLI::App& face) {
  struct Options {
    std::string kit, output;
  };
  auto options = std::make_shared<Options>();
  auto* make = face.add_subcommand(
      "make-default",
      "Make the default head from the ICT FaceKit: OBJ with vertex colours, and its FDP sidecar");
  make->add_option("--ict", options->kit,
                   "The kit's folder (generic_neutral_mesh.obj, vertex_indices.json), e.g. "
                   "$MIEN_SHARED_DATA/ict-facekit")
      ->required();
  make->add_option("-o,--output", options->output, "The OBJ to write; its sidecar goes beside it (.fdp.json)")
      ->required()
      ->check(outputFile());
  make->footer(
      "What is kept, how the FDPs are placed and how the colours are made: face/offline/ict_head.h.\n"
      "The shipped head is config/faces/ict_head.obj; this command rewrites it byte for byte.");
  make->callback([options] {
    const face::offline::IctHead head = face::offline::makeIctHead(options->kit);
    face::offline::writeHeadAsset(head, options->output);
    for (const std::string& warning : head.placement.warnings)
      std::cerr << "mien: warning: " << warning << "\n";
    nlohmann::ordered_json out;
    nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
    for (const face::SubMesh& mesh : head.model.meshes) {
      meshes.push_back({{"name", mesh.name},
                        {"role", std::string(face::roleName(mesh.role))},
                        {"vertices", mesh.positions.size()},
                        {"triangles", mesh.triangles.size()}});
    }
    nlohmann::ordered_json missing = nlohmann::ordered_json::object();
    for (const auto& [id, why] : head.placement.missing) missing[id.text()] = why;
    out["meshes"] = meshes;
    out["feature_points"] = head.placement.placed.size();
    out["missing"] = missing;
    out["obj"] = options->output;
    std::cout << out.dump() << "\n";
  });
}
// ---- end face make-default ----

// ---- face fit-faps ----
void addFaceFitFaps(CLI::App& face) {
  struct Options {
    std::string model, sidecar, pose, output;
  };
  auto options = std::make_shared<Options>();
  auto* fit = face.add_subcommand(
      "fit-faps",
      "FAP values from a posed OBJ's feature-point motion (MPEG-4 definition, face/offline/fap_fit.h)");
  fit->add_option("MODEL", options->model, "The neutral model: an .obj file (with its FDP sidecar)")
      ->required();
  fit->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of the model");
  fit->add_option("--pose", options->pose, "The posed face: an OBJ of the model's vertices in the same order")
      ->required();
  fit->add_option("-o,--output", options->output, "The .fap file to write (one frame)")
      ->required()
      ->check(outputFile());
  fit->callback([options] {
    const face::FaceModel model = loadModel(options->model, options->sidecar);
    const face::FaceModel posed = face::offline::readObjPose(model, options->pose);
    const face::FapValues values = face::offline::fitFaps(model, posed);
    face::FapSequence sequence;
    sequence.name = std::filesystem::path(options->pose).stem().string();
    face::FapFrame frame;
    frame.values = values;
    nlohmann::ordered_json used = nlohmann::ordered_json::object();
    for (int k = 3; k <= face::kFapCount; ++k) {
      const float value = values[static_cast<std::size_t>(k - 1)];
      if (value == 0) continue;
      frame.mask.set(static_cast<std::size_t>(k - 1));
      used[std::to_string(k)] = value;
    }
    sequence.frames.push_back(frame);
    face::writeFapFile(options->output, sequence);
    nlohmann::ordered_json out;
    out["model"] = model.name;
    out["pose"] = options->pose;
    out["faps"] = used;
    out["fap_file"] = options->output;
    std::cout << out.dump() << "\n";
  });
}
// ---- end face fit-faps ----

// ---- face fit-springs ----
void addFaceFitSprings(CLI::App& face) {
  struct Options {
    std::string model, sidecar, poses, output, overrides;
    std::string weights = "nearest-fellow";
    int neighbours = face::offline::SpringFitOptions{}.neighbours;
    double ridge = face::offline::SpringFitOptions{}.ridge;
  };
  auto options = std::make_shared<Options>();
  auto* fit = face.add_subcommand("fit-springs",
                                  "Fit the spring correction between FDPs from example poses by least "
                                  "squares (face/offline/spring_fit.h)");
  fit->add_option("MODEL", options->model, "The neutral model: an .obj file (with its FDP sidecar)")
      ->required();
  fit->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of the model");
  fit->add_option("--poses", options->poses,
                  "A folder of position-only OBJs of MODEL's vertices (e.g. the ICT FaceKit's expressions/)")
      ->required();
  fit->add_option("-o,--output", options->output, "The springs file to write (YAML)")
      ->required()
      ->check(outputFile());
  fit->add_option("--weights", options->weights, std::string(kWeightsHelp) + ", of the rig the fit poses")
      ->check(CLI::IsMember({"nearest-fellow", "paper"}));
  fit->add_option("--overrides", options->overrides, "Designer edits of the rig's influence table (YAML)");
  fit->add_option("--neighbours", options->neighbours, "Other FDPs each moved FDP connects to (default 4)")
      ->check(wholeNumber(0, 83));
  fit->add_option("--ridge", options->ridge,
                  "Ridge regularisation, relative to the normal matrix's mean diagonal (default 1)")
      ->check(finiteNumber(0.0, 1e12, true));
  fit->callback([options] {
    constexpr const char* kWhere = "agent::face fit-springs";
    const std::filesystem::path folder(options->poses);
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) {
      throw InputError(
          errorText(kWhere, "--poses " + options->poses, "a folder of OBJ files", "no such folder"));
    }
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".obj") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      throw InputError(
          errorText(kWhere, "--poses " + options->poses, "a folder of OBJ files", "none in it"));
    }
    const face::FaceModel model = loadModel(options->model, options->sidecar);
    std::vector<face::FaceModel> poses;
    for (const auto& file : files) {
      poses.push_back(face::offline::readObjPose(model, file));
      poses.back().name = file.filename().string();
    }
    const face::InfluenceTable table = buildTable(model, options->overrides, nullptr, options->weights);
    const face::offline::SpringFit result = face::offline::fitSprings(
        model, table, poses, {.neighbours = options->neighbours, .ridge = options->ridge});
    const std::string header =
        "mien springs of " + model.name + ": fitted by `mien face fit-springs` from " +
        std::to_string(poses.size()) + " poses in " + options->poses + " (neighbours " +
        std::to_string(options->neighbours) + ", ridge " + numberText(options->ridge) +
        ").\nApply with `mien face pose MODEL --springs FILE`;" + " the method: face/offline/spring_fit.h.";
    std::ofstream stream(options->output, std::ios::binary);
    stream << face::offline::springsText(result.network, header);
    stream.close();
    if (!stream) throw RuntimeError(errorText(kWhere, "cannot write file " + quote(options->output)));
    nlohmann::ordered_json out;
    out["model"] = model.name;
    out["poses"] = poses.size();
    out["moved_fdps"] = result.moved_fdps;
    out["springs"] = result.network.springs.size();
    out["skin_residual_faps"] = result.skin_residual_faps;
    out["skin_residual_springs"] = result.skin_residual_springs;
    out["springs_file"] = options->output;
    std::cout << out.dump() << "\n";
  });
}
// ---- end face fit-springs ----

// ---- face fit-arkit ----
void addFaceFitArkit(CLI::App& face) {
  struct Options {
    std::string ict, output;
  };
  auto options = std::make_shared<Options>();
  auto* fit = face.add_subcommand(
      "fit-arkit", "The ARKit-52 -> FAP map measured on the ICT FaceKit's scans (face/offline/arkit_fit.h)");
  fit->add_option("--ict", options->ict,
                  "The ICT FaceKit folder (generic_neutral_mesh.obj, expressions/ ...)")
      ->required();
  fit->add_option("-o,--output", options->output,
                  "The map to write (the shipped one: config/faces/arkit_faps.yaml)")
      ->required()
      ->check(outputFile());
  fit->callback([options] {
    const face::offline::ArkitFit fit_result = face::offline::fitArkitFaps(options->ict);
    std::ofstream stream(options->output, std::ios::binary);
    stream << face::offline::arkitFapMapText(fit_result);
    stream.close();
    if (!stream)
      throw RuntimeError(errorText("agent::face fit-arkit", "cannot write file " + quote(options->output)));
    nlohmann::ordered_json out;
    nlohmann::ordered_json scans = nlohmann::ordered_json::object();
    for (std::size_t b = 0; b < face::kArkitBlendshapeCount; ++b)
      scans[std::string(face::kArkitBlendshapeNames[b])] = fit_result.scans[b];
    out["scans"] = scans;
    out["skipped"] = fit_result.skipped;
    out["map"] = options->output;
    std::cout << out.dump() << "\n";
  });
}
// ---- end face fit-arkit ----

}  // namespace

void addFaceConfigKinds(ConfigKinds& kinds) {
  kinds.add({"influence-overrides", "designer edits of a face's influence regions (mien face influence --overrides)",
             [] {
               return config::dump(face::offline::InfluenceOverrides{},
                                   "mien influence overrides: edits applied after every automatic build.\n"
                                   "Example:\n"
                                   "  regions:\n"
                                   "    - fdp: \"2.3\"      # keep the upper lip out of the lower lip's region\n"
                                   "      axis: y\n"
                                   "      exclude: [812, 813]\n"
                                   "    - fdp: \"2.1\"\n"
                                   "      reach: 1.3      # grow the chin's region\n"
                                   "      weights: [{vertex: 77, weight: 0.5}]");
             },
             [](const std::filesystem::path& file) { face::offline::loadInfluenceOverrides(file); }});
  kinds.add(
      {"springs", "a face's spring correction between FDPs (mien face fit-springs, mien face pose --springs)",
       [] {
         face::offline::SpringsFile example;
         example.springs.push_back(
             {.from = "4.3", .axis = "y", .to = "4.3", .direction = {0, 0, 1}, .gain = 0.2});
         return config::dump(example,
                             "mien springs: the steady state of a spring network between FDPs, "
                             "d = u + G u (face/spring_network.h).\n"
                             "`mien face fit-springs MODEL --poses DIR -o FILE` fits one; this "
                             "example moves the top of the left brow (4.3) out of the face as it rises.");
       },
       [](const std::filesystem::path& file) { face::offline::loadSprings(file); }});
}

void addFaceCommands(CLI::App& app) {
  auto* face = app.add_subcommand("face", "Inspect face models and their rigs");
  face->require_subcommand(1);
  addFaceInfo(*face);
  addFaceInfluence(*face);
  addFacePose(*face);
  addFacePlaceFdp(*face);
  addFaceFitFaps(*face);
  addFaceMakeDefault(*face);
  addFaceFitArkit(*face);
  addFaceFitSprings(*face);
}

}  // namespace mien::agent::cli
