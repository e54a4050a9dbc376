#include "face/deformer.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <thread>

#include "config/error.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mien::face {
namespace {

glm::mat3 rotationX(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(1, 0, 0, 0, c, s, 0, -s, c);  // columns
}
glm::mat3 rotationY(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(c, 0, -s, 0, 1, 0, s, 0, c);
}
glm::mat3 rotationZ(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(c, s, 0, -s, c, 0, 0, 0, 1);
}

float finite(float value) { return std::isfinite(value) ? value : 0.0f; }

void cpuRelax() {
#if defined(__SSE2__)
  _mm_pause();
#endif
}

// Spins on `flag` until it differs from `old`, for up to `budget`, then sleeps in wait().
template <typename Budget>
std::uint32_t awaitChange(const std::atomic<std::uint32_t>& flag, std::uint32_t old, Budget budget) {
  std::uint32_t now = flag.load(std::memory_order_acquire);
  const auto until = std::chrono::steady_clock::now() + budget;
  for (std::uint32_t i = 1; now == old; ++i) {
    cpuRelax();
    if (i % 256 == 0 && std::chrono::steady_clock::now() > until) flag.wait(old, std::memory_order_acquire);
    now = flag.load(std::memory_order_acquire);
  }
  return now;
}

}  // namespace

// The second thread of setThreads(2). post() has it take chunks of the pass in the owner's job_
// fields (next_chunk: the first not yet taken); wait() returns once it has found none left.
// Between passes it spins a moment (the next pass of a frame follows within microseconds), then
// sleeps on the counter until the next frame.
struct FaceDeformer::Worker {
  static constexpr std::chrono::microseconds kWorkerSpin{500}, kCallerSpin{3000};
  std::atomic<std::uint32_t> posted{0}, finished{0}, next_chunk{0};
  std::atomic<bool> stop{false};
  std::atomic<FaceDeformer*> owner{nullptr};
  std::thread thread;

  Worker() : thread([this] { loop(); }) {}
  ~Worker() {
    stop.store(true, std::memory_order_relaxed);
    posted.fetch_add(1, std::memory_order_release);
    posted.notify_one();
    thread.join();
  }
  void post(FaceDeformer* deformer) {
    owner.store(deformer, std::memory_order_relaxed);
    posted.fetch_add(1, std::memory_order_release);
    posted.notify_one();
  }
  void wait() {
    const std::uint32_t target = posted.load(std::memory_order_relaxed);
    for (std::uint32_t done = finished.load(std::memory_order_acquire); done != target;)
      done = awaitChange(finished, done, kCallerSpin);
  }
  void loop() {
    std::uint32_t seen = 0;
    for (;;) {
      seen = awaitChange(posted, seen, kWorkerSpin);
      if (stop.load(std::memory_order_relaxed)) return;
      owner.load(std::memory_order_relaxed)->drain(1);
      finished.store(seen, std::memory_order_release);
      finished.notify_one();
    }
  }
};

FaceDeformer::~FaceDeformer() = default;
FaceDeformer::FaceDeformer(FaceDeformer&&) noexcept = default;
FaceDeformer& FaceDeformer::operator=(FaceDeformer&&) noexcept = default;

void FaceDeformer::setThreads(int count) {
  if (count != 1 && count != 2) {
    throw InputError(errorText("face::FaceDeformer::setThreads", "thread count", "1 or 2", std::to_string(count)));
  }
  if (count == 1) {
    worker_.reset();
  } else if (!worker_) {
    worker_ = std::make_unique<Worker>();
  }
}

void FaceDeformer::run(Pass pass, const Mesh* mesh) {
  job_pass_ = pass;
  job_mesh_ = mesh;
  job_chunks_ = mesh ? mesh->chunks : static_cast<std::uint32_t>(head_cuts_.size() - 1);
  if (!worker_ || job_chunks_ == 1) {
    for (std::uint32_t chunk = 0; chunk < job_chunks_; ++chunk) runChunk(chunk, 0);
    return;
  }
  worker_->next_chunk.store(0, std::memory_order_relaxed);  // published by post()
  worker_->post(this);
  drain(0);
  worker_->wait();
}

void FaceDeformer::drain(int thread) {
  for (;;) {
    const std::uint32_t chunk = worker_->next_chunk.fetch_add(1, std::memory_order_relaxed);
    if (chunk >= job_chunks_) return;
    runChunk(chunk, thread);
  }
}

void FaceDeformer::runChunk(std::uint32_t chunk, int thread) {
  switch (job_pass_) {
    case Pass::kDisplace: displaceChunk(*job_mesh_, chunk); break;
    case Pass::kFaces:
      if (job_test_) {
        job_incremental_ ? updateFacesOf<true, true>(*job_mesh_, chunk) : updateFacesOf<true, false>(*job_mesh_, chunk);
      } else {
        job_incremental_ ? updateFacesOf<false, true>(*job_mesh_, chunk)
                         : updateFacesOf<false, false>(*job_mesh_, chunk);
      }
      break;
    case Pass::kFoldRates: foldRates(*job_mesh_, chunk, thread); break;
    case Pass::kRedisplace: redisplace(*job_mesh_, chunk); break;
    case Pass::kNormals: recomputeNormals(*job_mesh_, chunk); break;
    case Pass::kHeadTurn: headTurn(chunk); break;
  }
}

float FaceDeformer::foldLimit(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n0 = glm::cross(b - a, c - a);
  const float area2 = glm::dot(n0, n0);
  if (!(area2 > 0)) return -std::numeric_limits<float>::infinity();
  const float longest2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  const float twice_area = std::sqrt(area2);  // = height * L
  if (twice_area < kSliverAspect * longest2) return -kSliverAspect * longest2 * twice_area;
  return kFoldLimit * area2;
}

bool DisplaceJob::validate() const {
  if (axis < 0 || axis > 2) return false;
  return entries.empty() || entries.back().vertex < positions.size();
}

bool DisplaceJob::run() const {
  if (!validate()) return false;
  float* base = &positions.data()->x + axis;
  for (const InfluenceEntry& entry : entries) base[3 * static_cast<std::size_t>(entry.vertex)] += entry.weight * amount;
  return true;
}

