#include "reloc/seif/landmark_record.h"

#include <algorithm>

namespace reloc::seif {

void LandmarkRecord::Observe(const Eigen::Vector2d& point,
                             double t_s,
                             const Eigen::Vector2d& odometry_variance,
                             double travelled_m) {
  const double t = t_s - first_t_s;
  ++observations;
  last_t_s = std::max(last_t_s, t_s);
  st += t;
  stt += t * t;
  sp += point;
  stp += t * point;
  odometry_variance_at_last = odometry_variance;
  travelled_at_last_m = travelled_m;
}

bool LandmarkRecord::Drifting(double speed_mps, double chi2, double position_variance) const {
  if (speed_mps <= 0.0 || observations < 3) return false;
  const double n = static_cast<double>(observations);
  const double var_t = stt - st * st / n;  // sum of squared time deviations
  if (!(var_t > 0.0)) return false;
  const Eigen::Vector2d v = (stp - st * sp / n) / var_t;
  // The fitted velocity's variance is sigma^2 / sum (t - mean t)^2 per axis.
  const double significance = v.squaredNorm() * var_t / position_variance;
  return v.norm() > speed_mps && significance > chi2;
}

}  // namespace reloc::seif
