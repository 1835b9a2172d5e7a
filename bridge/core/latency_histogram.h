// Latencies in 10 µs bins up to 50 ms (the last bin holds the rest), for p50 / p99
// reports. No allocation; not thread-safe.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace quadmpc::bridge {

class LatencyHistogram {
 public:
  void Add(double seconds) {
    const double bin = std::clamp(seconds / kBinS, 0.0, static_cast<double>(kBins - 1));
    ++bins_[static_cast<int>(bin)];
    ++count_;
  }
  /// Upper edge of the bin holding quantile q in (0, 1] [s]; NaN without samples.
  double Quantile(double q) const {
    if (count_ == 0) return std::nan("");
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) return (i + 1) * kBinS;
    }
    return kBins * kBinS;
  }
  std::uint64_t count() const { return count_; }

 private:
  static constexpr double kBinS = 10e-6;
  static constexpr int kBins = 5000;
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
};

}  // namespace quadmpc::bridge
