#include "speech/mfcc.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

#include "speech/audio_file.h"

namespace mien::speech {
namespace {

constexpr int kWindow = 400;  // samples: 25 ms at 16 kHz
constexpr int kFft = 512;
constexpr int kFilters = 26;
constexpr double kLowHz = 60, kHighHz = 7600;
constexpr double kPreEmphasis = 0.97;
constexpr double kLifter = 22;

double mel(double hz) {
  return 2595.0 * std::log10(1.0 + hz / 700.0);
}
double hzOfMel(double m) {
  return 700.0 * (std::pow(10.0, m / 2595.0) - 1.0);
}

// In-place iterative radix-2 FFT (Cooley–Tukey) of kFft points.
void fft(std::array<std::complex<double>, kFft>& x) {
  for (int i = 1, j = 0; i < kFft; ++i) {
    int bit = kFft >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(j)]);
  }
  for (int length = 2; length <= kFft; length <<= 1) {
    const double angle = -2 * std::numbers::pi / length;
    const std::complex<double> unit(std::cos(angle), std::sin(angle));
    for (int i = 0; i < kFft; i += length) {
      std::complex<double> w(1);
      for (int k = 0; k < length / 2; ++k) {
        auto& a = x[static_cast<std::size_t>(i + k)];
        auto& b = x[static_cast<std::size_t>(i + k + length / 2)];
        const std::complex<double> t = w * b;
        b = a - t;
        a += t;
        w *= unit;
      }
    }
  }
}

struct Tables {
  std::array<double, kWindow> hamming{};
  // Triangular filter f covers FFT bins [lo[f], hi[f]) with weights w[f][bin - lo[f]].
  std::array<int, kFilters> lo{}, hi{};
  std::array<std::array<double, kFft / 2 + 1>, kFilters> weight{};
  std::array<std::array<double, kFilters>, kMfccCepstra> dct{};
  Tables() {
    for (int n = 0; n < kWindow; ++n)
      hamming[static_cast<std::size_t>(n)] = 0.54 - 0.46 * std::cos(2 * std::numbers::pi * n / (kWindow - 1));
    std::array<double, kFilters + 2> centre{};
    for (int f = 0; f < kFilters + 2; ++f) {
      const double m = mel(kLowHz) + (mel(kHighHz) - mel(kLowHz)) * f / (kFilters + 1);
      centre[static_cast<std::size_t>(f)] = hzOfMel(m) * kFft / kMfccRate;  // in bins
    }
    for (int f = 0; f < kFilters; ++f) {
      const double left = centre[static_cast<std::size_t>(f)], mid = centre[static_cast<std::size_t>(f + 1)],
                   right = centre[static_cast<std::size_t>(f + 2)];
      lo[static_cast<std::size_t>(f)] = static_cast<int>(std::ceil(left));
      hi[static_cast<std::size_t>(f)] = static_cast<int>(std::floor(right)) + 1;
      for (int bin = lo[static_cast<std::size_t>(f)]; bin < hi[static_cast<std::size_t>(f)]; ++bin) {
        const double w = bin < mid ? (bin - left) / (mid - left) : (right - bin) / (right - mid);
        weight[static_cast<std::size_t>(f)][static_cast<std::size_t>(bin - lo[static_cast<std::size_t>(f)])] =
            std::max(0.0, w);
      }
    }
    for (int n = 0; n < kMfccCepstra; ++n) {
      const double lift = n == 0 ? 1.0 : 1.0 + kLifter / 2 * std::sin(std::numbers::pi * n / kLifter);
      for (int f = 0; f < kFilters; ++f) {
        dct[static_cast<std::size_t>(n)][static_cast<std::size_t>(f)] =
            lift * std::sqrt(2.0 / kFilters) * std::cos(std::numbers::pi * n * (f + 0.5) / kFilters);
      }
    }
  }
};

const Tables& tables() {
  static const Tables value;
  return value;
}

std::vector<float> toAnalysisRate(std::span<const std::int16_t> pcm, int sample_rate) {
  Audio audio{sample_rate, std::vector<std::int16_t>(pcm.begin(), pcm.end())};
  if (sample_rate != kMfccRate) audio = resampleAudio(audio, kMfccRate);
  std::vector<float> out(audio.pcm.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<float>(audio.pcm[i]) / 32768.0f;
  return out;
}

// The window of frame k (centred at k · step), pre-emphasised, zero outside the signal.
void window(const std::vector<float>& x, std::size_t k, double step, std::array<double, kWindow>& out) {
  const auto centre = static_cast<std::ptrdiff_t>(std::llround(static_cast<double>(k) * step * kMfccRate));
  const std::ptrdiff_t begin = centre - kWindow / 2;
  const auto at = [&](std::ptrdiff_t i) {
    return i >= 0 && i < static_cast<std::ptrdiff_t>(x.size())
               ? static_cast<double>(x[static_cast<std::size_t>(i)])
               : 0.0;
  };
  for (int n = 0; n < kWindow; ++n)
    out[static_cast<std::size_t>(n)] = at(begin + n) - kPreEmphasis * at(begin + n - 1);
}

std::size_t frameCount(std::size_t samples, double step) {
  return static_cast<std::size_t>(std::floor(static_cast<double>(samples) / kMfccRate / step)) + 1;
}

}  // namespace

