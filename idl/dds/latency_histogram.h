// Latencies of a real-time loop in 10 µs bins up to 50 ms (the last bin holds the rest),
// for p50 / p99 / max reports (the sim's answer latency, the service's stages, the
// bridge's). No allocation; not thread-safe.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace quadmpc::dds {

class LatencyHistogram {
 public:
  void Add(double seconds) {
    const double bin = std::clamp(seconds / kBinS, 0.0, static_cast<double>(kBins - 1));
    ++bins_[static_cast<int>(bin)];
    ++count_;
    max_ = std::max(max_, seconds);
  }
  /// Upper edge of the bin holding quantile q in (0, 1], at most the largest sample (the
  /// largest sample for the last bin) [s]; NaN without samples.
  double Quantile(double q) const {
    if (count_ == 0) return std::nan("");
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i];
      // The last bin holds everything beyond it: its quantile is the max, not its edge.
      if (seen >= rank) return i == kBins - 1 ? max_ : std::min((i + 1) * kBinS, max_);
    }
    return max_;
  }
  /// Largest sample [s]; NaN without samples.
  double max() const { return count_ > 0 ? max_ : std::nan(""); }
  std::uint64_t count() const { return count_; }
  /// Samples above `seconds` (bin resolution: those in bins wholly above it).
  std::uint64_t CountAbove(double seconds) const {
    const int first = static_cast<int>(
        std::clamp(std::ceil(seconds / kBinS), 0.0, static_cast<double>(kBins - 1)));
    std::uint64_t n = 0;
    for (int i = first; i < kBins; ++i) n += bins_[i];
    return n;
  }

 private:
  static constexpr double kBinS = 10e-6;
  static constexpr int kBins = 5000;
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace quadmpc::dds
