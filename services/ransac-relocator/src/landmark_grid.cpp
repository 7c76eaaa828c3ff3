#include "reloc/relocator/landmark_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reloc::relocator {

LandmarkGrid::LandmarkGrid(const std::vector<Eigen::Vector2d>& landmarks,
                           const Box2& bounds,
                           double radius_m)
    : bounds_(bounds), radius_(radius_m), points_(landmarks) {
  if (!(radius_m > 0.0) || !(bounds.Width() > 0.0) || !(bounds.Height() > 0.0)) {
    throw std::invalid_argument("LandmarkGrid: radius and bounds must be positive");
  }
  radius2_ = static_cast<float>(radius_m * radius_m);
  inverse_cell_ = 1.0 / radius_m;
  const double nx = std::max(1.0, std::ceil(bounds.Width() * inverse_cell_));
  const double ny = std::max(1.0, std::ceil(bounds.Height() * inverse_cell_));
  if (!(nx * ny <= static_cast<double>(1u << 28))) {
    throw std::invalid_argument("LandmarkGrid: too many cells");  // checked before the casts
  }
  nx_ = static_cast<int>(nx);
  ny_ = static_cast<int>(ny);
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  std::vector<std::uint32_t> cell_of(landmarks.size(), UINT32_MAX);
  start_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    const Eigen::Vector2d& p = landmarks[k];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !bounds.Contains(p)) continue;
    const int cx = std::min(nx_ - 1, static_cast<int>((p.x() - bounds.min_x_m) * inverse_cell_));
    const int cy = std::min(ny_ - 1, static_cast<int>((p.y() - bounds.min_y_m) * inverse_cell_));
    cell_of[k] = static_cast<std::uint32_t>(cy) * nx_ + cx;
    ++start_[cell_of[k] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  count_ = start_[cells];
  xy_.resize(2 * count_);
  index_.resize(count_);
  occupied_.assign((cells + 63) / 64, 0);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    if (cell_of[k] == UINT32_MAX) continue;
    const std::uint32_t slot = fill[cell_of[k]]++;
    xy_[2 * slot] = static_cast<float>(landmarks[k].x() - bounds.min_x_m);
    xy_[2 * slot + 1] = static_cast<float>(landmarks[k].y() - bounds.min_y_m);
    index_[slot] = static_cast<std::uint32_t>(k);
    occupied_[cell_of[k] >> 6] |= std::uint64_t{1} << (cell_of[k] & 63);
  }
}

int LandmarkGrid::Nearest(double x, double y, double max_distance_m) const {
  int best = -1;
  double best_d2 = max_distance_m * max_distance_m;
  ForEachWithin(x, y, std::min(max_distance_m, radius_), [&](int k) {
    const double d2 = (points_[k] - Eigen::Vector2d(x, y)).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && k < best)) {
      best_d2 = d2;
      best = k;
    }
  });
  return best;
}

std::size_t LandmarkGrid::memory_bytes() const {
  return start_.size() * sizeof(std::uint32_t) + xy_.size() * sizeof(float) +
         index_.size() * sizeof(std::uint32_t) + occupied_.size() * sizeof(std::uint64_t) +
         points_.size() * sizeof(Eigen::Vector2d);
}

}  // namespace reloc::relocator
