#pragma once
// The sensor model of a recorded dataset, measured against its motion capture: what the
// scenario's laser section should say for the data (scenarios/mrclam6-robot1.textproto). Per
// camera frame (the measurements of one time stamp, within frame_tolerance_s) that the motion
// capture covers, the robot's true pose is interpolated at the frame's time and every landmark
// return is compared with the range and bearing the true landmark would give:
//   range / bearing noise  robust standard deviations of the errors (1.4826 x the median
//                          absolute deviation: a few returns of a frame stamped late or a
//                          barcode misread must not widen it), and their medians (bias);
//                          the root mean square without the gross errors beside them;
//   field of view          twice the largest |bearing| of any return (the camera's), and the
//                          largest range;
//   detection probability  per metre of range: of the landmarks inside that view at a frame
//                          (by the truth), the share the frame detected. Only frames with at
//                          least one return exist in the data, so this is the probability
//                          given that the camera reported something.
// No DDS.

#include <cstdint>
#include <ostream>
#include <vector>

#include "reloc/dataset/mrclam.h"

namespace reloc::dataset {

struct SensorModelFit {
  std::uint64_t frames = 0;
  std::uint64_t landmark_returns = 0;
  std::uint64_t robot_returns = 0;  // returns from another robot (not used for the noise)
  double range_sigma_m = 0.0, range_bias_m = 0.0;
  double bearing_sigma_rad = 0.0, bearing_bias_rad = 0.0;
  // The root mean square about the median of the errors within 5 robust sigmas: the spread
  // once gross errors are left out (heavier tails than a Gaussian make it exceed the sigma).
  double range_rms_m = 0.0, bearing_rms_rad = 0.0;
  double field_of_view_deg = 0.0, max_range_m = 0.0;
  // Per metre of range from 0: landmarks in view, and the share detected. A bin with fewer than
  // kMinInView landmarks in view takes the nearest measured bin's share, and bins after the
  // last measured one are left out (the last entry stands for every range beyond, as
  // laser.detection_probability reads it).
  std::vector<std::uint64_t> in_view;
  std::vector<double> detection_probability;
  static constexpr std::uint64_t kMinInView = 100;
};

// Over every robot in `robots` (their frames pooled). Throws ConfigError when no landmark
// return is found.
SensorModelFit FitSensorModel(const std::vector<MrclamRobotData>& robots, double frame_tolerance_s);

// The fit as one JSON object, with `laser` the scenario's laser section to paste (its sigmas
// the trimmed root mean squares: a Gaussian gate must cover the tails too).
void PrintSensorModel(const SensorModelFit& fit, std::ostream& out);

}  // namespace reloc::dataset
