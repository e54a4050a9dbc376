// Where the realism study's error comes from (docs/realism-diagnosis.md): the ICT FaceKit's shapes
// (shared data, tests/face/ict_realism.h) against interpolations of their feature points' motion.
//
// For each shape S, over the same skin vertices and with the same relative error as face_realism_bench
// (sum |posed - S| / sum |S - neutral| over the skin vertices S moves by more than 0.1 mm). "The FDPs":
// the skin FDPs with regions in the influence table (nearest-fellow weights), one per vertex. "Lost
// axes": the axes along which no FAP moves an FDP (for the FDPs the jaw carries, nor the jaw's).
// The true motion, interpolated:
//   faps      mien's deformer posed with the FAPs fitted from S (fitFaps), fold guard off;
//   true-fap  the table's regions driven by the FDPs' TRUE motion along the axes their FAPs move them
//             (the jaw's field by 2.1's, the FDPs the jaw carries by theirs minus the jaw's): the
//             deformer's interpolation with the FAP fitting taken out;
//   true-3d   the same with the lost axes too, each carried by the FDP's largest region (as DeformPlan
//             carries springs: added to the regions already on that axis);
//   true-fill true-3d with the borrowed regions scaled to fill what the table's leave of 1 at each
//             vertex and axis (the FAP-driven motion unchanged);
//   true-pu   true-3d with each vertex's weights along an axis (its own and the borrowed) divided by
//             their sum where it passes 1 (a partition of unity);
//   rbf-fap   a radial-basis fit (kernel r, linear term) through the FDPs' motion along their FAP axes,
//             0 along the lost ones; rbf-3d through their 3-D motion (the oracle on the same FDPs);
//             rbf-68 through the 68 landmarks' 3-D motion (the oracle);
//   res-true  the deformer's pose plus the radial-basis fit through its residual at the FDPs.
// The lost axes predicted from the FAP-driven FDP motion u (as spring_fit.cpp reads it), by ridge least
// squares (lambda: the normal matrix's mean diagonal) over the other half of the shapes (held out, a
// shape and its mirror in one half, as face_realism_bench's springs) or all of them (-in, in-sample):
//   lin-3d, lin-in      through the regions as true-3d;  lin-pu, lin-pu-in  as true-pu;
//   lin-fill            as true-fill (held out); fill-loo the same fitted on every shape but S and its
//                       mirror (leave one out);
//   res-lin, res-in     the deformer's residual at the FDPs predicted, added as res-true;
//   tangent   the deformer's pose with each vertex sliding on the neutral surface (z from x and y);
//   tan-pu    as true-pu with each FDP's lost axes keeping its motion tangent to the neutral surface.
// Then lin-fill with a local fit (each FDP from its own and its nearest FDPs' u, the springs'
// connectivity) over a sweep of ridge and neighbours.
// Printed: the 16 typical shapes, their mean, the mean over all 53, and "still": sum |posed - S| over the
// skin vertices S does not move, over the same denominator (what a field moves that should stay).
// Checks: every error is finite and >= 0; all 16 typical shapes found; true-fap within 0.05 of faps on
// their mean (the same regions and motion along the FAP axes: the FAPs' clamps and the lids differ).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "face/fap_table.h"
#include "tests/face/ict_realism.h"

