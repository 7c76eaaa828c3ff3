#pragma once
// The odometry model of a recorded dataset, measured against its motion capture: what the
// scenario's odometry section should say for the data (the player reports, with every step
// between two viewpoints, sigma_theta^2 = (rotation_sigma_ratio |dtheta|)^2 +
// heading_sigma_rad_per_sqrt_m^2 d and sigma_forward = sigma_lateral = translation_sigma_ratio d,
// d the step's length). The steps are the player's: from one camera frame to the next (the
// measurements of one time stamp, within frame_tolerance_s), the velocities integrated exactly.
// Consecutive steps are grouped into windows of at least window_s seconds; per window, the
// odometry's motion is compared with the motion capture's (both in the robot frame at the
// window's start):
//   heading error   e = true dtheta - odometry dtheta; its expected square under the model is
//                   rotation_sigma_ratio^2 sum(dtheta_i^2) + heading_sigma^2 sum(d_i), so the two
//                   are fitted by weighted least squares on e^2 (weights 1 / predicted^2, the
//                   Gaussian's, iterated; non-negative), windows beyond 5 predicted sigmas left
//                   out of the final fit (gross errors: a motion-capture dropout);
//   forward error   the error of the window's end along the odometry's direction of travel:
//                   translation_sigma_ratio^2 = mean(e_f^2 / sum(d_i^2)), trimmed alike (the
//                   lateral error is mostly the heading's, which the heading term carries);
//   systematic      the turn-rate and forward-speed scales (least squares of the true rotation
//                   on the odometry's, of the true distance on the odometry's, windows turning
//                   less than pi/2): reported, not applied (the player plays the data as
//                   recorded).
// The window length is the horizon the model is made to hold over: the filter predicts over
// stretches without a landmark in view, seconds to a minute, and a per-step random walk fitted
// over 2 s windows understates a turn-rate bias that accumulates over 30. No DDS.

#include <cstdint>
#include <ostream>
#include <vector>

#include "reloc/dataset/mrclam.h"

namespace reloc::dataset {

struct OdometryModelFit {
  double window_s = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t windows = 0;
  std::uint64_t trimmed_windows = 0;  // beyond 5 predicted sigmas, heading or forward
  double rotation_sigma_ratio = 0.0;
  double heading_sigma_rad_per_sqrt_m = 0.0;
  double translation_sigma_ratio = 0.0;
  // The share of the (untrimmed) windows whose heading error lies within 2 sigmas of the fitted
  // model (0.954 if it were Gaussian and right).
  double heading_within_2_sigma = 0.0;
  double heading_error_p50_rad = 0.0, heading_error_p90_rad = 0.0;  // |e| over the windows
  double mean_window_length_m = 0.0, mean_window_rotation_rad = 0.0;
  double turn_rate_scale = 1.0;  // pooled over the robots
  double forward_scale = 1.0;
  std::vector<int> robots;
  std::vector<double> turn_rate_scale_per_robot;
};

// Over every robot in `robots` (their windows pooled). Throws ConfigError when window_s is not
// positive or fewer than 10 windows are found.
OdometryModelFit FitOdometryModel(const std::vector<MrclamRobotData>& robots,
                                  double frame_tolerance_s,
                                  double window_s);

// The fit as one JSON object, with `odometry` the scenario's odometry section to paste.
void PrintOdometryModel(const OdometryModelFit& fit, std::ostream& out);

}  // namespace reloc::dataset
