#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/dataset/dataset_source.h"
#include "reloc/dataset/mrclam.h"
#include "reloc/dataset/odometry_model.h"
#include "reloc/dataset/sensor_model.h"

namespace reloc::dataset {
namespace {

namespace fs = std::filesystem;

// A small MR.CLAM-format dataset: robot 1 drives straight along x at 0.1 m/s for 10 s past two
// landmarks (subjects 6, 7) while robot 2 (barcode 14) sits in front of it.
class TinyDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("reloc-dataset-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    Write("Barcodes.dat", "# Subject Barcode\n1 5\n2 14\n6 63\n7 81\n");
    Write("Landmark_Groundtruth.dat", "# header\n6 2.0 1.0 0 0\n7 4.0 -1.0 0 0\n");
    std::string odometry = "# t v w\n", truth = "# t x y theta\n";
    for (int i = 0; i <= 100; ++i) {
      const double t = 100.0 + 0.1 * i;
      odometry += std::to_string(t) + " 0.1 0.0\n";
      truth += std::to_string(t) + " " + std::to_string(0.01 * i) + " 0.0 0.0\n";
    }
    Write("Robot1_Odometry.dat", odometry);
    Write("Robot1_Groundtruth.dat", truth);
    // Two frames: at t = 101 (landmark 6, robot 2, an unknown barcode 99 within 5 ms) and
    // t = 105 (landmark 7, and a return beyond 9 m).
    Write("Robot1_Measurement.dat",
          "# t barcode range bearing\n"
          "101.000 63 2.1 0.5\n"
          "101.003 14 1.5 -0.1\n"
          "101.004 99 3.0 0.0\n"
          "105.000 81 1.2 -1.0\n"
          "105.000 63 9.5 0.2\n");
    scenario_.set_name("tiny");
    scenario_.mutable_dataset()->set_directory(dir_.string());
    scenario_.mutable_laser()->set_max_range_m(9.0);
    scenario_.mutable_change()->set_ratio(0.0);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::string Error() {
    try {
      ReadMrclam(dir_.string(), 1);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  config::Scenario scenario_;
};

TEST_F(TinyDataset, ReadsEveryFileOfTheRobot) {
  const MrclamRobotData data = ReadMrclam(dir_.string(), 1);
  EXPECT_EQ(data.subject_of_barcode.at(14), 2);
  EXPECT_EQ(data.landmarks.size(), 2u);
  EXPECT_EQ(data.odometry.size(), 101u);
  EXPECT_EQ(data.measurements.size(), 5u);
  EXPECT_EQ(data.truth.size(), 101u);
}

TEST_F(TinyDataset, AMalformedLineIsNamedByFileAndLine) {
  Write("Robot1_Measurement.dat", "# header\n101.0 63 2.1 0.5\n101.5 63 2.x 0.5\n");
  EXPECT_NE(Error().find("Robot1_Measurement.dat:3: '2.x' is not a number"), std::string::npos)
      << Error();
  Write("Robot1_Measurement.dat", "101.0 63 2.1\n");
  EXPECT_NE(Error().find("Robot1_Measurement.dat:1: 3 columns, expected 4"), std::string::npos)
      << Error();
  Write("Robot1_Measurement.dat", "101.0 63 nan 0.1\n");
  EXPECT_NE(Error().find(":1: 'nan' is not finite"), std::string::npos) << Error();
  Write("Robot1_Measurement.dat", "101.0 63 -1 0.1\n");
  EXPECT_NE(Error().find(":1: negative range"), std::string::npos) << Error();
  Write("Robot1_Measurement.dat", "101.0 63 1 0.1\n100.0 63 1 0.1\n");
  EXPECT_NE(Error().find("Robot1_Measurement.dat:2: time 100 is before"), std::string::npos)
      << Error();
  Write("Robot1_Measurement.dat", "101.0 63.5 1 0.1\n");
  EXPECT_NE(Error().find(":1: the barcode must be an integer"), std::string::npos) << Error();
  Write("Robot1_Measurement.dat", "# only a comment\n");
  EXPECT_NE(Error().find("Robot1_Measurement.dat: no data line"), std::string::npos) << Error();
  Write("Barcodes.dat", "1 5\n2 5\n");
  EXPECT_NE(Error().find("Barcodes.dat:2: barcode repeated"), std::string::npos) << Error();
  fs::remove(dir_ / "Robot1_Odometry.dat");
  Write("Barcodes.dat", "1 5\n");
  EXPECT_NE(Error().find("Robot1_Odometry.dat: cannot open"), std::string::npos) << Error();
}

TEST(Mrclam, OdometryIsIntegratedExactlyAlongArcs) {
  // A quarter circle of radius 1 m: v = 1 m/s, w = pi/2 rad/s for 1 s, then at rest.
  const std::vector<MrclamOdometry> odometry = {{0.0, 1.0, M_PI / 2}, {1.0, 0.0, 0.0}};
  const Pose2 quarter = IntegrateOdometry(odometry, 0.0, 2.0);
  EXPECT_NEAR(quarter.x(), 2.0 / M_PI, 1e-9);
  EXPECT_NEAR(quarter.y(), 2.0 / M_PI, 1e-9);
  EXPECT_NEAR(quarter.theta(), M_PI / 2, 1e-9);
  // From the middle of a command, and before the first one (at rest).
  const Pose2 half = IntegrateOdometry(odometry, 0.5, 1.0);
  EXPECT_NEAR(half.theta(), M_PI / 4, 1e-9);
  EXPECT_NEAR(IntegrateOdometry(odometry, -1.0, 0.0).translation().norm(), 0.0, 1e-12);
}

TEST(Mrclam, PosesAreInterpolatedOnTheShortArc) {
  const std::vector<MrclamPose> truth = {{0.0, Pose2(0, 0, 3.0)}, {1.0, Pose2(2, 0, -3.0)}};
  const Pose2 mid = InterpolatePose(truth, 0.5);
  EXPECT_NEAR(mid.x(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.theta()), M_PI, 1e-9);  // across +-pi, not through 0
  EXPECT_NEAR(InterpolatePose(truth, 5.0).x(), 2.0, 1e-12);
}

TEST_F(TinyDataset, OneViewpointPerCameraFrameWithItsTruth) {
  DatasetSource source(scenario_, dir_.string(), 42);
  ASSERT_EQ(source.viewpoint_count(), 2u);
  EXPECT_EQ(source.counts().frames, 2u);
  EXPECT_EQ(source.counts().unknown_barcodes, 1u);
  EXPECT_EQ(source.counts().beyond_range, 1u);
  EXPECT_EQ(source.counts().robot_returns, 1u);

  const SensorViewpoint first = source.Next();
  EXPECT_EQ(first.scan.stamp.seq, 1u);
  EXPECT_EQ(first.scan.stamp.run_id, 42u);
  EXPECT_EQ(first.scan.stamp.stamp_ns, 1'000'000'000);  // 1 s into the part played
  // Odometry from the start (t = 100) to the frame: 1 s at 0.1 m/s.
  EXPECT_NEAR(first.odometry.prev_from_current.x(), 0.1, 1e-9);
  EXPECT_NEAR(first.truth.robot_in_world.x(), 0.1, 1e-9);
  // Sorted by bearing: robot 2 (-0.1) before landmark 6 (0.5); ids only in the truth.
  ASSERT_EQ(first.scan.returns.size(), 2u);
  EXPECT_NEAR(first.scan.returns[0].bearing_rad, -0.1, 1e-12);
  EXPECT_EQ(first.truth.returns[0].object_id, 2);
  EXPECT_EQ(first.truth.returns[0].landmark_id, -1);
  EXPECT_EQ(first.truth.returns[1].landmark_id, 6);
  EXPECT_EQ(first.truth.returns[1].map_index, 0);

  const SensorViewpoint second = source.Next();
  EXPECT_NEAR(second.odometry.prev_from_current.x(), 0.4, 1e-9);  // 101 -> 105
  ASSERT_EQ(second.scan.returns.size(), 1u);
  EXPECT_EQ(second.truth.returns[0].landmark_id, 7);
  EXPECT_TRUE(source.done());
  EXPECT_EQ(source.true_poses().size(), 3u);  // the start and two viewpoints

  const GlobalMap map = source.global_map();
  ASSERT_EQ(map.landmarks.size(), 2u);
  EXPECT_DOUBLE_EQ(map.mapped_area.min_x_m, 1.0);  // the landmarks' box grown by 1 m
  EXPECT_DOUBLE_EQ(map.mapped_area.max_y_m, 2.0);
}

TEST_F(TinyDataset, FramesTooSoonOrTooCloseAreSkippedAndCounted) {
  scenario_.mutable_dataset()->set_min_travel_m(0.2);  // the first frame is 0.1 m from the start
  DatasetSource source(scenario_, dir_.string(), 1);
  EXPECT_EQ(source.viewpoint_count(), 1u);
  EXPECT_EQ(source.counts().skipped_frames, 1u);
  EXPECT_NEAR(source.Next().odometry.prev_from_current.x(), 0.5, 1e-9);  // 100 -> 105
}

TEST_F(TinyDataset, ChangeAltersTheMapNotTheData) {
  scenario_.mutable_change()->set_ratio(0.5);  // one of two landmarks
  for (const auto kind : {config::Change::MOVED, config::Change::ADDED, config::Change::REMOVED}) {
    scenario_.mutable_change()->set_kind(kind);
    DatasetSource source(scenario_, dir_.string(), 1);
    const GlobalMap map = source.global_map();
    const auto changed = std::count(source.map_changed().begin(), source.map_changed().end(), true);
    std::size_t returns = 0, changed_returns = 0;
    while (!source.done()) {
      const auto v = source.Next();
      for (const auto& t : v.truth.returns) {
        if (t.landmark_id < 0) continue;
        ++returns;
        if (t.changed) {
          ++changed_returns;
          EXPECT_EQ(t.map_index, -1);
        }
      }
    }
    if (kind == config::Change::MOVED) {
      EXPECT_EQ(map.landmarks.size(), 2u);
      EXPECT_EQ(changed, 1);
      EXPECT_EQ(returns, 2u);
      EXPECT_EQ(changed_returns, 1u);
    } else if (kind == config::Change::ADDED) {
      EXPECT_EQ(map.landmarks.size(), 1u);
      EXPECT_EQ(returns, 2u);
      EXPECT_EQ(changed_returns, 1u);
    } else {  // REMOVED: the map keeps it, the data loses its returns
      EXPECT_EQ(map.landmarks.size(), 2u);
      EXPECT_EQ(changed, 1);
      EXPECT_EQ(returns, 1u);
      ASSERT_EQ(source.world_landmarks().size(), 1u);
      // Landmark 6 has two returns (one beyond range), 7 one.
      const bool kept_seven = source.world_landmarks().count(7) > 0;
      EXPECT_EQ(source.counts().removed_returns, kept_seven ? 2u : 1u);
    }
  }
}

TEST_F(TinyDataset, APartPlayedPastTheDataIsAClearError) {
  scenario_.mutable_dataset()->set_start_s(50.0);
  try {
    DatasetSource source(scenario_, dir_.string(), 1);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("past the end of its data"), std::string::npos);
  }
}

TEST(DatasetDirectory, AMissingDatasetSaysWhereItLooked) {
  config::Scenario scenario;
  scenario.mutable_dataset()->set_directory("no/such/dataset");
  try {
    ResolveDatasetDirectory(scenario);
    FAIL() << "found";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dataset"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("RELOC_DATA_DIR"), std::string::npos);
  }
}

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

// The real data, when it is here (it is not in the repository): Dataset 6, robot 1's scenario.
class MrclamDataset6 : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = LoadScenario(std::string(RELOC_SOURCE_DIR) + "/scenarios/mrclam6-robot1.textproto");
    try {
      dir = ResolveDatasetDirectory(scenario);
    } catch (const ConfigError& e) {
      GTEST_SKIP() << e.what();
    }
  }
  config::Scenario scenario;
  std::string dir;
};

TEST_F(MrclamDataset6, Robot1PlaysWithOtherRobotsAsMovingObjects) {
  DatasetSource source(scenario, dir, 1);
  EXPECT_GT(source.viewpoint_count(), 1000u);
  EXPECT_EQ(source.global_map().landmarks.size(), 15u);
  EXPECT_GT(source.counts().robot_returns, 300u);
  EXPECT_LE(source.counts().unknown_barcodes, 5u);
  // Every landmark return is where the motion capture says, within the sensor's noise.
  std::size_t near = 0, landmark_returns = 0;
  const auto world = source.world_landmarks();
  while (!source.done()) {
    const auto v = source.Next();
    for (std::size_t i = 0; i < v.scan.returns.size(); ++i) {
      const int id = v.truth.returns[i].landmark_id;
      if (id < 0) continue;
      ++landmark_returns;
      const Eigen::Vector2d p = ReturnToPoint(v.truth.robot_in_world, v.scan.returns[i]);
      if ((p - world.at(id)).norm() < 0.5) ++near;
    }
  }
  EXPECT_GT(static_cast<double>(near), 0.95 * static_cast<double>(landmark_returns));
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