namespace {

using namespace mien::face;
using namespace mien::face::test;

constexpr const char* kTypical[] = {"jawOpen",      "jawForward",     "jawLeft",        "mouthClose",
                                    "mouthSmile_L", "mouthSmile_R",   "mouthFrown_L",   "mouthPucker",
                                    "mouthFunnel",  "mouthStretch_L", "mouthRollLower", "mouthUpperUp_L",
                                    "cheekPuff_L",  "browInnerUp_L",  "browDown_L",     "eyeBlink_L"};

// The columns, in print order: the true motion interpolated, then predicted from the FAPs.
enum Column {
  kFaps,
  kTrueFap,
  kTrue3d,
  kTrueFill,
  kTruePu,
  kRbfFap,
  kRbf3d,
  kRbf68,
  kResTrue,
  kLin3d,
  kLinIn,
  kLinFill,
  kLinFillLoo,
  kLinPu,
  kLinPuIn,
  kResLin,
  kResIn,
  kTangent,
  kTanPu,
  kColumns
};
constexpr const char* kNames[kColumns] = {"faps",    "true-fap", "true-3d",  "true-fill", "true-pu",
                                          "rbf-fap", "rbf-3d",   "rbf-68",   "res-true",  "lin-3d",
                                          "lin-in",  "lin-fill", "fill-loo", "lin-pu",    "lin-pu-in",
                                          "res-lin", "res-in",   "tangent",  "tan-pu"};

// The sweep of the local fit (localFit below): ridge (relative) by neighbours.
constexpr double kSweepRidges[] = {0.03, 0.3, 1, 3};
constexpr int kSweepNeighbours[] = {0, 2, 4, 8};

using Poses = std::vector<std::vector<glm::vec3>>;  // per sub-mesh (skin meshes filled)

// The relative error; `still_error`: sum |posed - S| over the skin vertices S does not move, over the same
// denominator (what a field moves that should stay).
double errorOf(const FaceModel& neutral, const FaceModel& target, const Poses& posed, double* still_error) {
  double off = 0, motion = 0, still = 0;
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    if (neutral.meshes[m].role != PartRole::kSkin) continue;
    const auto& rest = neutral.meshes[m].positions;
    const auto& goal = target.meshes[m].positions;
    for (std::size_t v = 0; v < rest.size(); ++v) {
      const float moved = glm::distance(goal[v], rest[v]);
      if (moved <= kMovedThreshold) {
        still += glm::distance(posed[m][v], goal[v]);
        continue;
      }
      motion += moved;
      off += glm::distance(posed[m][v], goal[v]);
    }
  }
  *still_error = still / motion;
  return off / motion;
}

Poses restPose(const FaceModel& neutral) {
  Poses out(neutral.meshes.size());
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    if (neutral.meshes[m].role == PartRole::kSkin) out[m] = neutral.meshes[m].positions;
  }
  return out;
}

// How the borrowed regions (the lost axes) join the regions already on an axis at a vertex: added
// (as DeformPlan adds springs' regions), all of them divided by their sum where it passes 1 (unity), or
// the borrowed scaled to fill what the own regions leave of 1 (fill: the FAP-driven motion unchanged).
enum class Blend { kAdd, kUnity, kFill };

// The table's regions driven by each FDP's 3-D motion `motion` (FDP -> displacement): along the table's
// axes, and with `all_axes` along the others by the FDP's largest region on each sub-mesh, joined by
// `blend`.
Poses regionPose(const FaceModel& neutral, const InfluenceTable& table,
                 const std::map<FdpId, glm::vec3>& motion, bool all_axes, Blend blend = Blend::kAdd) {
  Poses out = restPose(neutral);
  // [0] the own regions, [1] the borrowed: weight sums and motion per vertex and axis.
  std::vector<std::vector<glm::vec3>> sums[2], moves[2];
  for (int k = 0; k < 2; ++k) {
    sums[k].resize(neutral.meshes.size());
    moves[k].resize(neutral.meshes.size());
    for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
      sums[k][m].assign(neutral.meshes[m].positions.size(), glm::vec3(0.0f));
      moves[k][m].assign(neutral.meshes[m].positions.size(), glm::vec3(0.0f));
    }
  }
  const FdpId jaw{2, 1};
  const auto moved = [&](FdpId fdp) {
    const auto it = motion.find(fdp);
    return it == motion.end() ? glm::vec3(0.0f) : it->second;
  };
  const auto amount = [&](FdpId fdp, int axis, std::uint32_t mesh) {
    float value = moved(fdp)[axis];
    if (fdp != jaw && offline::jawCarries(fdp) && table.find(jaw, axis, mesh)) value -= moved(jaw)[axis];
    return value;
  };
  const auto add = [&](const InfluenceRegion& region, int axis, float value, int borrowed) {
    if (neutral.meshes[region.mesh].role != PartRole::kSkin) return;
    for (const InfluenceEntry& entry : table.entries(region)) {
      moves[borrowed][region.mesh][entry.vertex][axis] += entry.weight * value;
      sums[borrowed][region.mesh][entry.vertex][axis] += entry.weight;
    }
  };
  const auto finish = [&] {
    for (std::size_t m = 0; m < out.size(); ++m) {
      for (std::size_t v = 0; v < out[m].size(); ++v) {
        for (int a = 0; a < 3; ++a) {
          const float own = sums[0][m][v][a], lent = sums[1][m][v][a];
          float scale_own = 1, scale_lent = 1;
          if (blend == Blend::kUnity && own + lent > 1.0f) scale_own = scale_lent = 1.0f / (own + lent);
          if (blend == Blend::kFill && lent > 0 && own + lent > 1.0f)
            scale_lent = std::max(0.0f, 1.0f - own) / lent;
          out[m][v][a] += scale_own * moves[0][m][v][a] + scale_lent * moves[1][m][v][a];
        }
      }
    }
    return out;
  };
  for (const InfluenceRegion& region : table.regions())
    add(region, region.axis, amount(region.fdp, region.axis, region.mesh), 0);
  if (!all_axes) return finish();
  std::vector<std::pair<FdpId, std::uint32_t>> done;
  for (const InfluenceRegion& region : table.regions()) {
    if (std::find(done.begin(), done.end(), std::pair{region.fdp, region.mesh}) != done.end()) continue;
    done.push_back({region.fdp, region.mesh});
    const InfluenceRegion* largest = nullptr;
    for (int axis = 0; axis < 3; ++axis) {
      const InfluenceRegion* r = table.find(region.fdp, axis, region.mesh);
      if (r && (!largest || r->end - r->begin > largest->end - largest->begin)) largest = r;
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (!table.find(region.fdp, axis, region.mesh))
        add(*largest, axis, amount(region.fdp, axis, region.mesh), 1);
    }
  }
  return finish();
}

