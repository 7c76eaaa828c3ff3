#include "reloc/relocator/rigid_fit.h"

#include <cmath>

namespace reloc::relocator {

bool FitRigid2d(const Eigen::Vector2d* from,
                const Eigen::Vector2d* to,
                std::size_t count,
                Pose2* to_from_from) {
  if (count < 2) return false;
  Eigen::Vector2d mean_from = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_to = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    mean_from += from[k];
    mean_to += to[k];
  }
  mean_from /= static_cast<double>(count);
  mean_to /= static_cast<double>(count);
  // theta = atan2(sum cross(a, b), sum dot(a, b)) over the centred pairs minimises the squared
  // residual of b - R(theta) a.
  double dot = 0.0, cross = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d a = from[k] - mean_from;
    const Eigen::Vector2d b = to[k] - mean_to;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
  }
  if (!(std::hypot(dot, cross) > 1e-12)) return false;
  const double theta = std::atan2(cross, dot);
  const Pose2 rotation(0.0, 0.0, theta);
  *to_from_from = Pose2(mean_to - rotation * mean_from, theta);
  return true;
}

}  // namespace reloc::relocator
