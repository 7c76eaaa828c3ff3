#pragma once
// One tracked object (landmark or mover) in the detector's odometry frame: a constant-velocity
// Kalman filter on x = [p; v] (position and velocity, 2-D each).
//
//   predict:  x <- F x,  P <- F P F^T + Q,   F = [I  dt I; 0  I],
//             Q = q [dt^3/3 I  dt^2/2 I; dt^2/2 I  dt I]   (white acceleration, q = sigma_a^2)
//   update:   S = P_pp + R,  K = P H^T S^-1,  x <- x + K (z - p),  P <- (I - K H) P,  H = [I 0]
//
// A track is moving when its speed is both above a threshold and significant:
// |v| > v_min and v^T P_vv^-1 v > chi2 (the velocity is unlikely to be zero given its covariance).

#include <Eigen/Core>
#include <Eigen/Dense>
#include <cstdint>

namespace reloc::detector {

class Track {
 public:
  Track(std::uint32_t id,
        const Eigen::Vector2d& position,
        const Eigen::Matrix2d& position_cov,
        double initial_speed_sigma_mps,
        std::int64_t stamp_ns = 0);

  void Predict(double dt_s, double accel_sigma_mps2);
  void Update(const Eigen::Vector2d& position,
              const Eigen::Matrix2d& position_cov,
              std::int64_t stamp_ns = 0);
  void Miss() { ++misses_; }

  // Squared Mahalanobis distance of a measured position from the prediction.
  double MahalanobisSquared(const Eigen::Vector2d& position,
                            const Eigen::Matrix2d& position_cov) const;
  // v^T P_vv^-1 v: how significantly the velocity differs from zero.
  double SpeedSignificance() const;

  // A NaN speed or significance counts as moving: never pass what cannot be judged.
  bool IsMoving(double speed_threshold_mps, double chi2) const {
    return !(speed() <= speed_threshold_mps) && !(SpeedSignificance() <= chi2);
  }

  std::uint32_t id() const { return id_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }
  double speed() const { return x_.tail<2>().norm(); }
  const Eigen::Matrix4d& covariance() const { return p_; }
  std::uint32_t sightings() const { return sightings_; }
  std::uint32_t misses() const { return misses_; }
  // The track as a static point: the information-weighted mean of its sightings and its
  // covariance (what the ego-motion correction anchors to; the constant-velocity estimate would
  // let the frame drift along with the tracks' estimated velocities).
  Eigen::Vector2d static_position() const { return static_info_.ldlt().solve(static_vector_); }
  Eigen::Matrix2d static_covariance() const { return static_info_.inverse(); }
  // Stamps of the first and the latest sighting.
  std::int64_t first_seen_ns() const { return first_seen_ns_; }
  std::int64_t last_seen_ns() const { return last_seen_ns_; }
  double span_s() const { return static_cast<double>(last_seen_ns_ - first_seen_ns_) * 1e-9; }

 private:
  std::uint32_t id_;
  Eigen::Vector4d x_;
  Eigen::Matrix4d p_;
  std::uint32_t sightings_ = 1;
  std::uint32_t misses_ = 0;  // consecutive
  Eigen::Matrix2d static_info_;
  Eigen::Vector2d static_vector_;
  std::int64_t first_seen_ns_ = 0;
  std::int64_t last_seen_ns_ = 0;
};

}  // namespace reloc::detector