// The skin slides on the head: each vertex of `posed` moved along x and y also moves along z so that
// its displacement is tangent to the neutral surface there (dz = -(n.x dx + n.y dy) / n.z, where the
// normal faces forward, |n.z| >= 0.3), times 1 - its z regions' weight (the z FAPs say what z does).
Poses tangentPose(const FaceModel& neutral, const InfluenceTable& table, const Poses& posed) {
  Poses out = posed;
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    if (neutral.meshes[m].role != PartRole::kSkin) continue;
    std::vector<float> z_weight(neutral.meshes[m].positions.size(), 0.0f);
    for (const InfluenceRegion& region : table.regions()) {
      if (region.mesh != m || region.axis != 2) continue;
      for (const InfluenceEntry& entry : table.entries(region)) z_weight[entry.vertex] += entry.weight;
    }
    const std::vector<glm::vec3> normals =
        computeNormals(neutral.meshes[m].positions, neutral.meshes[m].triangles);
    for (std::size_t v = 0; v < out[m].size(); ++v) {
      const glm::vec3 n = normals[v];
      if (!(std::abs(n.z) >= 0.3f)) continue;
      const glm::vec3 d = posed[m][v] - neutral.meshes[m].positions[v];
      out[m][v].z += -(n.x * d.x + n.y * d.y) / n.z * std::max(0.0f, 1.0f - z_weight[v]);
    }
  }
  return out;
}

// A radial-basis fit (kernel r, linear term) through `centres` with values `values`, evaluated at the
// skin vertices; the centres must be distinct. Centres that do not span 3-D (the FDPs FAPs move along z:
// the lips' middles and the chin) leave the linear term's free part at 0 (minimum norm).
struct RbfFit {
  std::vector<glm::dvec3> centres;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver;

  explicit RbfFit(std::vector<glm::dvec3> points) : centres(std::move(points)) {
    const Eigen::Index n = static_cast<Eigen::Index>(centres.size());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 4, n + 4);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j)
        a(i, j) = glm::distance(centres[static_cast<std::size_t>(i)], centres[static_cast<std::size_t>(j)]);
      const glm::dvec3& c = centres[static_cast<std::size_t>(i)];
      const double p[4] = {1, c.x, c.y, c.z};
      for (Eigen::Index k = 0; k < 4; ++k) a(i, n + k) = a(n + k, i) = p[k];
    }
    solver.compute(a);
  }
  // values: n x k; returns the (n + 4) x k coefficients.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& values) const {
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(values.rows() + 4, values.cols());
    rhs.topRows(values.rows()) = values;
    return solver.solve(rhs);
  }
  template <typename Out>
  void evaluate(const Eigen::MatrixXd& coefficients, const glm::dvec3& at, Out&& out) const {
    const Eigen::Index n = static_cast<Eigen::Index>(centres.size());
    Eigen::VectorXd basis(n + 4);
    for (Eigen::Index i = 0; i < n; ++i) basis(i) = glm::distance(at, centres[static_cast<std::size_t>(i)]);
    basis(n) = 1, basis(n + 1) = at.x, basis(n + 2) = at.y, basis(n + 3) = at.z;
    out(coefficients.transpose() * basis);
  }
};

struct Vertex {
  std::uint32_t mesh, vertex;
};

