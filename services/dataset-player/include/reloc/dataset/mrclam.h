#pragma once
// Readers of the UTIAS Multi-Robot Cooperative Localization and Mapping dataset (MR.CLAM; Leung,
// Halpern, Barfoot, Liu, IJRR 30(8), 2011): whitespace-separated text, `#` comments.
//   Barcodes.dat              subject, barcode          (subjects 1-5 robots, 6-20 landmarks)
//   Landmark_Groundtruth.dat  subject, x, y, sigma x, sigma y   [m]
//   RobotN_Odometry.dat       time [s], forward velocity [m/s], angular velocity [rad/s]
//   RobotN_Measurement.dat    time [s], barcode, range [m], bearing [rad]
//   RobotN_Groundtruth.dat    time [s], x [m], y [m], heading [rad]
// Every line is checked: the column count, numbers that parse and are finite, times that never go
// back, ranges >= 0, subjects and barcodes in range and not repeated. A bad line is a ConfigError
// naming the file and the line. No DDS.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "reloc/common/se2.h"

namespace reloc::dataset {

inline constexpr int kMrclamRobots = 5;  // subjects 1-5; landmarks are 6-20

struct MrclamOdometry {
  double t = 0.0, forward_mps = 0.0, angular_radps = 0.0;
};
struct MrclamMeasurement {
  double t = 0.0;
  int barcode = 0;
  double range_m = 0.0, bearing_rad = 0.0;
};
struct MrclamPose {
  double t = 0.0;
  Pose2 pose;
};

struct MrclamRobotData {
  int robot = 0;
  std::map<int, int> subject_of_barcode;
  std::map<int, Eigen::Vector2d> landmarks;  // subject -> position
  std::vector<MrclamOdometry> odometry;
  std::vector<MrclamMeasurement> measurements;
  std::vector<MrclamPose> truth;
};

// Reads the files of `robot` (1-5) in `directory`. Throws ConfigError "FILE:LINE: what".
MrclamRobotData ReadMrclam(const std::string& directory, int robot);

// The pose at time t, linear between the two nearest samples (heading on the shortest arc);
// clamped to the first / last sample outside their span. `truth` must not be empty.
Pose2 InterpolatePose(const std::vector<MrclamPose>& truth, double t);

// A camera frame: the measurements of one time stamp, those within tolerance_s of the first.
// Returns the end of the frame that starts at measurements[begin] (begin < size).
std::size_t FrameEnd(const std::vector<MrclamMeasurement>& measurements,
                     std::size_t begin,
                     double tolerance_s);

// Calls frame(begin, end) for every camera frame of the robot's measurements, in order: the
// frame is measurements [begin, end).
template <typename F>
void ForEachFrame(const MrclamRobotData& data, double tolerance_s, F&& frame) {
  for (std::size_t i = 0; i < data.measurements.size();) {
    const std::size_t j = FrameEnd(data.measurements, i, tolerance_s);
    frame(i, j);
    i = j;
  }
}

// The motion from t0 to t1 (t0 <= t1) in the robot frame at t0, integrating the velocities
// exactly (each command holds until the next one's time; before the first: at rest).
Pose2 IntegrateOdometry(const std::vector<MrclamOdometry>& odometry, double t0, double t1);

}  // namespace reloc::dataset
