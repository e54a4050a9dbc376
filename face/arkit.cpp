// ARKit weights <-> FAPs; the model and the solve are described in arkit.h.
#include "face/arkit.h"

#include <algorithm>
#include <cctype>

namespace mien::face {

namespace {
constexpr std::size_t kFirstLowLevel = 2;  // FAP 3's index: FAPs 1 and 2 are high-level
}

std::optional<std::size_t> findArkitBlendshape(std::string_view name) {
  if (name.empty()) return std::nullopt;
  for (std::size_t b = 0; b < kArkitBlendshapeNames.size(); ++b) {
    const std::string_view canonical = kArkitBlendshapeNames[b];
    if (canonical.size() == name.size() && canonical.substr(1) == name.substr(1) &&
        std::tolower(static_cast<unsigned char>(name[0])) == canonical[0])
      return b;
  }
  return std::nullopt;
}

ArkitFapMap::ArkitFapMap(const ArkitFapRows& rows, const ArkitSolveOptions& options)
    : rows_(rows), options_(options) {
  for (std::size_t a = 0; a < kArkitBlendshapeCount; ++a) {
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
      double sum = 0;
      for (std::size_t k = kFirstLowLevel; k < kFapCount; ++k)
        sum += static_cast<double>(rows_[a][k]) * static_cast<double>(rows_[b][k]);
      gram_[a][b] = static_cast<float>(sum);
    }
  }
  double diagonal = 0;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) diagonal += gram_[b][b];
  scale_ = static_cast<float>(diagonal / kArkitBlendshapeCount);
  if (!(scale_ > 0)) scale_ = 1;  // an all-zero map: the ridge alone, weights 0
  const float damping = (std::max(options_.ridge, 0.0f) + std::max(options_.temporal, 0.0f)) * scale_;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) gram_[b][b] += damping;
}

bool ArkitFapMap::weightsToFaps(std::span<const float> weights, std::span<float> faps) const {
  if (weights.size() != kArkitBlendshapeCount || faps.size() != kFapCount) return false;
  std::fill(faps.begin(), faps.end(), 0.0f);
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    const float w = weights[b];
    if (w == 0) continue;
    for (std::size_t k = kFirstLowLevel; k < kFapCount; ++k) faps[k] += w * rows_[b][k];
  }
  return true;
}

bool ArkitFapMap::fapsToWeights(std::span<const float> faps, std::span<float> weights,
                                ArkitSolveState& state) const {
  if (faps.size() != kFapCount || weights.size() != kArkitBlendshapeCount) return false;
  // The right-hand side A^T f + temporal d w_prev.
  std::array<float, kArkitBlendshapeCount> rhs{};
  const float pull = std::max(options_.temporal, 0.0f) * scale_;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    float sum = 0;
    for (std::size_t k = kFirstLowLevel; k < kFapCount; ++k) sum += rows_[b][k] * faps[k];
    rhs[b] = sum + pull * state.previous[b];
  }
  ArkitWeights w = state.previous;
  for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
      float off = 0;
      const auto& row = gram_[b];
      if (!(row[b] > 0)) {  // moves no FAP and nothing damps it (ridge and temporal 0)
        w[b] = 0;
        continue;
      }
      for (std::size_t c = 0; c < kArkitBlendshapeCount; ++c) off += row[c] * w[c];
      off -= row[b] * w[b];
      w[b] = std::clamp((rhs[b] - off) / row[b], 0.0f, 1.0f);
    }
  }
  std::copy(w.begin(), w.end(), weights.begin());
  state.previous = w;
  return true;
}

OculusVisemeWeights oculusVisemeWeights(const ArkitFapMap& map,
                                        std::span<const FapValues, kOculusVisemeCount> mpeg4_targets) {
  OculusVisemeWeights out{};
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) {
    ArkitFapRows rows = map.rows();
    for (FapValues& row : rows) {
      for (std::size_t k = 0; k < kFapCount; ++k) {
        if (mpeg4_targets[v][k] == 0) row[k] = 0;
      }
    }
    ArkitSolveOptions options = map.options();
    options.temporal = 0;
    const ArkitFapMap masked(rows, options);
    ArkitSolveState state;
    masked.fapsToWeights(mpeg4_targets[v], out[v], state);
  }
  return out;
}

}  // namespace mien::face
