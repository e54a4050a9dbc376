// Frame lateness of one session (protocol.md "Frame statistics"): how long after its tick's
// scheduled time each frame was handed to the transport, kept in a fixed histogram, so that
// counting a frame never allocates. Bins (in whole microseconds): 0.1 ms wide below 10 ms, 1 ms
// below 100 ms, 10 ms below 1 s, 100 ms below 10 s, and one bin for everything later. Quantiles
// are the upper edge of the bin that holds them (never below the true value, at most one bin
// width above it), capped by the exact maximum.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace mien::agent::serve {

class LatenessHistogram {
 public:
  // One frame `seconds` late; a negative value (a frame handed over before its time) counts as 0.
  void add(double seconds) {
    const std::int64_t us = seconds > 0.0 ? std::llround(seconds * 1e6) : 0;
    ++counts_[binOf(us)];
    ++count_;
    max_us_ = std::max(max_us_, us);
  }
  std::uint64_t count() const { return count_; }
  // Seconds: the latest frame.
  double max() const { return 1e-6 * static_cast<double>(max_us_); }
  // Seconds: the q-quantile (q in (0, 1]): the smallest bin edge at or below which at least
  // ceil(q * count) frames lie, or max() when that is smaller. 0 without frames.
  double quantile(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < kBins; ++bin) {
      seen += counts_[bin];
      if (seen >= rank) return 1e-6 * static_cast<double>(std::min(upperEdgeUs(bin), max_us_));
    }
    return max();
  }

 private:
  static constexpr std::size_t kBins = 100 + 90 + 90 + 90 + 1;
  static std::size_t binOf(std::int64_t us) {
    if (us < 10'000) return static_cast<std::size_t>(us / 100);
    if (us < 100'000) return 100 + static_cast<std::size_t>((us - 10'000) / 1'000);
    if (us < 1'000'000) return 190 + static_cast<std::size_t>((us - 100'000) / 10'000);
    if (us < 10'000'000) return 280 + static_cast<std::size_t>((us - 1'000'000) / 100'000);
    return kBins - 1;
  }
  // Exclusive upper edge of `bin`, microseconds; the last bin has none (the maximum stands in).
  static std::int64_t upperEdgeUs(std::size_t bin) {
    const auto i = static_cast<std::int64_t>(bin);
    if (bin < 100) return (i + 1) * 100;
    if (bin < 190) return 10'000 + (i - 99) * 1'000;
    if (bin < 280) return 100'000 + (i - 189) * 10'000;
    if (bin < 370) return 1'000'000 + (i - 279) * 100'000;
    return INT64_MAX;
  }

  std::array<std::uint32_t, kBins> counts_{};
  std::uint64_t count_ = 0;
  std::int64_t max_us_ = 0;
};

}  // namespace mien::agent::serve
