#pragma once
// What the local mapper keeps of each filter landmark besides its estimate: when it was first
// and last observed, the least-squares motion of its observed positions against time (the drift
// test: a landmark whose positions move is not static), and whether it is still in the map.
// No DDS.

#include <Eigen/Core>
#include <cstdint>

namespace reloc::seif {

struct LandmarkRecord {
  std::uint64_t first_seq = 0;
  std::uint32_t observations = 0;
  double first_t_s = 0.0, last_t_s = 0.0;
  // Sums for the least-squares velocity of the observed positions against time (t from
  // first_t_s): n = observations.
  double st = 0.0, stt = 0.0;
  Eigen::Vector2d sp = Eigen::Vector2d::Zero(), stp = Eigen::Vector2d::Zero();
  bool alive = true;  // false: merged into another, or drifting
  // The mapper's dead-reckoning variance accumulated up to the last observation, and the
  // distance the robot had travelled by then.
  Eigen::Vector2d odometry_variance_at_last = Eigen::Vector2d::Zero();
  double travelled_at_last_m = 0.0;

  LandmarkRecord(std::uint64_t seq,
                 double t_s,
                 const Eigen::Vector2d& odometry_variance,
                 double travelled_m = 0.0)
      : first_seq(seq),
        first_t_s(t_s),
        last_t_s(t_s),
        odometry_variance_at_last(odometry_variance),
        travelled_at_last_m(travelled_m) {}

  // One observation: the return's point in the local frame at time t_s.
  void Observe(const Eigen::Vector2d& point,
               double t_s,
               const Eigen::Vector2d& odometry_variance,
               double travelled_m = 0.0);
  // Whether the fitted velocity is above speed_mps and significant at chi2, each observed
  // position having (at least) position_variance per axis. False before 3 observations, or with
  // speed_mps <= 0 (no test).
  bool Drifting(double speed_mps, double chi2, double position_variance) const;
  // Time between the first and the latest observation.
  double span_s() const { return last_t_s - first_t_s; }
};

}  // namespace reloc::seif
