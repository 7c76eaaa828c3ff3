#pragma once
// What the files of the incremental RANSAC share besides the class: constants and small helpers
// (private to the relocator's sources).

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>

namespace reloc::relocator::internal {

using Clock = std::chrono::steady_clock;

// A triple thinner than this (its least height) fixes the rotation poorly: not used.
inline constexpr double kMinTriangleHeightM = 0.5;
// Draws of triples per requested triple before a feature gives up (few covisible features).
inline constexpr int kTripleAttempts = 16;
// Depth- and breadth-first skip uninformative pairs; their work per viewpoint is bounded by this
// many tries per pair of the budget.
inline constexpr std::uint64_t kTriesPerPair = 64;
// Refinement: re-association rounds over the inliers of the best hypothesis.
inline constexpr int kRefineRounds = 2;
// The inlier grid's size limit (4 bytes of offsets per cell): 2^28 cells, 1 GB, e.g. 4900 km^2 at
// r = 0.3 m. A larger mapped area is refused, not allocated.
inline constexpr double kMaxGridCells = 268435456.0;

inline double ElapsedMs(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

inline bool Finite(const Eigen::Vector2d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

inline std::uint64_t PairKey(std::uint32_t h, std::uint32_t slot) {
  return (static_cast<std::uint64_t>(h) << 32) | slot;
}

}  // namespace reloc::relocator::internal