// Adds to `pose` the radial-basis fit through the rest positions of `points` with values `values`.
void addRbfField(const FaceModel& neutral, const std::vector<Vertex>& points,
                 const std::vector<glm::vec3>& values, Poses& pose) {
  std::vector<glm::dvec3> centres;
  Eigen::MatrixXd rhs(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    centres.push_back(glm::dvec3(neutral.meshes[points[i].mesh].positions[points[i].vertex]));
    for (int a = 0; a < 3; ++a) rhs(static_cast<Eigen::Index>(i), a) = values[i][a];
  }
  const RbfFit fit(centres);
  const Eigen::MatrixXd coefficients = fit.solve(rhs);
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    if (neutral.meshes[m].role != PartRole::kSkin) continue;
    for (std::size_t v = 0; v < pose[m].size(); ++v) {
      fit.evaluate(coefficients, glm::dvec3(neutral.meshes[m].positions[v]), [&](const Eigen::VectorXd& d) {
        pose[m][v] += glm::vec3(static_cast<float>(d(0)), static_cast<float>(d(1)), static_cast<float>(d(2)));
      });
    }
  }
}

// Distinct vertices of `ids` (FDPs on one vertex count once) on skin meshes.
std::vector<Vertex> distinctVertices(const FaceModel& model, const std::vector<FdpId>& ids,
                                     std::vector<FdpId>* kept = nullptr) {
  std::vector<Vertex> out;
  for (FdpId id : ids) {
    const FeaturePoint* point = model.find(id);
    if (!point || model.meshes[point->mesh].role != PartRole::kSkin) continue;
    bool seen = false;
    for (const Vertex& v : out) seen = seen || (v.mesh == point->mesh && v.vertex == point->vertex);
    if (seen) continue;
    out.push_back({point->mesh, point->vertex});
    if (kept) kept->push_back(id);
  }
  return out;
}

struct Diagnosis {
  bool ok = false;
  std::string why;
  std::vector<std::string> names;
  std::size_t points = 0;  // the FDPs' distinct vertices
  std::vector<std::array<double, kColumns>> rows, still;
  double sweep[std::size(kSweepRidges)][std::size(kSweepNeighbours)][2] = {};  // mean: held out, in-sample
};

