#include "reloc/detector/track.h"

#include <Eigen/Dense>

namespace reloc::detector {

Track::Track(std::uint32_t id,
             const Eigen::Vector2d& position,
             const Eigen::Matrix2d& position_cov,
             double initial_speed_sigma_mps,
             std::int64_t stamp_ns)
    : id_(id), first_seen_ns_(stamp_ns), last_seen_ns_(stamp_ns) {
  x_ << position, 0.0, 0.0;
  static_info_ = position_cov.inverse();
  static_vector_ = static_info_ * position;
  p_.setZero();
  p_.topLeftCorner<2, 2>() = position_cov;
  p_.bottomRightCorner<2, 2>() =
      Eigen::Matrix2d::Identity() * initial_speed_sigma_mps * initial_speed_sigma_mps;
}

void Track::Predict(double dt_s, double accel_sigma_mps2) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f.topRightCorner<2, 2>() = Eigen::Matrix2d::Identity() * dt_s;
  const double q = accel_sigma_mps2 * accel_sigma_mps2;
  Eigen::Matrix4d noise;
  const Eigen::Matrix2d i = Eigen::Matrix2d::Identity();
  noise << q * dt_s * dt_s * dt_s / 3.0 * i, q * dt_s * dt_s / 2.0 * i,  //
      q * dt_s * dt_s / 2.0 * i, q * dt_s * i;
  x_ = f * x_;
  p_ = f * p_ * f.transpose() + noise;
}

void Track::Update(const Eigen::Vector2d& position,
                   const Eigen::Matrix2d& position_cov,
                   std::int64_t stamp_ns) {
  const Eigen::Matrix2d s = p_.topLeftCorner<2, 2>() + position_cov;
  const Eigen::Matrix<double, 4, 2> k = p_.leftCols<2>() * s.inverse();
  x_ += k * (position - x_.head<2>());
  p_ -= k * p_.topRows<2>();
  p_ = 0.5 * (p_ + p_.transpose());  // keep it symmetric against rounding
  const Eigen::Matrix2d w = position_cov.inverse();
  static_info_ += w;
  static_vector_ += w * position;
  ++sightings_;
  misses_ = 0;
  last_seen_ns_ = stamp_ns;
}

double Track::MahalanobisSquared(const Eigen::Vector2d& position,
                                 const Eigen::Matrix2d& position_cov) const {
  const Eigen::Matrix2d s = p_.topLeftCorner<2, 2>() + position_cov;
  const Eigen::Vector2d innovation = position - x_.head<2>();
  return innovation.dot(s.inverse() * innovation);
}

double Track::SpeedSignificance() const {
  const Eigen::Vector2d v = x_.tail<2>();
  return v.dot(p_.bottomRightCorner<2, 2>().inverse() * v);
}

}  // namespace reloc::detector