MfccFrames computeMfcc(std::span<const std::int16_t> pcm, int sample_rate, double step, bool normalise) {
  const Tables& t = tables();
  const std::vector<float> x = toAnalysisRate(pcm, sample_rate);
  MfccFrames out;
  out.step = step;
  const std::size_t count = frameCount(x.size(), step);
  std::vector<float> cepstra(count * kMfccCepstra);
  std::array<double, kWindow> frame{};
  std::array<std::complex<double>, kFft> spectrum{};
  std::array<double, kFilters> log_energy{};
  for (std::size_t k = 0; k < count; ++k) {
    window(x, k, step, frame);
    spectrum.fill(0);
    for (int n = 0; n < kWindow; ++n)
      spectrum[static_cast<std::size_t>(n)] =
          frame[static_cast<std::size_t>(n)] * t.hamming[static_cast<std::size_t>(n)];
    fft(spectrum);
    for (int f = 0; f < kFilters; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      double energy = 0;
      for (int bin = t.lo[fi]; bin < t.hi[fi]; ++bin)
        energy += t.weight[fi][static_cast<std::size_t>(bin - t.lo[fi])] *
                  std::norm(spectrum[static_cast<std::size_t>(bin)]);
      log_energy[fi] = std::log(std::max(energy, 1e-10));
    }
    for (int n = 0; n < kMfccCepstra; ++n) {
      double c = 0;
      for (int f = 0; f < kFilters; ++f)
        c += t.dct[static_cast<std::size_t>(n)][static_cast<std::size_t>(f)] *
             log_energy[static_cast<std::size_t>(f)];
      cepstra[k * kMfccCepstra + static_cast<std::size_t>(n)] = static_cast<float>(c);
    }
  }
  // Deltas: d_k = Σ_{θ=1..2} θ (c_{k+θ} − c_{k−θ}) / (2 Σ θ²), edges repeated.
  out.rows.resize(count * kMfccWidth);
  const auto clampIndex = [&](std::ptrdiff_t i) {
    return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(count) - 1));
  };
  for (std::size_t k = 0; k < count; ++k) {
    for (int n = 0; n < kMfccCepstra; ++n) {
      const auto nn = static_cast<std::size_t>(n);
      out.rows[k * kMfccWidth + nn] = cepstra[k * kMfccCepstra + nn];
      double d = 0;
      for (int theta = 1; theta <= 2; ++theta) {
        const auto ki = static_cast<std::ptrdiff_t>(k);
        d += theta * (cepstra[clampIndex(ki + theta) * kMfccCepstra + nn] -
                      cepstra[clampIndex(ki - theta) * kMfccCepstra + nn]);
      }
      out.rows[k * kMfccWidth + kMfccCepstra + nn] = static_cast<float>(d / 10.0);
    }
  }
  if (normalise && count > 1) {
    for (int c = 0; c < kMfccWidth; ++c) {
      double mean = 0, square = 0;
      for (std::size_t k = 0; k < count; ++k) mean += out.rows[k * kMfccWidth + static_cast<std::size_t>(c)];
      mean /= static_cast<double>(count);
      for (std::size_t k = 0; k < count; ++k) {
        const double d = out.rows[k * kMfccWidth + static_cast<std::size_t>(c)] - mean;
        square += d * d;
      }
      const double deviation = std::sqrt(square / static_cast<double>(count)) + 1e-6;
      for (std::size_t k = 0; k < count; ++k) {
        float& v = out.rows[k * kMfccWidth + static_cast<std::size_t>(c)];
        v = static_cast<float>((v - mean) / deviation);
      }
    }
  }
  return out;
}

std::vector<float> frameLogEnergy(std::span<const std::int16_t> pcm, int sample_rate, double step) {
  const std::vector<float> x = toAnalysisRate(pcm, sample_rate);
  const std::size_t count = frameCount(x.size(), step);
  std::vector<float> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    const auto centre = static_cast<std::ptrdiff_t>(std::llround(static_cast<double>(k) * step * kMfccRate));
    double sum = 0;
    for (std::ptrdiff_t i = centre - kWindow / 2; i < centre + kWindow / 2; ++i) {
      if (i >= 0 && i < static_cast<std::ptrdiff_t>(x.size()))
        sum += double(x[static_cast<std::size_t>(i)]) * x[static_cast<std::size_t>(i)];
    }
    out[k] = static_cast<float>(10.0 * std::log10(std::max(sum / kWindow, 1e-10)));
  }
  return out;
}

}  // namespace mien::speech