FaceDeformer::FaceDeformer(const FaceModel& model, const InfluenceTable& table)
    : model_(&model), entries_(table.entries().begin(), table.entries().end()), rigid_(table.rigid()) {
  checkTableMatches(table, model, "face::FaceDeformer");
  fapu_ = modelFapu(model);

  // Flat buffers, one slice per sub-mesh.
  std::size_t total = 0;
  for (const SubMesh& sub : model.meshes) {
    Mesh mesh;
    mesh.role = sub.role;
    mesh.offset = total;
    mesh.size = sub.positions.size();
    total += mesh.size;
    meshes_.push_back(mesh);
  }
  rest_positions_.reserve(total);
  rest_normals_.reserve(total);
  for (const SubMesh& sub : model.meshes) {
    rest_positions_.insert(rest_positions_.end(), sub.positions.begin(), sub.positions.end());
    if (sub.normals.size() == sub.positions.size()) {
      rest_normals_.insert(rest_normals_.end(), sub.normals.begin(), sub.normals.end());
    } else {
      const auto normals = computeNormals(sub.positions, sub.triangles);
      rest_normals_.insert(rest_normals_.end(), normals.begin(), normals.end());
    }
  }
  local_positions_ = rest_positions_;
  local_positions_.emplace_back(0.0f);  // padding: the face kernel reads 16 bytes per vertex
  local_normals_ = rest_normals_;
  local_normals_.emplace_back(0.0f);  // padding: the head turn reads 16 bytes per vertex
  posed_positions_ = rest_positions_;
  posed_normals_ = rest_normals_;

  // One amount slot per (FDP, axis) that has regions; the FAP terms that feed it.
  std::map<std::pair<FdpId, int>, std::uint32_t> slots;
  for (const InfluenceRegion& region : table.regions()) {
    slots.try_emplace({region.fdp, region.axis}, static_cast<std::uint32_t>(slots.size()));
  }
  amounts_.assign(slots.size(), 0.0f);
  if (const auto a = model.fdpPosition({6, 3}), b = model.fdpPosition({6, 4}); a && b) {
    tongue_half_width_ = std::abs(a->x - b->x) * 0.5f;
  }
  for (const FapInfo& fap : fapTable()) {
    const auto add = [&](FdpId fdp, float scale) {
      auto it = slots.find({fdp, fap.axis});
      if (it == slots.end()) {
        // An FDP sharing its vertex with another (Song's 8.3 on 2.4's) moves that one's region.
        const FeaturePoint* point = model.find(fdp);
        for (const FeaturePoint& site : model.feature_points) {
          if (it != slots.end() || !point || site.id == fdp || site.mesh != point->mesh || site.vertex != point->vertex) continue;
          it = slots.find({site.id, fap.axis});
          if (it != slots.end()) shared_slots_.push_back(it->second);
        }
      }
      if (it != slots.end()) terms_.push_back({static_cast<std::uint32_t>(fap.number - 1), it->second, scale});
    };
    if (fap.motion == Motion::kTranslate && fap.fdp.valid()) {
      add(fap.fdp, fapu_.of(fap.unit) * static_cast<float>(fap.sign));
    } else if (fap.motion == Motion::kCurl) {
      // Tongue roll: an angle; the sides rise by angle * half width (along y).
      for (FdpId side : {fap.fdp, fap.fdp2}) {
        const auto it = slots.find({side, 1});
        if (it != slots.end()) {
          terms_.push_back({static_cast<std::uint32_t>(fap.number - 1), it->second, Fapu::kAngle * tongue_half_width_});
        }
      }
    }
  }

  std::sort(shared_slots_.begin(), shared_slots_.end());
  shared_slots_.erase(std::unique(shared_slots_.begin(), shared_slots_.end()), shared_slots_.end());
  movers_.assign(amounts_.size(), 0);

  // Regions grouped by mesh; per deformable mesh, the vertices they touch and the normals to redo.
  std::vector<std::vector<RegionRef>> by_mesh(meshes_.size());
  for (const InfluenceRegion& region : table.regions()) {
    by_mesh[region.mesh].push_back({slots.at({region.fdp, region.axis}), region.axis, region.begin, region.end, region.fdp});
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    Mesh& mesh = meshes_[m];
    mesh.region_begin = static_cast<std::uint32_t>(regions_.size());
    regions_.insert(regions_.end(), by_mesh[m].begin(), by_mesh[m].end());
    mesh.region_end = static_cast<std::uint32_t>(regions_.size());
    mesh.deformable = mesh.region_end > mesh.region_begin;
    mesh.touched_begin = mesh.touched_end = static_cast<std::uint32_t>(touched_.size());
    mesh.normal_vertex_begin = mesh.normal_vertex_end = static_cast<std::uint32_t>(normal_vertices_.size());
    mesh.moving_tri_begin = mesh.moving_tri_end = static_cast<std::uint32_t>(moving_tris_.size());
    mesh.face_begin = static_cast<std::uint32_t>(faces_.size());
    if (!mesh.deformable) continue;
    std::vector<char> touched(mesh.size, 0), affected(mesh.size, 0);
    for (const RegionRef& ref : by_mesh[m]) {
      for (std::uint32_t e = ref.begin; e < ref.end; ++e) touched[entries_[e].vertex] = 1;
    }
    for (std::uint32_t v = 0; v < mesh.size; ++v) {
      if (touched[v]) touched_.push_back(v);
    }
    mesh.touched_end = static_cast<std::uint32_t>(touched_.size());
    // A vertex's normal changes when one of its triangles has a moving corner.
    const auto& triangles = model.meshes[m].triangles;
    for (const glm::uvec3& t : triangles) {
      if (touched[t.x] || touched[t.y] || touched[t.z]) affected[t.x] = affected[t.y] = affected[t.z] = 1;
    }
    for (std::uint32_t v = 0; v < mesh.size; ++v) {
      if (affected[v]) normal_vertices_.push_back(v);
    }
    mesh.normal_vertex_end = static_cast<std::uint32_t>(normal_vertices_.size());
    // The triangles around the affected vertices: the moving ones first (their faces are redone
    // per frame), then the still ones (faces fixed at rest). Each affected vertex sums its faces in
    // triangle order, a triangle once per corner it has there.
    const auto& rest = model.meshes[m].positions;
    std::vector<std::uint32_t> face_of(triangles.size(), 0);
    std::vector<glm::vec4> still_faces;
    std::uint32_t moving = 0;
    for (const glm::uvec3& t : triangles) moving += touched[t.x] || touched[t.y] || touched[t.z];
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const glm::uvec3 t = triangles[i];
      if (!(affected[t.x] || affected[t.y] || affected[t.z])) continue;
      const glm::vec3 rest_normal = glm::cross(rest[t.y] - rest[t.x], rest[t.z] - rest[t.x]);
      if (touched[t.x] || touched[t.y] || touched[t.z]) {
        face_of[i] =
            mesh.face_begin + static_cast<std::uint32_t>(moving_tris_.size()) - mesh.moving_tri_begin;
        moving_tris_.push_back({t.x, t.y, t.z, rest_normal, foldLimit(rest[t.x], rest[t.y], rest[t.z])});
      } else {
        face_of[i] = mesh.face_begin + moving + static_cast<std::uint32_t>(still_faces.size());
        still_faces.emplace_back(rest_normal, 0.0f);
      }
    }
    mesh.moving_tri_end = static_cast<std::uint32_t>(moving_tris_.size());
    faces_.resize(faces_.size() + moving, glm::vec4(0));
    faces_.insert(faces_.end(), still_faces.begin(), still_faces.end());
    std::vector<std::uint32_t> vertex_slot(mesh.size, 0);  // affected vertex -> its normal_vertices_ entry
    for (std::uint32_t i = mesh.normal_vertex_begin; i < mesh.normal_vertex_end; ++i)
      vertex_slot[normal_vertices_[i]] = i;
    if (normal_face_offsets_.empty()) normal_face_offsets_.push_back(0);
    const std::size_t first = normal_face_offsets_.size() - 1;  // == mesh.normal_vertex_begin
    std::vector<std::uint32_t> count(mesh.normal_vertex_end - mesh.normal_vertex_begin, 0);
    const auto corners = [&](std::size_t i, auto&& each) {
      const glm::uvec3 t = triangles[i];
      for (const std::uint32_t v : {t.x, t.y, t.z}) {
        if (affected[v]) each(vertex_slot[v] - mesh.normal_vertex_begin);
      }
    };
    for (std::size_t i = 0; i < triangles.size(); ++i) corners(i, [&](std::uint32_t slot) { ++count[slot]; });
    for (const std::uint32_t c : count) normal_face_offsets_.push_back(normal_face_offsets_.back() + c);
    normal_faces_.resize(normal_face_offsets_.back());
    std::vector<std::uint32_t> fill(normal_face_offsets_.begin() + static_cast<std::ptrdiff_t>(first),
                                    normal_face_offsets_.end() - 1);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      corners(i, [&](std::uint32_t slot) { normal_faces_[fill[slot]++] = face_of[i]; });
    }
  }
  // The fold guard's tables: per vertex, the regions it is in (CSR over the flat vertex index).
  vertex_region_offsets_.assign(total + 1, 0);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
      for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
        ++vertex_region_offsets_[meshes_[m].offset + entries_[e].vertex + 1];
      }
    }
  }
  for (std::size_t v = 0; v < total; ++v) vertex_region_offsets_[v + 1] += vertex_region_offsets_[v];
  vertex_regions_.resize(vertex_region_offsets_.back());
  {
    std::vector<std::uint32_t> fill(vertex_region_offsets_.begin(), vertex_region_offsets_.end() - 1);
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          vertex_regions_[fill[meshes_[m].offset + entries_[e].vertex]++] = {
              r, entries_[e].weight, regions_[r].slot, regions_[r].axis};
        }
      }
    }
  }
  // Chunks (setThreads): a big mesh's touched vertices are cut where the work (each vertex's
  // entries, plus one for its reset) reaches c / kChunks of the whole; triangles and normal
  // vertices by count. Every mesh has chunks + 1 cuts in each table, small ones 1 chunk.
  region_cuts_.assign(regions_.size() * (kChunks + 1), 0);
  for (Mesh& mesh : meshes_) {
    mesh.chunks = mesh.deformable && mesh.size >= kSplitVertices ? kChunks : 1;
    mesh.cut_begin = static_cast<std::uint32_t>(vertex_cuts_.size());
    const auto work_of = [&](std::uint32_t i) -> std::uint64_t {
      const std::size_t v = mesh.offset + touched_[i];
      return 1u + vertex_region_offsets_[v + 1] - vertex_region_offsets_[v];
    };
    std::uint64_t total_work = 0, work = 0;
    for (std::uint32_t i = mesh.touched_begin; i < mesh.touched_end; ++i) total_work += work_of(i);
    std::uint32_t next = mesh.touched_begin;
    const auto share = [&](std::uint32_t begin, std::uint32_t end, std::uint32_t c) {
      return begin + static_cast<std::uint32_t>(static_cast<std::uint64_t>(end - begin) * c / mesh.chunks);
    };
    for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
      if (c == mesh.chunks) next = mesh.touched_end;
      while (next < mesh.touched_end && work * mesh.chunks < total_work * c) work += work_of(next++);
      touched_cuts_.push_back(next);
      vertex_cuts_.push_back(c == 0 ? 0 : next < mesh.touched_end ? touched_[next] : static_cast<std::uint32_t>(mesh.size));
      tri_cuts_.push_back(share(mesh.moving_tri_begin, mesh.moving_tri_end, c));
      normal_cuts_.push_back(share(mesh.normal_vertex_begin, mesh.normal_vertex_end, c));
    }
    for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
      const auto first = entries_.begin() + regions_[r].begin, last = entries_.begin() + regions_[r].end;
      for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
        const std::uint32_t cut = vertex_cuts_[mesh.cut_begin + c];
        region_cuts_[r * (kChunks + 1) + c] = static_cast<std::uint32_t>(
            std::partition_point(first, last, [&](const InfluenceEntry& e) { return e.vertex < cut; }) - entries_.begin());
      }
    }
  }
  {
    const auto flat = static_cast<std::uint32_t>(total);
    const std::uint32_t chunks = total >= kSplitVertices ? kChunks : 1;
    for (std::uint32_t c = 0; c <= chunks; ++c)
      head_cuts_.push_back(static_cast<std::uint32_t>(static_cast<std::uint64_t>(flat) * c / chunks));
  }
  chunk_found_.assign(kChunks, 0);
  // The lids and the eyeballs they slide on; per mesh, its lid vertices in one run (the left eye's,
  // then the right eye's: a vertex under both lids is pushed out of both, in that order).
  float radius[2] = {0, 0};
  bool eye_present[2] = {false, false};
  for (int eye = 0; eye < 2; ++eye) {
    const SubMesh* ball = model.part(eye == 0 ? PartRole::kLeftEye : PartRole::kRightEye);
    eye_present[eye] = (eye == 0 ? rigid_.has_left_eye : rigid_.has_right_eye) && ball;
    const glm::vec3 centre = eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
    if (eye_present[eye]) {
      for (const glm::vec3& p : ball->positions)
        radius[eye] = std::max(radius[eye], glm::distance(p, centre));
    }
  }
  std::vector<char> seen(total, 0);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    meshes_[m].lid_begin = meshes_[m].lid_end = static_cast<std::uint32_t>(lid_vertices_.size());
    // The skin, and the parts riding on it (eyelashes: skin_attachment.h), but not the tongue.
    if (!meshes_[m].deformable || static_cast<std::int32_t>(m) == rigid_.tongue_mesh) continue;
    for (int eye = 0; eye < 2; ++eye) {
      if (!eye_present[eye]) continue;
      const glm::vec3 centre = eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
      std::fill_n(seen.begin() + static_cast<std::ptrdiff_t>(meshes_[m].offset), meshes_[m].size, 0);
      for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
        const FdpId fdp = regions_[r].fdp;
        if (!(fdp.group == 3 && fdp.index >= 1 && fdp.index <= 4 && (fdp.index % 2 == 1) == (eye == 0))) continue;
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          const std::size_t flat = meshes_[m].offset + entries_[e].vertex;
          if (seen[flat]) continue;
          seen[flat] = 1;
          const float rest = glm::distance(rest_positions_[flat], centre);
          lid_vertices_.push_back({static_cast<std::uint32_t>(flat), static_cast<std::uint8_t>(eye),
                                   std::min(rest, 1.05f * radius[eye])});
        }
      }
    }
    meshes_[m].lid_end = static_cast<std::uint32_t>(lid_vertices_.size());
  }
  // Each mesh's lid vertices grouped by chunk (stable: a vertex under both lids keeps its order).
  for (const Mesh& mesh : meshes_) {
    const std::uint32_t* cuts = vertex_cuts_.data() + mesh.cut_begin;
    const auto chunk_of = [&](const LidVertex& lid) {
      return std::upper_bound(cuts + 1, cuts + mesh.chunks, lid.vertex - static_cast<std::uint32_t>(mesh.offset)) - (cuts + 1);
    };
    const auto first = lid_vertices_.begin() + mesh.lid_begin, last = lid_vertices_.begin() + mesh.lid_end;
    std::stable_sort(first, last, [&](const LidVertex& a, const LidVertex& b) { return chunk_of(a) < chunk_of(b); });
    for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
      lid_cuts_.push_back(static_cast<std::uint32_t>(
          std::partition_point(first, last, [&](const LidVertex& lid) { return chunk_of(lid) < c; }) - lid_vertices_.begin()));
    }
  }
  // Each lid vertex once in lid_sums_, and per region the lid vertices it moves (the guard sums
  // each axis of a lid vertex in region order, as vertex_regions_ lists them).
  {
    std::vector<std::uint32_t> sum_of(total, std::numeric_limits<std::uint32_t>::max());
    for (const Mesh& mesh : meshes_) {
      for (std::uint32_t c = 0; c < mesh.chunks; ++c) {  // a chunk's sums are its vertices'
        lid_sum_cuts_.push_back(static_cast<std::uint32_t>(lid_sum_vertex_.size()));
        for (std::uint32_t l = lid_cuts_[mesh.cut_begin + c]; l < lid_cuts_[mesh.cut_begin + c + 1]; ++l) {
          const std::uint32_t v = lid_vertices_[l].vertex;
          if (sum_of[v] == std::numeric_limits<std::uint32_t>::max()) {
            sum_of[v] = static_cast<std::uint32_t>(lid_sum_vertex_.size());
            lid_sum_vertex_.push_back(v);
          }
          lid_sum_of_.push_back(sum_of[v]);
        }
      }
      lid_sum_cuts_.push_back(static_cast<std::uint32_t>(lid_sum_vertex_.size()));
    }
    lid_sums_.assign(lid_sum_vertex_.size(), glm::vec3(0));
    lid_entry_cuts_.assign(regions_.size() * (kChunks + 1), 0);
    for (const Mesh& mesh : meshes_) {
      for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
        std::uint32_t* cuts = lid_entry_cuts_.data() + r * (kChunks + 1);
        const std::uint32_t* entry_cuts = region_cuts_.data() + r * (kChunks + 1);
        std::uint32_t c = 0;
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          for (; c <= mesh.chunks && entry_cuts[c] <= e; ++c) cuts[c] = static_cast<std::uint32_t>(lid_entries_.size());
          const std::uint32_t sum = sum_of[mesh.offset + entries_[e].vertex];
          if (sum != std::numeric_limits<std::uint32_t>::max())
            lid_entries_.push_back({sum, entries_[e].weight});
        }
        for (; c <= mesh.chunks; ++c) cuts[c] = static_cast<std::uint32_t>(lid_entries_.size());
      }
    }
  }
  region_scale_.assign(regions_.size(), 1.0f);
  next_scale_.assign(regions_.size(), 1.0f);
  next_scale_second_.assign(regions_.size(), 1.0f);
  region_step_.assign(regions_.size(), 0.0f);
  region_stepped_.assign(regions_.size(), 0);
  std::uint32_t most_regions = 0;  // of one vertex
  for (std::size_t v = 0; v < total; ++v) {
    most_regions = std::max(most_regions, vertex_region_offsets_[v + 1] - vertex_region_offsets_[v]);
  }
  faults_per_thread_ = 3 * static_cast<std::size_t>(most_regions);
  faults_.resize(2 * faults_per_thread_);
  if (normal_face_offsets_.empty()) normal_face_offsets_.push_back(0);
  folded_.assign(moving_tris_.size(), 0);
  fold_state_.assign(moving_tris_.size(), 0);
  vertex_dirty_.assign(total, 0);
  if (rigid_.has_jaw) {
    if (const auto chin = model.fdpPosition({2, 1})) {
      const glm::vec2 arm(chin->y - rigid_.jaw_pivot.y, chin->z - rigid_.jaw_pivot.z);
      jaw_radius_ = glm::length(arm);
    }
  }
}

