#pragma once
// Per-topic delivery latency: for each sample a reader takes, its reception time minus its
// source time (both stamped by Fast DDS with the machine's real-time clock, so the figure is
// meaningful between processes of one host, or hosts with synchronized clocks). It includes
// the middleware's queueing and the transport, not the time until the node takes the sample.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace reloc::dds {

class LatencyLog {
 public:
  void Add(std::int64_t ns) { samples_.push_back(ns); }
  std::size_t count() const { return samples_.size(); }

  // The q-quantile (0..1, nearest rank) in microseconds; 0 without samples.
  double QuantileUs(double q) const {
    if (samples_.empty()) return 0.0;
    std::vector<std::int64_t> sorted = samples_;
    const auto rank = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
    std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
    return static_cast<double>(sorted[rank]) / 1000.0;
  }

 private:
  std::vector<std::int64_t> samples_;
};

}  // namespace reloc::dds