const Diagnosis& diagnose() {
  static Diagnosis out;
  static bool done = false;
  if (done) return out;
  done = true;
  const auto root = mien::test::sharedData("ict-facekit");
  if (!root || !fs::exists(*root / "generic_neutral_mesh.obj")) {
    out.why = "MIEN_SHARED_DATA lacks ict-facekit";
    return out;
  }
  try {
    const Landmarks landmarks = readLandmarks(*root / "vertex_indices.json");
    const FaceModel neutral =
        rigged(loadFaceModel((*root / "generic_neutral_mesh.obj").string(), {}, nullptr), landmarks);
    const std::vector<std::pair<std::string, FaceModel>> shapes = ictShapes(*root, neutral);
    const InfluenceTable table = buildInfluence(neutral, InfluenceOptions{});
    FaceDeformer rig(neutral, table);
    rig.setFoldGuard(false);
    const Fapu fapu = modelFapu(neutral);

    // The FDPs with regions (moved by the rig), and per axis those some FAP moves along it.
    std::vector<FdpId> region_fdps;
    for (const InfluenceRegion& region : table.regions()) {
      if (neutral.meshes[region.mesh].role != PartRole::kSkin) continue;
      if (std::find(region_fdps.begin(), region_fdps.end(), region.fdp) == region_fdps.end())
        region_fdps.push_back(region.fdp);
    }
    // Driven inputs: (FDP, axis) a translation FAP feeds, on skin.
    std::vector<std::pair<FdpId, int>> inputs;
    for (const FapInfo& fap : fapTable()) {
      if (fap.motion != Motion::kTranslate || !fap.fdp.valid() || !(fapu.of(fap.unit) > 0)) continue;
      const FeaturePoint* point = neutral.find(fap.fdp);
      if (!point || neutral.meshes[point->mesh].role != PartRole::kSkin) continue;
      const std::pair<FdpId, int> key{fap.fdp, fap.axis};
      if (std::find(inputs.begin(), inputs.end(), key) == inputs.end()) inputs.push_back(key);
    }
    std::vector<FdpId> point_fdps;  // the first FDP on each of fdp_points
    const std::vector<Vertex> fdp_points = distinctVertices(neutral, region_fdps, &point_fdps);
    out.points = fdp_points.size();
    std::vector<Vertex> landmark_points;
    for (std::uint32_t m = 0; m < neutral.meshes.size(); ++m) {
      const SubMesh& mesh = neutral.meshes[m];
      if (mesh.role != PartRole::kSkin) continue;
      for (std::uint32_t v = 0; v < mesh.source_vertices.size(); ++v) {
        if (std::find(landmarks.begin(), landmarks.end(), mesh.source_vertices[v]) != landmarks.end())
          landmark_points.push_back({m, v});
      }
    }
    if (landmark_points.size() != kLandmarkCount) {
      out.why = "landmarks on skin: " + std::to_string(landmark_points.size());
      return out;
    }
    std::vector<std::vector<glm::vec3>> skin_normals(neutral.meshes.size());
    for (std::size_t m = 0; m < neutral.meshes.size(); ++m)
      skin_normals[m] = computeNormals(neutral.meshes[m].positions, neutral.meshes[m].triangles);
    const auto fapAxis = [&](FdpId fdp, int axis) {
      return std::find(inputs.begin(), inputs.end(), std::pair{fdp, axis}) != inputs.end() ||
             (offline::jawCarries(fdp) &&
              std::find(inputs.begin(), inputs.end(), std::pair{FdpId{2, 1}, axis}) != inputs.end());
    };

    // Per shape: the FAP-driven input motion u (as spring_fit.cpp reads it), each point's 3-D motion
    // and the rig's residual there (shape - rig posed with the FAPs).
    const std::size_t n = shapes.size();
    const Eigen::Index points = static_cast<Eigen::Index>(fdp_points.size());
    // `motion` with each point's lost axes (no FAP input moves its FDP along them) from the prediction p.
    const auto withLostAxes = [&](std::map<FdpId, glm::vec3> motion, const Eigen::RowVectorXd& p) {
      for (Eigen::Index i = 0; i < points; ++i) {
        const FdpId fdp = point_fdps[static_cast<std::size_t>(i)];
        for (int a = 0; a < 3; ++a) {
          if (!fapAxis(fdp, a)) motion[fdp][a] = static_cast<float>(p(3 * i + a));
        }
      }
      return motion;
    };
    const std::vector<FaceModel> goals = targets(neutral, neutral, shapes);
    Eigen::MatrixXd u(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(inputs.size()));
    Eigen::MatrixXd truth(static_cast<Eigen::Index>(n), 3 * points),
        residual(static_cast<Eigen::Index>(n), 3 * points);
    std::vector<Poses> rig_poses(n);
    for (std::size_t k = 0; k < n; ++k) {
      const FapValues faps = fitFaps(neutral, goals[k]);
      std::map<std::pair<FdpId, int>, double> driven;
      for (const FapInfo& fap : fapTable()) {
        if (fap.motion != Motion::kTranslate || !fap.fdp.valid()) continue;
        driven[{fap.fdp, fap.axis}] += static_cast<double>(faps[static_cast<std::size_t>(fap.number - 1)]) *
                                       fapu.of(fap.unit) * fap.sign;
      }
      for (std::size_t i = 0; i < inputs.size(); ++i)
        u(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = driven[inputs[i]];
      rig.apply(faps);
      rig_poses[k] = restPose(neutral);
      for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
        if (neutral.meshes[m].role != PartRole::kSkin) continue;
        const auto p = rig.positions(m);
        rig_poses[k][m].assign(p.begin(), p.end());
      }
      for (Eigen::Index i = 0; i < points; ++i) {
        const Vertex& at = fdp_points[static_cast<std::size_t>(i)];
        const glm::vec3 goal = goals[k].meshes[at.mesh].positions[at.vertex];
        const glm::vec3 d = goal - neutral.meshes[at.mesh].positions[at.vertex];
        const glm::vec3 r = goal - rig_poses[k][at.mesh][at.vertex];
        for (int a = 0; a < 3; ++a) {
          truth(static_cast<Eigen::Index>(k), 3 * i + a) = d[a];
          residual(static_cast<Eigen::Index>(k), 3 * i + a) = r[a];
        }
      }
    }
    // Ridge fits from u (lambda: the normal matrix's mean diagonal), on every shape and on each half.
    const std::vector<int> half_of = halves(shapes);
    const auto ridgeFit = [&](const Eigen::MatrixXd& y_all, int half) {
      std::vector<Eigen::Index> rows;
      for (std::size_t k = 0; k < n; ++k) {
        if (half < 0 || half_of[k] == half) rows.push_back(static_cast<Eigen::Index>(k));
      }
      const Eigen::MatrixXd x = u(rows, Eigen::all), y = y_all(rows, Eigen::all);
      Eigen::MatrixXd normal = x.transpose() * x;
      normal.diagonal().array() += normal.diagonal().mean();
      return Eigen::MatrixXd(normal.ldlt().solve(x.transpose() * y));
    };
    const Eigen::MatrixXd truth_fit[3] = {ridgeFit(truth, -1), ridgeFit(truth, 0), ridgeFit(truth, 1)};
    // Leave one out: fitted on every shape but k and its mirror (the same name without _L / _R).
    const auto baseName = [&](std::size_t k) {
      std::string name = shapes[k].first;
      if (name.ends_with("_L") || name.ends_with("_R")) name.resize(name.size() - 2);
      return name;
    };
    const auto leaveOut = [&](std::size_t left_out) {
      std::vector<Eigen::Index> rows;
      for (std::size_t k = 0; k < n; ++k) {
        if (baseName(k) != baseName(left_out)) rows.push_back(static_cast<Eigen::Index>(k));
      }
      const Eigen::MatrixXd x = u(rows, Eigen::all), y = truth(rows, Eigen::all);
      Eigen::MatrixXd normal = x.transpose() * x;
      normal.diagonal().array() += normal.diagonal().mean();
      return Eigen::MatrixXd(normal.ldlt().solve(x.transpose() * y));
    };
    // The same per point from the inputs of its own FDP and its `neighbours` nearest points' (rest
    // positions), the springs' connectivity; lambda relative to each small normal matrix's mean diagonal.
    const auto localFit = [&](const Eigen::MatrixXd& y_all, int half, double ridge, int neighbours) {
      std::vector<Eigen::Index> rows;
      for (std::size_t k = 0; k < n; ++k) {
        if (half < 0 || half_of[k] == half) rows.push_back(static_cast<Eigen::Index>(k));
      }
      Eigen::MatrixXd fit = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(inputs.size()), 3 * points);
      for (Eigen::Index i = 0; i < points; ++i) {
        const Vertex& at = fdp_points[static_cast<std::size_t>(i)];
        const glm::vec3 here = neutral.meshes[at.mesh].positions[at.vertex];
        std::vector<std::pair<float, FdpId>> near;
        for (std::size_t j = 0; j < fdp_points.size(); ++j) {
          const Vertex& other_at = fdp_points[j];
          near.push_back(
              {glm::distance(here, neutral.meshes[other_at.mesh].positions[other_at.vertex]), point_fdps[j]});
        }
        std::sort(near.begin(), near.end());
        std::vector<FdpId> connected;
        for (std::size_t j = 0; j < near.size() && static_cast<int>(j) <= neighbours; ++j)
          connected.push_back(near[j].second);
        std::vector<Eigen::Index> columns;
        for (std::size_t c = 0; c < inputs.size(); ++c) {
          if (std::find(connected.begin(), connected.end(), inputs[c].first) != connected.end())
            columns.push_back(static_cast<Eigen::Index>(c));
        }
        if (columns.empty()) continue;
        const Eigen::MatrixXd x = u(rows, columns), y = y_all(rows, Eigen::seqN(3 * i, 3));
        Eigen::MatrixXd normal = x.transpose() * x;
        const double mean = normal.diagonal().mean();
        normal.diagonal().array() += ridge * (mean > 0 ? mean : 1.0);
        const Eigen::MatrixXd g = normal.ldlt().solve(x.transpose() * y);
        for (std::size_t c = 0; c < columns.size(); ++c)
          fit.block(columns[c], 3 * i, 1, 3) = g.row(static_cast<Eigen::Index>(c));
      }
      return fit;
    };
    const Eigen::MatrixXd residual_fit[3] = {ridgeFit(residual, -1), ridgeFit(residual, 0),
                                             ridgeFit(residual, 1)};
    // The sweep: lost axes predicted per point by localFit, through the regions as true-fill.
    for (std::size_t r = 0; r < std::size(kSweepRidges); ++r) {
      for (std::size_t c = 0; c < std::size(kSweepNeighbours); ++c) {
        const Eigen::MatrixXd fits[3] = {localFit(truth, -1, kSweepRidges[r], kSweepNeighbours[c]),
                                         localFit(truth, 0, kSweepRidges[r], kSweepNeighbours[c]),
                                         localFit(truth, 1, kSweepRidges[r], kSweepNeighbours[c])};
        for (std::size_t k = 0; k < n; ++k) {
          std::map<FdpId, glm::vec3> motion;
          for (FdpId fdp : region_fdps) motion[fdp] = *goals[k].fdpPosition(fdp) - *neutral.fdpPosition(fdp);
          const auto predict = [&](const Eigen::MatrixXd& fit) {
            return withLostAxes(motion, u.row(static_cast<Eigen::Index>(k)) * fit);
          };
          double still = 0;
          out.sweep[r][c][0] +=
              errorOf(neutral, goals[k],
                      regionPose(neutral, table, predict(fits[2 - half_of[k]]), true, Blend::kFill), &still) /
              static_cast<double>(n);
          out.sweep[r][c][1] +=
              errorOf(neutral, goals[k], regionPose(neutral, table, predict(fits[0]), true, Blend::kFill),
                      &still) /
              static_cast<double>(n);
        }
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      const FaceModel& goal = goals[k];
      const Eigen::Index row_k = static_cast<Eigen::Index>(k);
      const int other = 2 - half_of[k];  // the fit on the half that did not see shape k (1 + half)
      std::array<double, kColumns> row{}, still{};
      const auto judge = [&](Column c, const Poses& posed) {
        row[c] = errorOf(neutral, goal, posed, &still[c]);
      };
      judge(kFaps, rig_poses[k]);
      std::map<FdpId, glm::vec3> motion;
      for (FdpId fdp : region_fdps) motion[fdp] = *goal.fdpPosition(fdp) - *neutral.fdpPosition(fdp);
      judge(kTrueFap, regionPose(neutral, table, motion, false));
      judge(kTrue3d, regionPose(neutral, table, motion, true));
      judge(kTruePu, regionPose(neutral, table, motion, true, Blend::kUnity));
      judge(kTangent, tangentPose(neutral, table, rig_poses[k]));
      const auto pointValues = [&](const Eigen::MatrixXd& source, bool fap_axes_only) {
        std::vector<glm::vec3> values(fdp_points.size());
        for (Eigen::Index i = 0; i < points; ++i) {
          for (int a = 0; a < 3; ++a) {
            if (!fap_axes_only || fapAxis(point_fdps[static_cast<std::size_t>(i)], a))
              values[static_cast<std::size_t>(i)][a] = static_cast<float>(source(row_k, 3 * i + a));
          }
        }
        return values;
      };
      const auto rbfFrom = [&](const Poses& base, const std::vector<Vertex>& at,
                               const std::vector<glm::vec3>& values) {
        Poses posed = base;
        addRbfField(neutral, at, values, posed);
        return posed;
      };
      const Poses rest = restPose(neutral);
      judge(kRbf3d, rbfFrom(rest, fdp_points, pointValues(truth, false)));
      judge(kRbfFap, rbfFrom(rest, fdp_points, pointValues(truth, true)));
      std::vector<glm::vec3> landmark_motion;
      for (const Vertex& at : landmark_points)
        landmark_motion.push_back(goal.meshes[at.mesh].positions[at.vertex] -
                                  neutral.meshes[at.mesh].positions[at.vertex]);
      judge(kRbf68, rbfFrom(rest, landmark_points, landmark_motion));
      // Predicted lost axes through the regions (what springs can do), held out and in-sample.
      const auto predictedMotion = [&](const Eigen::MatrixXd& fit) {
        return withLostAxes(motion, u.row(row_k) * fit);
      };
      judge(kLin3d, regionPose(neutral, table, predictedMotion(truth_fit[other]), true));
      judge(kLinIn, regionPose(neutral, table, predictedMotion(truth_fit[0]), true));
      judge(kLinPu, regionPose(neutral, table, predictedMotion(truth_fit[other]), true, Blend::kUnity));
      judge(kTrueFill, regionPose(neutral, table, motion, true, Blend::kFill));
      judge(kLinFill, regionPose(neutral, table, predictedMotion(truth_fit[other]), true, Blend::kFill));
      judge(kLinFillLoo, regionPose(neutral, table, predictedMotion(leaveOut(k)), true, Blend::kFill));
      judge(kLinPuIn, regionPose(neutral, table, predictedMotion(truth_fit[0]), true, Blend::kUnity));
      {  // each FDP's lost axes keep its motion tangent to the neutral surface there (least change)
        std::map<FdpId, glm::vec3> tangent = motion;
        for (std::size_t i = 0; i < fdp_points.size(); ++i) {
          const FdpId fdp = point_fdps[i];
          const glm::vec3 normal = skin_normals[fdp_points[i].mesh][fdp_points[i].vertex];
          glm::vec3 known(0.0f), lost_normal(0.0f);
          for (int a = 0; a < 3; ++a) {
            if (fapAxis(fdp, a))
              known[a] = motion[fdp][a];
            else
              lost_normal[a] = normal[a];
          }
          const float lost_length = glm::dot(lost_normal, lost_normal);
          tangent[fdp] = known;
          if (lost_length > 0.09f) tangent[fdp] -= glm::dot(known, normal) / lost_length * lost_normal;
        }
        judge(kTanPu, regionPose(neutral, table, tangent, true, Blend::kUnity));
      }
      // The rig plus a smooth field through its residual at the FDPs: true, predicted held out and in-sample.
      judge(kResTrue, rbfFrom(rig_poses[k], fdp_points, pointValues(residual, false)));
      const auto predictedResidual = [&](const Eigen::MatrixXd& fit) {
        const Eigen::MatrixXd p = u.row(row_k) * fit;
        std::vector<glm::vec3> values(fdp_points.size());
        for (Eigen::Index i = 0; i < points; ++i) {
          for (int a = 0; a < 3; ++a)
            values[static_cast<std::size_t>(i)][a] = static_cast<float>(p(0, 3 * i + a));
        }
        return values;
      };
      judge(kResLin, rbfFrom(rig_poses[k], fdp_points, predictedResidual(residual_fit[other])));
      judge(kResIn, rbfFrom(rig_poses[k], fdp_points, predictedResidual(residual_fit[0])));
      for (int c = 0; c < kColumns; ++c) {
        if (!std::isfinite(row[c]) || row[c] < 0) {
          out.why = shapes[k].first + ": an error is not finite (" + kNames[c] + ")";
          return out;
        }
      }
      out.names.push_back(shapes[k].first);
      out.rows.push_back(row);
      out.still.push_back(still);
    }
    out.ok = true;
  } catch (const std::exception& error) {
    out.why = error.what();
  }
  return out;
}