void FaceDeformer::poseRigid(const Mesh& mesh, const glm::mat3& rotation, const glm::vec3& centre,
                             const glm::vec3& shift) {
  if (rotation == glm::mat3(1.0f) && shift == glm::vec3(0.0f)) {  // at rest: exact, not c + (p - c)
    std::memcpy(local_positions_.data() + mesh.offset, rest_positions_.data() + mesh.offset, mesh.size * sizeof(glm::vec3));
    std::memcpy(local_normals_.data() + mesh.offset, rest_normals_.data() + mesh.offset, mesh.size * sizeof(glm::vec3));
    return;
  }
  for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
    local_positions_[i] = centre + rotation * (rest_positions_[i] - centre) + shift;
    local_normals_[i] = rotation * rest_normals_[i];
  }
}

std::uint32_t FaceDeformer::updateFaces(const Mesh& mesh, bool test, bool incremental) {
  job_test_ = test;
  job_incremental_ = incremental;
  run(Pass::kFaces, &mesh);
  // Each chunk listed its folds from its first triangle on: close the gaps, in triangle order.
  std::uint32_t found = 0;
  for (std::uint32_t c = 0; c < mesh.chunks; ++c) {
    const std::uint32_t from = tri_cuts_[mesh.cut_begin + c] - mesh.moving_tri_begin;
    if (chunk_found_[c] > 0 && from != found) {
      std::memmove(folded_.data() + found, folded_.data() + from, chunk_found_[c] * sizeof(std::uint32_t));
    }
    found += chunk_found_[c];
  }
  if (incremental) std::memset(vertex_dirty_.data() + mesh.offset, 0, mesh.size);
  folded_count_ = test ? found : 0;
  return folded_count_;
}

