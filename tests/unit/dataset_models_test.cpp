// The sensor and odometry models measured from a dataset against its motion capture
// (reloc/dataset/sensor_model.h, odometry_model.h): on data written by the test, whose noise is
// known, and on Dataset 6 when it is here.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "mrclam_dataset6.h"
#include "reloc/common/config_error.h"
#include "reloc/dataset/mrclam.h"
#include "reloc/dataset/odometry_model.h"
#include "reloc/dataset/sensor_model.h"

namespace reloc::dataset {
namespace {

// A robot standing at the origin facing +x for 400 frames. Landmark 6 at 1.5 m ahead is
// detected in every other frame, landmark 7 at 3.5 m (bearing 0.14 rad) in every fourth, with
// range errors -0.1, 0, +0.1 in turn; landmark 8 at bearing 0.3 rad (outside every return's
// bearing, so outside the camera's view) and landmark 9 behind it never are; robot 2 is seen in
// every frame.
MrclamRobotData StandingRobot() {
  MrclamRobotData data;
  data.robot = 1;
  data.subject_of_barcode = {{5, 1}, {14, 2}, {63, 6}, {81, 7}, {90, 8}, {91, 9}};
  data.landmarks = {{6, {1.5, 0.0}},
                    {7, {3.5, 0.5}},
                    {8, {2.0 * std::cos(0.3), 2.0 * std::sin(0.3)}},
                    {9, {-2.0, 0.0}}};
  data.truth = {{-1.0, Pose2()}, {500.0, Pose2()}};
  const double noise[3] = {-0.1, 0.0, 0.1};
  int a = 0, b = 0;
  for (int k = 0; k < 400; ++k) {
    const double t = k;
    data.measurements.push_back({t, 14, 2.0, 0.0});
    if (k % 2 == 0) data.measurements.push_back({t, 63, 1.5 + noise[a++ % 3], 0.0});
    if (k % 4 == 0) {
      data.measurements.push_back(
          {t, 81, std::hypot(3.5, 0.5) + noise[b++ % 3], std::atan2(0.5, 3.5)});
    }
  }
  return data;
}

TEST(SensorModel, MeasuresNoiseViewAndDetectionProbabilityAgainstTheTruth) {
  const SensorModelFit fit = FitSensorModel({StandingRobot()}, 0.01);
  EXPECT_EQ(fit.frames, 400u);
  EXPECT_EQ(fit.landmark_returns, 300u);
  EXPECT_EQ(fit.robot_returns, 400u);
  EXPECT_NEAR(fit.range_bias_m, 0.0, 1e-9);
  EXPECT_NEAR(fit.range_sigma_m, 0.14826, 1e-4);  // 1.4826 x a median deviation of 0.1
  EXPECT_NEAR(fit.range_rms_m, 0.1 * std::sqrt(2.0 / 3.0), 1e-6);
  EXPECT_NEAR(fit.bearing_sigma_rad, 0.0, 1e-9);
  EXPECT_NEAR(fit.field_of_view_deg, 2.0 * std::atan2(0.5, 3.5) * 180.0 / M_PI, 1e-6);
  EXPECT_NEAR(fit.max_range_m, std::hypot(3.5, 0.5) + 0.1, 1e-9);
  // Bins 0-3: landmark 6 in bin 1 (1 of 2 frames), landmark 7 in bin 3 (1 of 4); landmarks 8 and
  // 9 are never in view. Bins 0 and 2 hold nothing and take their nearest measured neighbour's.
  ASSERT_EQ(fit.detection_probability.size(), 4u);
  EXPECT_EQ(fit.in_view, (std::vector<std::uint64_t>{0, 400, 0, 400}));
  EXPECT_DOUBLE_EQ(fit.detection_probability[0], 0.5);
  EXPECT_DOUBLE_EQ(fit.detection_probability[1], 0.5);
  EXPECT_DOUBLE_EQ(fit.detection_probability[3], 0.25);
  std::ostringstream json;
  PrintSensorModel(fit, json);
  EXPECT_NE(json.str().find("detection_probability: [0.50, 0.50, 0.50, 0.25]"), std::string::npos)
      << json.str();
}

TEST(SensorModel, FramesTheMotionCaptureDoesNotCoverAreLeftOut) {
  MrclamRobotData data = StandingRobot();
  data.measurements.push_back({600.0, 63, 9.0, 0.0});  // after the truth ends: not compared
  const SensorModelFit fit = FitSensorModel({data}, 0.01);
  EXPECT_EQ(fit.frames, 400u);
  EXPECT_EQ(fit.landmark_returns, 300u);
  EXPECT_NEAR(fit.max_range_m, std::hypot(3.5, 0.5) + 0.1, 1e-9);
}

TEST(SensorModel, DataWithoutALandmarkReturnIsAClearError) {
  MrclamRobotData data = StandingRobot();
  data.measurements = {{1.0, 14, 2.0, 0.0}};
  EXPECT_THROW(FitSensorModel({data}, 0.01), ConfigError);
}

// A robot that drives 4 s straight (0.1 m/s), turns 4 s in place (0.5 rad/s), drives 4 s on an
// arc (0.08 m/s, 0.2 rad/s), over and over, with a camera frame every 0.25 s. Its true motion
// is the commanded one with the player's noise model drawn at every frame-to-frame step: the
// heading off by N(0, (rotation_ratio |dtheta|)^2 + heading_sigma^2 d), the step's length
// scaled by 1 + N(0, translation_ratio^2); the rotation also scaled by turn_scale.
MrclamRobotData NoisyRobot(double rotation_ratio,
                           double heading_sigma,
                           double translation_ratio,
                           double turn_scale,
                           double duration_s) {
  MrclamRobotData data;
  data.robot = 1;
  data.subject_of_barcode = {{5, 1}, {63, 6}};
  data.landmarks = {{6, {0.0, 0.0}}};
  const double dt = 0.25;
  const auto steps = static_cast<int>(duration_s / dt);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const int phase = static_cast<int>(t / 4.0) % 3;
    const double v = phase == 0 ? 0.1 : phase == 1 ? 0.0 : 0.08;
    const double w = phase == 0 ? 0.0 : phase == 1 ? 0.5 : 0.2;
    data.odometry.push_back({t, v, w});
    data.measurements.push_back({t, 63, 1.0, 0.0});
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  Pose2 pose;
  data.truth.push_back({0.0, pose});
  for (int k = 0; k < steps; ++k) {
    const Pose2 step = IntegrateOdometry(data.odometry, k * dt, (k + 1) * dt);
    const double d = step.translation().norm();
    const double sigma =
        std::sqrt(std::pow(rotation_ratio * step.theta(), 2) + heading_sigma * heading_sigma * d);
    const Pose2 truth(step.translation() * (1.0 + translation_ratio * normal(rng)),
                      turn_scale * step.theta() + sigma * normal(rng));
    pose = pose * truth;
    data.truth.push_back({(k + 1) * dt, pose});
  }
  return data;
}

TEST(OdometryModel, RecoversTheNoiseModelTheMotionWasDrawnFrom) {
  const OdometryModelFit fit =
      FitOdometryModel({NoisyRobot(0.1, 0.05, 0.2, 1.0, 4000.0)}, 0.01, 2.0);
  EXPECT_EQ(fit.steps, 16000u);
  EXPECT_EQ(fit.windows, 2000u);
  EXPECT_NEAR(fit.rotation_sigma_ratio, 0.1, 0.015);
  EXPECT_NEAR(fit.heading_sigma_rad_per_sqrt_m, 0.05, 0.008);
  EXPECT_NEAR(fit.translation_sigma_ratio, 0.2, 0.03);
  EXPECT_NEAR(fit.heading_within_2_sigma, 0.954, 0.03);
  EXPECT_NEAR(fit.turn_rate_scale, 1.0, 0.02);
  EXPECT_NEAR(fit.forward_scale, 1.0, 0.02);
  std::ostringstream json;
  PrintOdometryModel(fit, json);
  EXPECT_NE(json.str().find("\"odometry\": \"odometry { translation_sigma_ratio: "),
            std::string::npos)
      << json.str();
}

TEST(OdometryModel, ARobotThatTurnsLessThanCommandedShowsItsScale) {
  const OdometryModelFit fit =
      FitOdometryModel({NoisyRobot(0.0, 0.01, 0.0, 0.9, 1200.0)}, 0.01, 2.0);
  EXPECT_NEAR(fit.turn_rate_scale, 0.9, 0.005);
  ASSERT_EQ(fit.turn_rate_scale_per_robot.size(), 1u);
  EXPECT_NEAR(fit.turn_rate_scale_per_robot[0], 0.9, 0.005);
  // A bias a per-step random walk stands for: larger fitted over longer windows.
  const OdometryModelFit longer =
      FitOdometryModel({NoisyRobot(0.0, 0.01, 0.0, 0.9, 1200.0)}, 0.01, 12.0);
  EXPECT_GT(longer.rotation_sigma_ratio, fit.rotation_sigma_ratio);
}

TEST(OdometryModel, TooLittleDataOrNoWindowIsAClearError) {
  const MrclamRobotData data = NoisyRobot(0.1, 0.05, 0.2, 1.0, 10.0);
  EXPECT_THROW(FitOdometryModel({data}, 0.01, 2.0), ConfigError);  // 5 windows
  EXPECT_THROW(FitOdometryModel({data}, 0.01, 0.0), ConfigError);
  EXPECT_THROW(FitOdometryModel({data}, 0.01, std::nan("")), ConfigError);
}

// The camera of Dataset 6 (all five robots), measured against the motion capture: what the
// scenario's comments and docs quote (`dataset-player --sensor-model --robots 1,2,3,4,5`).
TEST_F(MrclamDataset6, TheSensorModelIsACameraThatMissesMoreWithRange) {
  std::vector<MrclamRobotData> robots;
  for (int r = 1; r <= kMrclamRobots; ++r) robots.push_back(ReadMrclam(dir, r));
  const SensorModelFit fit = FitSensorModel(robots, scenario.dataset().frame_tolerance_s());
  EXPECT_GT(fit.frames, 9000u);
  EXPECT_NEAR(fit.field_of_view_deg, 68.0, 3.0);
  EXPECT_NEAR(fit.range_rms_m, 0.17, 0.03);
  EXPECT_NEAR(fit.bearing_rms_rad, 0.011, 0.003);
  ASSERT_GE(fit.detection_probability.size(), 8u);
  EXPECT_NEAR(fit.detection_probability[1], 0.5, 0.1);
  EXPECT_LT(fit.detection_probability[7], 0.5 * fit.detection_probability[1]);
}

// The odometry of Dataset 6 (velocity commands) against the motion capture, over 30 s windows:
// what the scenario's odometry section and comments quote (`dataset-player --odometry-model
// --robots 1,2,3,4,5 --odometry-window-s 30`).
TEST_F(MrclamDataset6, TheRobotsTurnLessThanCommanded) {
  std::vector<MrclamRobotData> robots;
  for (int r = 1; r <= kMrclamRobots; ++r) robots.push_back(ReadMrclam(dir, r));
  const OdometryModelFit fit =
      FitOdometryModel(robots, scenario.dataset().frame_tolerance_s(), 30.0);
  EXPECT_GT(fit.windows, 100u);
  EXPECT_NEAR(fit.heading_sigma_rad_per_sqrt_m, 0.14, 0.04);
  EXPECT_NEAR(fit.turn_rate_scale, 0.9, 0.04);
  EXPECT_NEAR(fit.heading_within_2_sigma, 0.95, 0.04);
}

}  // namespace
}  // namespace reloc::dataset