void BM_RealismDiagnosis(benchmark::State& state) {
  for (auto _ : state) {
    if (!diagnose().ok) {
      state.SkipWithError(diagnose().why.c_str());
      return;
    }
  }
  const Diagnosis& d = diagnose();
  std::printf(
      "\nICT neutral: relative error of interpolations of the motion of its %zu FDP vertices with regions "
      "(docs/realism-diagnosis.md)\n",
      d.points);
  std::printf("%-18s", "shape");
  for (const char* name : kNames) std::printf(" %8s", name);
  std::printf("\n");
  std::array<double, kColumns> typical{}, all{}, still{};
  std::size_t typical_count = 0;
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    for (int c = 0; c < kColumns; ++c) {
      all[c] += d.rows[k][c] / static_cast<double>(d.rows.size());
      still[c] += d.still[k][c] / static_cast<double>(d.rows.size());
    }
    if (std::find(std::begin(kTypical), std::end(kTypical), d.names[k]) == std::end(kTypical)) continue;
    ++typical_count;
    std::printf("%-18s", d.names[k].c_str());
    for (double e : d.rows[k]) std::printf(" %8.3f", e);
    std::printf("\n");
    for (int c = 0; c < kColumns; ++c) typical[c] += d.rows[k][c];
  }
  std::printf("%-18s", "mean of 16");
  for (int c = 0; c < kColumns; ++c) std::printf(" %8.3f", typical[c] / static_cast<double>(typical_count));
  std::printf("\n%-18s", ("mean of " + std::to_string(d.rows.size())).c_str());
  for (double e : all) std::printf(" %8.3f", e);
  std::printf("\n%-18s", "still, mean");
  for (double e : still) std::printf(" %8.3f", e);
  std::printf("\n");
  std::printf(
      "\nlin-fill with the lost axes predicted per point from its own and its nearest FDPs' FAP motion (the "
      "springs' connectivity), mean of %zu, held out (in-sample)\n%-10s",
      d.rows.size(), "ridge");
  for (int count : kSweepNeighbours) std::printf("   neighbours %d  ", count);
  std::printf("\n");
  for (std::size_t r = 0; r < std::size(kSweepRidges); ++r) {
    std::printf("%-10.2f", kSweepRidges[r]);
    for (std::size_t c = 0; c < std::size(kSweepNeighbours); ++c)
      std::printf("  %.3f (%.3f)  ", d.sweep[r][c][0], d.sweep[r][c][1]);
    std::printf("\n");
  }
  if (typical_count != 16) {
    state.SkipWithError("not all 16 typical shapes were found");
    return;
  }
  if (std::abs(typical[kTrueFap] - typical[kFaps]) / 16 > 0.05) {
    state.SkipWithError(
        "true-fap departs from faps by more than 0.05: the regions are not driven as the deformer drives "
        "them");
    return;
  }
  for (int c = 0; c < kColumns; ++c) state.counters[kNames[c]] = typical[c] / 16;
}
BENCHMARK(BM_RealismDiagnosis)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