template <bool kTest, bool kIncremental>
void FaceDeformer::updateFacesOf(const Mesh& mesh, std::uint32_t chunk) {
  const glm::vec3* p = local_positions_.data() + mesh.offset;
  const std::uint8_t* dirty = vertex_dirty_.data() + mesh.offset;
  const MovingTri* tris = moving_tris_.data() + mesh.moving_tri_begin;
  glm::vec4* faces = faces_.data() + mesh.face_begin;
  std::uint8_t* state = fold_state_.data() + mesh.moving_tri_begin;
  const std::uint32_t first = mesh.moving_tri_begin;
  const std::uint32_t begin = tri_cuts_[mesh.cut_begin + chunk] - first, end = tri_cuts_[mesh.cut_begin + chunk + 1] - first;
  std::uint32_t* folded = folded_.data() + begin;  // each chunk lists from its first triangle on
  std::uint32_t found = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    const MovingTri& t = tris[i];
    bool folds;
    if (!kIncremental || (dirty[t.a] | dirty[t.b] | dirty[t.c])) {
#if defined(__SSE2__)
      // glm::cross and glm::dot lane by lane, in their order of operations (the same bits); a
      // 16-byte load takes x, y, z and the next vertex's x (local_positions_ has a padding vertex).
      const __m128 a = _mm_loadu_ps(&p[t.a].x), b = _mm_loadu_ps(&p[t.b].x), c = _mm_loadu_ps(&p[t.c].x);
      const __m128 e1 = _mm_sub_ps(b, a), e2 = _mm_sub_ps(c, a);
      const __m128 e1_yzx = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 0, 2, 1)),
                   e1_zxy = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 1, 0, 2));
      const __m128 e2_yzx = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 0, 2, 1)),
                   e2_zxy = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 1, 0, 2));
      const __m128 xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
      const __m128 face = _mm_and_ps(_mm_sub_ps(_mm_mul_ps(e1_yzx, e2_zxy), _mm_mul_ps(e1_zxy, e2_yzx)), xyz);
      _mm_storeu_ps(&faces[i].x, face);
      folds = false;
      if constexpr (kTest) {
        const __m128 m = _mm_mul_ps(face, _mm_loadu_ps(&t.rest_normal.x));  // lane 3: 0 * limit
        const float dot =
            (_mm_cvtss_f32(m) + _mm_cvtss_f32(_mm_shuffle_ps(m, m, 1))) + _mm_cvtss_f32(_mm_movehl_ps(m, m));
        folds = dot < t.limit;
      }
