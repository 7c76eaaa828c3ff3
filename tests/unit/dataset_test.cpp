#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mrclam_dataset6.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/dataset/dataset_source.h"
#include "reloc/dataset/mrclam.h"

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

}  // namespace
}  // namespace reloc::dataset
