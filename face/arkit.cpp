// ARKit weights <-> FAPs; the model and the solve are described in arkit.h.
#include "face/arkit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>

#include "config/error.h"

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

namespace {

constexpr std::size_t kN = kArkitBlendshapeCount;
constexpr std::size_t kJawOpen = 17;    // kArkitBlendshapeNames[17]
constexpr std::size_t kOpenJawFap = 2;  // FAP 3's index

// Factors the leading n x n block of `a` (row-major, stride kN) as L L^T (Cholesky), overwriting its
// lower triangle with L. False when that block is not positive definite. Written here, not
// taken from Eigen: mien::face is also built to WebAssembly (web/) and depends on GLM alone.
bool cholesky(std::array<double, kN * kN>& a, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * kN + j];
    for (std::size_t p = 0; p < j; ++p) d -= a[j * kN + p] * a[j * kN + p];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    a[j * kN + j] = d;
    for (std::size_t i = j + 1; i < n; ++i) {
      double v = a[i * kN + j];
      for (std::size_t p = 0; p < j; ++p) v -= a[i * kN + p] * a[j * kN + p];
      a[i * kN + j] = v / d;
    }
  }
  return true;
}

// Solves L L^T x = b over the leading n entries of `z`, which holds b on entry and x on return; `l`
// holds L as cholesky() wrote it.
void choleskySolve(const std::array<double, kN * kN>& l, std::size_t n, std::array<double, kN>& z) {
  for (std::size_t i = 0; i < n; ++i) {
    double v = z[i];
    for (std::size_t p = 0; p < i; ++p) v -= l[i * kN + p] * z[p];
    z[i] = v / l[i * kN + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    double v = z[i];
    for (std::size_t p = i + 1; p < n; ++p) v -= l[p * kN + i] * z[p];
    z[i] = v / l[i * kN + i];
  }
}

// min 1/2 x^T H x - b^T x over 0 <= x_i <= 1, H (n x n, row-major, stride kN) symmetric positive
// definite, from x (clamped into the box): the primal active-set method (Nocedal and Wright,
// Numerical Optimization, 2nd ed. 2006, Algorithm 16.3). Each iteration solves the free variables'
// equality-constrained optimum, steps toward it until a bound blocks (that variable is then held
// at the bound), and at a face's optimum frees the held variable whose multiplier has the wrong
// sign (the largest); none: the KKT conditions hold and x is the optimum. The cost falls at every
// step, so no face of the box is visited twice and the method ends in finitely many steps; the
// iteration limit only guards rounding. Returns the iterations used, or 0 when the limit was hit
// or a face's H_FF was singular (x then is the last feasible point, a lower cost than the start).
int solveUnitBox(const std::array<double, kN * kN>& h, const std::array<double, kN>& b, std::size_t n,
                 std::array<double, kN>& x) {
  enum : std::uint8_t { kFree, kAtZero, kAtOne };
  std::array<std::uint8_t, kN> status{};
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::clamp(x[i], 0.0, 1.0);
    status[i] = x[i] <= 0 ? kAtZero : x[i] >= 1 ? kAtOne : kFree;
    scale = std::max(scale, h[i * kN + i]);
  }
  const double tolerance = 1e-12 * scale;  // a multiplier this small is 0
  std::array<double, kN * kN> factor;
  std::array<double, kN> z;
  std::array<std::size_t, kN> free_vars;
  const int limit = static_cast<int>(4 * n + 16);
  for (int iteration = 1; iteration <= limit; ++iteration) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (status[i] == kFree) free_vars[m++] = i;
    // The face's optimum: H_FF z = b_F - H_FB x_B.
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t i = free_vars[r];
      double v = b[i];
      for (std::size_t j = 0; j < n; ++j)
        if (status[j] != kFree) v -= h[i * kN + j] * x[j];
      z[r] = v;
      for (std::size_t c = 0; c <= r; ++c) factor[r * kN + c] = h[i * kN + free_vars[c]];
    }
    if (m > 0) {
      if (!cholesky(factor, m)) return 0;
      choleskySolve(factor, m, z);
    }
    // The longest step toward it inside the box, and the bound that blocks it.
    double step = 1;
    std::size_t blocking = n;
    double bound = 0;
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t i = free_vars[r];
      if (z[r] < 0 && x[i] / (x[i] - z[r]) < step) step = x[i] / (x[i] - z[r]), blocking = i, bound = 0;
      if (z[r] > 1 && (1 - x[i]) / (z[r] - x[i]) < step)
        step = (1 - x[i]) / (z[r] - x[i]), blocking = i, bound = 1;
    }
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t i = free_vars[r];
      x[i] = blocking == n ? z[r] : std::clamp(x[i] + step * (z[r] - x[i]), 0.0, 1.0);
    }
    if (blocking != n) {
      x[blocking] = bound;
      status[blocking] = bound == 0 ? kAtZero : kAtOne;
      continue;
    }
    // At the face's optimum: a held variable whose gradient points into the box is freed.
    std::size_t release = n;
    double worst = tolerance;
    for (std::size_t i = 0; i < n; ++i) {
      if (status[i] == kFree) continue;
      double gradient = -b[i];
      for (std::size_t j = 0; j < n; ++j) gradient += h[i * kN + j] * x[j];
      const double wrong = status[i] == kAtZero ? -gradient : gradient;
      if (wrong > worst) worst = wrong, release = i;
    }
    if (release == n) return iteration;
    status[release] = kFree;
  }
  return 0;
}

}  // namespace