#else
      const glm::vec3 face = glm::cross(p[t.b] - p[t.a], p[t.c] - p[t.a]);
      faces[i] = glm::vec4(face, 0.0f);
      folds = kTest && glm::dot(face, t.rest_normal) < t.limit;
#endif
      state[i] = folds;
    } else {
      folds = state[i];
    }
    if (kTest && folds) folded[found++] = first + i;
  }
  chunk_found_[chunk] = found;
}

void FaceDeformer::recomputeNormals(const Mesh& mesh, std::uint32_t chunk) {
  glm::vec3* n = local_normals_.data() + mesh.offset;
  const glm::vec4* faces = faces_.data();
  const std::uint32_t* offsets = normal_face_offsets_.data();
  const std::uint32_t* adjacent = normal_faces_.data();
  const std::uint32_t begin = normal_cuts_[mesh.cut_begin + chunk], end = normal_cuts_[mesh.cut_begin + chunk + 1];
  for (std::uint32_t i = begin; i < end; ++i) {
#if defined(__SSE2__)
    __m128 sum = _mm_setzero_ps();
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j)
      sum = _mm_add_ps(sum, _mm_loadu_ps(&faces[adjacent[j]].x));
    // glm::length, then normal / length in one division of the three lanes (the divider is the
    // bottleneck here; each lane is the same IEEE quotient).
    const __m128 square = _mm_mul_ps(sum, sum);
    const float length =
        std::sqrt((_mm_cvtss_f32(square) + _mm_cvtss_f32(_mm_shuffle_ps(square, square, 1))) +
                  _mm_cvtss_f32(_mm_movehl_ps(square, square)));
    glm::vec3& normal = n[normal_vertices_[i]];
    if (length > 0) {
      const __m128 unit = _mm_div_ps(sum, _mm_set1_ps(length));
      _mm_storel_pi(reinterpret_cast<__m64*>(&normal.x), unit);
      normal.z = _mm_cvtss_f32(_mm_movehl_ps(unit, unit));
    } else {
      normal = glm::vec3(0, 0, 1);
    }
#else
    glm::vec3 normal(0.0f);
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j) normal += glm::vec3(faces[adjacent[j]]);
    const float length = glm::length(normal);
    n[normal_vertices_[i]] = length > 0 ? normal / length : glm::vec3(0, 0, 1);
