#pragma once
// What dds-ping and dds-echo-bare print for one payload size: one-way latency (round trip / 2)
// p50, p90, p99 and max in us, as a table row and as a JSON object.

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <ostream>
#include <vector>

namespace reloc {

// A Scan of n returns serializes to about 4 (encapsulation) + 28 (header) + 8 + 4 + 16 n bytes.
inline constexpr std::size_t kScanOverhead = 44;
inline constexpr std::size_t kReturnBytes = 16;

// The returns a Scan needs to serialize to about `bytes`.
inline std::size_t ReturnsFor(std::size_t bytes) {
  return bytes > kScanOverhead ? (bytes - kScanOverhead) / kReturnBytes : 0;
}

inline double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

inline constexpr const char* kRoundTripTableHeader =
    "   bytes   samples   p50 us   p90 us   p99 us   max us   (one way: round trip / 2)\n";

// Prints the row of one size to `table` and appends its JSON object to `json` (`first`: no comma).
inline void ReportSize(std::size_t bytes,
                       const std::vector<double>& one_way_us,
                       bool first,
                       std::ostream& table,
                       std::ostream& json) {
  const double p50 = Percentile(one_way_us, 0.5), p90 = Percentile(one_way_us, 0.9),
               p99 = Percentile(one_way_us, 0.99), max = Percentile(one_way_us, 1.0);
  table << fmt::format("{:>8} {:>9} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f}\n",
                       bytes,
                       one_way_us.size(),
                       p50,
                       p90,
                       p99,
                       max);
  json << (first ? "" : ", ") << "{\"bytes\": " << bytes << ", \"samples\": " << one_way_us.size()
       << ", \"p50_us\": " << p50 << ", \"p90_us\": " << p90 << ", \"p99_us\": " << p99
       << ", \"max_us\": " << max << "}";
}

}  // namespace reloc