ArkitFapMap::ArkitFapMap(const ArkitFapRows& rows, const ArkitSolveOptions& options)
    : rows_(rows), options_(options) {
  double diagonal = 0;
  for (std::size_t b = 0; b < kN; ++b)
    for (std::size_t k = kFirstLowLevel; k < kFapCount; ++k)
      diagonal += static_cast<double>(rows_[b][k]) * static_cast<double>(rows_[b][k]);
  scale_ = diagonal / kN;
  if (!(scale_ > 0)) scale_ = 1;  // an all-zero map: the ridge alone, weights 0
  const double damping = (std::max(options_.ridge, 0.0f) + std::max(options_.temporal, 0.0f)) * scale_;
  // Stage 0: jawOpen on open_jaw (jaw_open_first), else empty. Stage 1: the rest on the rest.
  for (std::size_t k = kFirstLowLevel; k < kFapCount; ++k) {
    const bool jaw = options_.jaw_open_first && k == kOpenJawFap;
    stages_[0].faps[k] = jaw;
    stages_[1].faps[k] = !jaw;
  }
  for (std::size_t b = 0; b < kN; ++b) {
    Stage& stage = stages_[options_.jaw_open_first && b == kJawOpen ? 0 : 1];
    double self = damping;
    for (std::size_t k = 0; k < kFapCount; ++k)
      if (stage.faps[k]) self += static_cast<double>(rows_[b][k]) * static_cast<double>(rows_[b][k]);
    if (self > 0) stage.shapes[stage.count++] = b;  // else the blendshape moves nothing there: weight 0
  }
  for (Stage& stage : stages_) {
    for (std::size_t r = 0; r < stage.count; ++r) {
      for (std::size_t c = 0; c < stage.count; ++c) {
        double sum = r == c ? damping : 0.0;
        for (std::size_t k = 0; k < kFapCount; ++k) {
          if (stage.faps[k])
            sum += static_cast<double>(rows_[stage.shapes[r]][k]) *
                   static_cast<double>(rows_[stage.shapes[c]][k]);
        }
        stage.gram[r * kN + c] = sum;
      }
    }
  }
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
  const double pull = std::max(options_.temporal, 0.0f) * scale_;
  ArkitWeights w{};
  std::array<double, kFapCount> target;
  for (std::size_t k = 0; k < kFapCount; ++k) target[k] = faps[k];
  state.converged = true;
  for (const Stage& stage : stages_) {
    std::array<double, kN> rhs, x;
    for (std::size_t r = 0; r < stage.count; ++r) {
      const std::size_t b = stage.shapes[r];
      double sum = 0;
      for (std::size_t k = 0; k < kFapCount; ++k)
        if (stage.faps[k]) sum += static_cast<double>(rows_[b][k]) * target[k];
      rhs[r] = sum + pull * state.previous[b];
      x[r] = state.previous[b];  // the warm start
    }
    if (stage.count > 0 && solveUnitBox(stage.gram, rhs, stage.count, x) == 0) state.converged = false;
    // The next stage explains what this one leaves.
    for (std::size_t r = 0; r < stage.count; ++r) {
      const std::size_t b = stage.shapes[r];
      w[b] = static_cast<float>(x[r]);
      for (std::size_t k = 0; k < kFapCount; ++k) target[k] -= x[r] * static_cast<double>(rows_[b][k]);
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

VisemeBlendFit::VisemeBlendFit(std::span<const float> targets, std::size_t dimension, float ridge)
    : targets_(targets.begin(), targets.end()), dimension_(dimension) {
  if (targets.size() != dimension * kOculusVisemeCount) {
    throw RuntimeError(errorText("face::VisemeBlendFit", "targets",
                                 std::to_string(dimension * kOculusVisemeCount) + " values",
                                 std::to_string(targets.size())));
  }
  double diagonal = 0;
  for (std::size_t a = 0; a < kOculusVisemeCount; ++a) {
    for (std::size_t b = 0; b < kOculusVisemeCount; ++b) {
      double sum = 0;
      for (std::size_t k = 0; k < dimension; ++k)
        sum += static_cast<double>(targets_[a * dimension + k]) * targets_[b * dimension + k];
      gram_[a][b] = static_cast<float>(sum);
    }
    diagonal += gram_[a][a];
  }
  const float damping = ridge * static_cast<float>(diagonal / kOculusVisemeCount);
  for (std::size_t a = 0; a < kOculusVisemeCount; ++a) gram_[a][a] += damping;
}

bool VisemeBlendFit::solve(std::span<const float> frame, std::span<float, kOculusVisemeCount> weights) const {
  if (frame.size() != dimension_ || dimension_ == 0) return false;
  std::array<float, kOculusVisemeCount> rhs{};
  for (std::size_t a = 0; a < kOculusVisemeCount; ++a) {
    float sum = 0;
    for (std::size_t k = 0; k < dimension_; ++k) sum += targets_[a * dimension_ + k] * frame[k];
    rhs[a] = sum;
  }
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (std::size_t a = 0; a < kOculusVisemeCount; ++a) {
      if (!(gram_[a][a] > 0)) {  // every target zero
        weights[a] = 0;
        continue;
      }
      float residual = rhs[a];
      for (std::size_t b = 0; b < kOculusVisemeCount; ++b)
        if (b != a) residual -= gram_[a][b] * weights[b];
      weights[a] = std::clamp(residual / gram_[a][a], 0.0f, 1.0f);
    }
  }
  return true;
}

}  // namespace mien::face