#endif
  }
}

void FaceDeformer::displace(const Mesh& mesh, bool from_rest_copy) {
  job_from_rest_copy_ = from_rest_copy;
  run(Pass::kDisplace, &mesh);
}

void FaceDeformer::displaceChunk(const Mesh& mesh, std::uint32_t chunk) {
  const std::span<glm::vec3> local(local_positions_.data() + mesh.offset, mesh.size);
  const std::uint32_t cut = mesh.cut_begin + chunk;
  // One copy when the whole chunk starts from rest: the tongue, or all of its vertices touched (a
  // big face's usually are).
  if (job_from_rest_copy_ || touched_cuts_[cut + 1] - touched_cuts_[cut] == vertex_cuts_[cut + 1] - vertex_cuts_[cut]) {
    std::memcpy(local.data() + vertex_cuts_[cut], rest_positions_.data() + mesh.offset + vertex_cuts_[cut],
                (vertex_cuts_[cut + 1] - vertex_cuts_[cut]) * sizeof(glm::vec3));
  } else {
    for (std::uint32_t i = touched_cuts_[cut]; i < touched_cuts_[cut + 1]; ++i) {
      const std::uint32_t v = touched_[i];
      local[v] = rest_positions_[mesh.offset + v];
    }
  }
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    const RegionRef& ref = regions_[r];
    const float amount = amounts_[ref.slot] * region_scale_[r];
    if (amount == 0.0f) continue;
    const std::uint32_t* entry_cuts = region_cuts_.data() + r * (kChunks + 1) + chunk;
    DisplaceJob{.entries = std::span(entries_).subspan(entry_cuts[0], entry_cuts[1] - entry_cuts[0]),
                .axis = ref.axis,
                .amount = amount,
                .positions = local}
        .run();
  }
  pushLidsOut(mesh, chunk, false);  // the chunk's vertices are final: it owns all their entries
}

// For a folded triangle with current dot q = n·n0 (normalized by |n0|^2), region r's share of the
// motion changes q at the rate g_r = d q / d s_r (s_r its scale): moving corner k by e_axis changes
// n = (b - a) x (c - a) by e x (c - a) at b, (b - a) x e at c and minus their sum at a. Scaling the
// regions with g_r < 0 by alpha gives q + (alpha - 1) * sum(s_r g_r) = the target (kFoldTarget; for
// a sliver, half its negative limit).
bool FaceDeformer::limitFolds(const Mesh& mesh, bool last_round) {
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    next_scale_[r] = region_scale_[r];
    next_scale_second_[r] = region_scale_[r];
  }
  job_last_round_ = last_round;
  run(Pass::kFoldRates, &mesh);
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r)  // the threads' minima
    next_scale_[r] = std::min(next_scale_[r], next_scale_second_[r]);
  // Only the regions whose scale changed move again, by the difference (displacement is linear).
  bool changed = false;
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    region_stepped_[r] = next_scale_[r] != region_scale_[r];
    if (!region_stepped_[r]) continue;
    changed = true;
    region_step_[r] = amounts_[regions_[r].slot] * (next_scale_[r] - region_scale_[r]);
    region_scale_[r] = next_scale_[r];
  }
  // (Nothing changed: no vertex is dirty, the lids hold.)
  if (changed) run(Pass::kRedisplace, &mesh);
  return changed;
}

void FaceDeformer::foldRates(const Mesh& mesh, std::uint32_t chunk, int thread) {
  const bool last_round = job_last_round_;
  const glm::vec3* p = local_positions_.data() + mesh.offset;
  float* next_scale = thread == 0 ? next_scale_.data() : next_scale_second_.data();
  Fault* faults = faults_.data() + static_cast<std::size_t>(thread) * faults_per_thread_;
  const auto share = [&](std::uint32_t c) {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(folded_count_) * c / mesh.chunks);
  };
  for (std::uint32_t f = share(chunk); f < share(chunk + 1); ++f) {
    const std::uint32_t i = folded_[f];
    const MovingTri& t = moving_tris_[i];
    const glm::vec3 e1 = p[t.b] - p[t.a], e2 = p[t.c] - p[t.a];
    const float rest_area2 = glm::dot(t.rest_normal, t.rest_normal);
    const float q = glm::dot(glm::cross(e1, e2), t.rest_normal) / rest_area2;
    // d(n)/d(corner k moving along axis), dotted with n0, per unit displacement: 9 values.
    float rate[3][3];
    for (int axis_index = 0; axis_index < 3; ++axis_index) {
      glm::vec3 axis(0.0f);
      axis[axis_index] = 1.0f;
      const glm::vec3 at_b = glm::cross(axis, e2), at_c = glm::cross(e1, axis);
      rate[0][axis_index] = glm::dot(-(at_b + at_c), t.rest_normal) / rest_area2;
      rate[1][axis_index] = glm::dot(at_b, t.rest_normal) / rest_area2;
      rate[2][axis_index] = glm::dot(at_c, t.rest_normal) / rest_area2;
    }
    // The corners' region lists (each ascending) merged: a region's rate sums its corners in
    // corner order.
    const std::uint32_t corners[3] = {t.a, t.b, t.c};
    const VertexRegion* next[3];
    const VertexRegion* end[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = mesh.offset + corners[k];
      next[k] = vertex_regions_.data() + vertex_region_offsets_[v];
      end[k] = vertex_regions_.data() + vertex_region_offsets_[v + 1];
    }
    std::uint32_t fault_count = 0;
    for (;;) {
      std::uint32_t region = std::numeric_limits<std::uint32_t>::max();
      for (int k = 0; k < 3; ++k) {
        if (next[k] != end[k]) region = std::min(region, next[k]->region);
      }
      if (region == std::numeric_limits<std::uint32_t>::max()) break;
      Fault& fault = faults[fault_count++];
      fault = {region, 0.0f, 3};
      for (int k = 0; k < 3; ++k) {
        if (next[k] == end[k] || next[k]->region != region) continue;
        const VertexRegion& vr = *next[k]++;
        fault.rate += rate[k][vr.axis] * vr.weight * amounts_[vr.slot] * region_scale_[vr.region];
        fault.first_corner = std::min(fault.first_corner, k);
      }
    }
    // Sum of s_r g_r over the regions that lower q (negative), in the order the corners meet them.
    float pushing = 0;
    for (int k = 0; k < 3; ++k) {
      for (std::uint32_t j = 0; j < fault_count; ++j) {
        if (faults[j].first_corner == k) pushing += std::min(faults[j].rate, 0.0f);
      }
    }
    // Cross-axis terms and the lids' push off the eyeballs can fold a triangle that no single
    // region pushes: halve all its regions then, but only once it has turned over (q <= 0).
    // (A sliver, its limit negative, has turned over beyond its allowance; it aims at half of it.)
    const float limit = t.limit / rest_area2;
    if (!(pushing < 0) && q > std::min(0.0f, limit)) continue;
    const float target = limit > 0 ? kFoldTarget : 0.5f * limit;
    const bool linear = pushing < 0 && !last_round;
    const float alpha = linear ? std::clamp(1.0f - (target - q) / -pushing, 0.0f, 0.9f) : last_round ? 0.0f : 0.5f;
    for (std::uint32_t j = 0; j < fault_count; ++j) {
      const std::uint32_t r = faults[j].region;
      if (!linear || faults[j].rate < 0) next_scale[r] = std::min(next_scale[r], region_scale_[r] * alpha);
    }
  }
}

// (Written out rather than through DisplaceJob: the same sum, marking each vertex it moves.)
void FaceDeformer::redisplace(const Mesh& mesh, std::uint32_t chunk) {
  glm::vec3* local = local_positions_.data() + mesh.offset;
  std::uint8_t* dirty = vertex_dirty_.data() + mesh.offset;
  const InfluenceEntry* entries = entries_.data();
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    if (!region_stepped_[r]) continue;
    const RegionRef& ref = regions_[r];
    const float amount = region_step_[r];
    float* base = &local->x + ref.axis;
    // (Bounds in locals: the byte stores to dirty may alias anything, so the compiler would
    // reload them from memory every entry.)
    const std::uint32_t first = region_cuts_[r * (kChunks + 1) + chunk], last = region_cuts_[r * (kChunks + 1) + chunk + 1];
    for (std::uint32_t e = first; e < last; ++e) {
      const InfluenceEntry& entry = entries[e];
      base[3 * static_cast<std::size_t>(entry.vertex)] += entry.weight * amount;
      dirty[entry.vertex] = 1;
    }
  }
  // The lid vertices were pushed out of the eyeballs (not linear): this chunk's that a region just
  // moved are recomputed from rest. (The others hold what this would give them: displace() sums
  // the same terms in the same order at scale 1, or an earlier round recomputed them at today's
  // scales.)
  const std::uint32_t cut = mesh.cut_begin + chunk;
  if (lid_sum_cuts_[cut + 1] > lid_sum_cuts_[cut]) {
    for (std::uint32_t u = lid_sum_cuts_[cut]; u < lid_sum_cuts_[cut + 1]; ++u)
      lid_sums_[u] = rest_positions_[lid_sum_vertex_[u]];
    for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
      const float amount = amounts_[regions_[r].slot], scale = region_scale_[r];
      float* base = &lid_sums_.data()->x + regions_[r].axis;
      const std::uint32_t* lid_cuts = lid_entry_cuts_.data() + r * (kChunks + 1) + chunk;
      for (std::uint32_t j = lid_cuts[0]; j < lid_cuts[1]; ++j) {
        const LidEntry& entry = lid_entries_[j];
        base[3 * static_cast<std::size_t>(entry.sum)] += entry.weight * amount * scale;
      }
    }
    const std::uint8_t* moved = vertex_dirty_.data();
    for (std::uint32_t l = lid_cuts_[cut]; l < lid_cuts_[cut + 1]; ++l) {
      const std::uint32_t v = lid_vertices_[l].vertex;
      if (moved[v]) local_positions_[v] = lid_sums_[lid_sum_of_[l]];
    }
  }
  pushLidsOut(mesh, chunk, true);
}

void FaceDeformer::headTurn(std::uint32_t chunk) {
  const glm::mat3& rotation = head_rotation_;
  const glm::vec3 pivot = rigid_.neck_pivot;
#if defined(__SSE2__)
  // glm's pivot + R (p - pivot) and R n lane by lane, in its order (the same bits): R v is
  // (col0 v.x + col1 v.y) + col2 v.z. 16-byte loads (both local buffers have a padding vertex),
  // 12-byte stores (a 16-byte one would write the next vertex's x, maybe another chunk's).
  const auto column = [&](int c) { return _mm_setr_ps(rotation[c][0], rotation[c][1], rotation[c][2], 0.0f); };
  const __m128 col0 = column(0), col1 = column(1), col2 = column(2);
  const __m128 centre = _mm_setr_ps(pivot.x, pivot.y, pivot.z, 0.0f);
  const auto turn = [&](__m128 v) {
    const __m128 x = _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 0, 0, 0)), y = _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1)),
                 z = _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 2, 2, 2));
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(col0, x), _mm_mul_ps(col1, y)), _mm_mul_ps(col2, z));
  };
  const auto store = [](glm::vec3& out, __m128 v) {
    _mm_storel_pi(reinterpret_cast<__m64*>(&out.x), v);
    out.z = _mm_cvtss_f32(_mm_movehl_ps(v, v));
  };
  for (std::size_t i = head_cuts_[chunk]; i < head_cuts_[chunk + 1]; ++i) {
    store(posed_positions_[i], _mm_add_ps(centre, turn(_mm_sub_ps(_mm_loadu_ps(&local_positions_[i].x), centre))));
    store(posed_normals_[i], turn(_mm_loadu_ps(&local_normals_[i].x)));
  }
#else
  for (std::size_t i = head_cuts_[chunk]; i < head_cuts_[chunk + 1]; ++i) {
    posed_positions_[i] = pivot + rotation * (local_positions_[i] - pivot);
    posed_normals_[i] = rotation * local_normals_[i];
  }
#endif
}

void FaceDeformer::pushLidsOut(const Mesh& mesh, std::uint32_t chunk, bool only_dirty) {
  for (std::uint32_t l = lid_cuts_[mesh.cut_begin + chunk]; l < lid_cuts_[mesh.cut_begin + chunk + 1]; ++l) {
    const LidVertex& lid = lid_vertices_[l];
    if (only_dirty && !vertex_dirty_[lid.vertex]) continue;
    const glm::vec3 centre = lid.eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
    glm::vec3& p = local_positions_[lid.vertex];
    const float distance = glm::distance(p, centre);
    if (distance < lid.min_distance && distance > 0) p = centre + (p - centre) * (lid.min_distance / distance);
  }
}

void FaceDeformer::apply(const FapValues& faps) {
  const auto fap = [&](int number) { return finite(faps[static_cast<std::size_t>(number - 1)]); };
  std::fill(amounts_.begin(), amounts_.end(), 0.0f);
  for (const Term& term : terms_) amounts_[term.slot] += finite(faps[term.fap_index]) * term.scale;
  // FDPs on one vertex are one point: it moves by the mean of the FAPs that move it (0 = not moving).
  if (!shared_slots_.empty()) {
    for (std::uint32_t slot : shared_slots_) movers_[slot] = 0;
    for (const Term& term : terms_) movers_[term.slot] += finite(faps[term.fap_index]) != 0.0f;
    for (std::uint32_t slot : shared_slots_) amounts_[slot] /= static_cast<float>(std::max<std::uint8_t>(movers_[slot], 1));
  }
  guard_ = {};

  // Jaw: FAP 3 opens (a turn about x through the pivot), 14 thrusts (+z), 15 shifts (x, sign -1).
  glm::mat3 jaw_rotation(1.0f);
  glm::vec3 jaw_shift(0.0f);
  if (rigid_.has_jaw) {
    const FapInfo& open = fapInfo(3);
    const float drop = std::max(0.0f, fap(3)) * fapu_.of(open.unit);
    if (jaw_radius_ > 0) jaw_rotation = rotationX(drop / jaw_radius_);
    jaw_shift = glm::vec3(fap(15) * fapu_.of(FapUnit::kMw) * static_cast<float>(fapInfo(15).sign), 0.0f,
                          fap(14) * fapu_.of(FapUnit::kMns) * static_cast<float>(fapInfo(14).sign));
  }

  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    Mesh& mesh = meshes_[m];
    const bool tongue = static_cast<std::int32_t>(m) == rigid_.tongue_mesh;
    if (mesh.deformable) {
      if (tongue) {
        std::memcpy(local_normals_.data() + mesh.offset, rest_normals_.data() + mesh.offset,
                    mesh.size * sizeof(glm::vec3));
      }
      bool moved = false;
      for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
        region_scale_[r] = 1.0f;
        moved = moved || amounts_[regions_[r].slot] != 0.0f;
      }
      displace(mesh, tongue);
      if (moved || mesh.moved_last_frame || tongue) {
        // Parts riding on the skin copy its weights: guarding them apart would tear them off it.
        const bool guarded = fold_guard_ && (mesh.role == PartRole::kSkin || tongue);
        if (moved && guarded) {
          // After round 0, only the triangles around what the last round moved are tested again.
          bool faces_current = false;
          for (int round = 0; round <= kFoldRounds; ++round) {
            faces_current = true;
            if (updateFaces(mesh, true, round > 0) == 0) break;
            if (!limitFolds(mesh, round == kFoldRounds)) break;  // only near-folds that have not turned
            faces_current = false;
            guard_.rounds = round + 1;
          }
          if (!faces_current) updateFaces(mesh, false, true);  // the last round's moves
          std::memset(vertex_dirty_.data() + mesh.offset, 0, mesh.size);
        } else {
          updateFaces(mesh, false, false);
        }
        run(Pass::kNormals, &mesh);  // once, from the final positions
        if (guard_.rounds > 0) {
          for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
            if (region_scale_[r] < 1.0f) {
              ++guard_.limited_regions;
              guard_.smallest_scale = std::min(guard_.smallest_scale, region_scale_[r]);
            }
          }
        }
      }
      mesh.moved_last_frame = moved;
      if (tongue && rigid_.has_jaw && (jaw_rotation != glm::mat3(1.0f) || jaw_shift != glm::vec3(0.0f))) {
        for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
          local_positions_[i] = rigid_.jaw_pivot + jaw_rotation * (local_positions_[i] - rigid_.jaw_pivot) + jaw_shift;
          local_normals_[i] = jaw_rotation * local_normals_[i];
        }
      }
      continue;
    }
    switch (mesh.role) {
      case PartRole::kLowerTeeth:
      case PartRole::kTongue:  // a tongue without regions still follows the jaw
        if (rigid_.has_jaw) poseRigid(mesh, jaw_rotation, rigid_.jaw_pivot, jaw_shift);
        break;
      case PartRole::kLeftEye:
      case PartRole::kRightEye: {
        const bool left = mesh.role == PartRole::kLeftEye;
        if (!(left ? rigid_.has_left_eye : rigid_.has_right_eye)) break;
        const float yaw = fap(left ? 23 : 24) * Fapu::kAngle, pitch = fap(left ? 25 : 26) * Fapu::kAngle;
        const float thrust = fap(left ? 27 : 28) * fapu_.of(FapUnit::kEs);
        poseRigid(mesh, rotationY(yaw) * rotationX(pitch), left ? rigid_.left_eye_centre : rigid_.right_eye_centre,
                  glm::vec3(0, 0, thrust));
        break;
      }
      default: break;  // upper teeth, other, skin without regions: the head carries them
    }
  }

  // The head turns last, about the neck pivot.
  const float pitch = fap(48) * Fapu::kAngle, yaw = fap(49) * Fapu::kAngle, roll = fap(50) * Fapu::kAngle;
  head_turned_ = pitch != 0 || yaw != 0 || roll != 0;
  head_rotation_ = head_turned_ ? rotationY(yaw) * rotationX(pitch) * rotationZ(roll) : glm::mat3(1.0f);
  if (head_turned_) run(Pass::kHeadTurn, nullptr);
}

std::span<const glm::vec3> FaceDeformer::positions(std::size_t mesh) const {
  const Mesh& m = meshes_[mesh];
  return std::span(head_turned_ ? posed_positions_ : local_positions_).subspan(m.offset, m.size);
}

std::span<const glm::vec3> FaceDeformer::normals(std::size_t mesh) const {
  const Mesh& m = meshes_[mesh];
  return std::span(head_turned_ ? posed_normals_ : local_normals_).subspan(m.offset, m.size);
}

glm::vec3 FaceDeformer::featurePoint(FdpId id) const {
  const FeaturePoint* point = model_->find(id);
  assert(point && "face::FaceDeformer::featurePoint(): the model lacks this feature point");
  return positions(point->mesh)[point->vertex];
}

}  // namespace mien::face
