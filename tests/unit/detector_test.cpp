#include "reloc/detector/detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "reloc/common/rng.h"
#include "reloc/simulator/simulator.h"
#include "reloc/testing/test_support.h"

namespace reloc::detector {
namespace {

// A hand-made scene: static landmarks and objects with constant velocity, seen from a robot
// driving along +y at 1 m/s, one viewpoint every 0.5 s, with the paper's laser noise.
class Scene {
 public:
  Scene() : rng_(MakeRandomStream(3, "detector-test")) {
    const config::Scenario paper = testing::PaperScenario();
    options_ = paper.detector();
    laser_ = paper.laser();
  }

  void AddLandmark(double x, double y) { landmarks_.emplace_back(x, y); }
  // Returns the object's index.
  std::size_t AddObject(double x, double y, double vx, double vy) {
    objects_.push_back({Eigen::Vector2d(x, y), Eigen::Vector2d(vx, vy)});
    return objects_.size() - 1;
  }

  struct Step {
    Detection detection;
    std::vector<int> object_of_return;  // -1: landmark
  };

  // Advances one viewpoint; returns what the detector said and which return was which object.
  Step Next(LandmarkDetector& detector) {
    ++k_;
    const Pose2 previous = robot_;
    robot_ = Pose2(0.0, 0.5 * k_, M_PI / 2);
    for (auto& o : objects_) o.position += o.velocity * 0.5;
    OdometryStep odometry;
    odometry.stamp.seq = k_;
    odometry.stamp.stamp_ns = static_cast<std::int64_t>(k_) * 500000000;
    // The odometry as measured: the true step turned by a heading bias (zero by default).
    odometry.prev_from_current = previous.Inverse() * robot_ * Pose2(0.0, 0.0, heading_bias_rad_);
    odometry.sigma_forward_m = odometry_sigma_m_;
    odometry.sigma_lateral_m = odometry_sigma_m_;
    odometry.sigma_theta_rad = odometry_sigma_rad_;
    Scan scan;
    scan.stamp = odometry.stamp;
    scan.max_range_m = laser_.max_range_m();
    Step step;
    auto sense = [&](const Eigen::Vector2d& p, int object) {
      const Eigen::Vector2d d = p - robot_.translation();
      if (d.norm() > laser_.max_range_m()) return;
      std::normal_distribution<double> unit(0.0, 1.0);
      scan.returns.push_back(
          RangeBearing{d.norm() + laser_.range_sigma_m() * unit(rng_),
                       NormalizeAngle(std::atan2(d.y(), d.x()) - robot_.theta() +
                                      laser_.bearing_sigma_deg() * M_PI / 180.0 * unit(rng_))});
      step.object_of_return.push_back(object);
    };
    for (const auto& l : landmarks_) sense(l, -1);
    for (std::size_t i = 0; i < objects_.size(); ++i)
      sense(objects_[i].position, static_cast<int>(i));
    step.detection = detector.Process(odometry, scan);
    return step;
  }

  // Whether the return of `object` was emitted as static at this step (false if not seen).
  static bool EmittedObject(const Step& step, int object) {
    for (std::size_t i = 0; i < step.object_of_return.size(); ++i) {
      if (step.object_of_return[i] != object) continue;
      const auto& s = step.detection.static_indices;
      return std::find(s.begin(), s.end(), i) != s.end();
    }
    return false;
  }
  static bool SeesObject(const Step& step, int object) {
    return std::find(step.object_of_return.begin(), step.object_of_return.end(), object) !=
           step.object_of_return.end();
  }

  config::Detector options_;
  config::Laser laser_;
  double heading_bias_rad_ = 0.0;  // per viewpoint, in the measured odometry
  double odometry_sigma_m_ = 0.0;  // the noise model reported with each step
  double odometry_sigma_rad_ = 0.0;

 private:
  struct Object {
    Eigen::Vector2d position;
    Eigen::Vector2d velocity;
  };
  RandomStream rng_;
  std::vector<Eigen::Vector2d> landmarks_;
  std::vector<Object> objects_;
  Pose2 robot_{0.0, 0.0, M_PI / 2};
  int k_ = 0;
};

void AddLandmarkGrid(Scene& scene) {
  for (double x = -9.0; x <= 9.0; x += 3.0) {
    for (double y = -9.0; y <= 30.0; y += 3.1) scene.AddLandmark(x, y);
  }
}

TEST(LandmarkDetector, AStaticSceneIsPassedWholeAfterTheFirstSighting) {
  Scene scene;
  AddLandmarkGrid(scene);
  LandmarkDetector detector(scene.options_, scene.laser_);
  std::size_t returns = 0, emitted = 0, held = 0;
  for (int k = 0; k < 40; ++k) {
    const auto step = scene.Next(detector);
    EXPECT_EQ(step.detection.moving, 0u) << "viewpoint " << k + 1;
    returns += step.object_of_return.size();
    emitted += step.detection.static_indices.size();
    held += step.detection.held;
  }
  EXPECT_EQ(emitted + held, returns);
  // Only first sightings are held: one per landmark that came into range.
  EXPECT_LT(static_cast<double>(held) / returns, 0.1);
}

TEST(LandmarkDetector, AnObjectAt1MpsIsRejectedOnceTracked) {
  Scene scene;
  AddLandmarkGrid(scene);
  const int object = static_cast<int>(scene.AddObject(4.0, 2.0, -0.6, 0.8));  // 1 m/s
  LandmarkDetector detector(scene.options_, scene.laser_);
  int emitted_after_tracking = 0, seen_after_tracking = 0;
  for (int k = 1; k <= 20; ++k) {
    const auto step = scene.Next(detector);
    if (k == 1) {
      EXPECT_FALSE(Scene::EmittedObject(step, object)) << "a first sighting is held";
    }
    if (k >= 4 && Scene::SeesObject(step, object)) {
      ++seen_after_tracking;
      emitted_after_tracking += Scene::EmittedObject(step, object) ? 1 : 0;
    }
  }
  EXPECT_GT(seen_after_tracking, 10);
  EXPECT_EQ(emitted_after_tracking, 0);
}

TEST(LandmarkDetector, CrossingObjectsAreBothRejected) {
  Scene scene;
  AddLandmarkGrid(scene);
  // They cross near (0, 6) at viewpoint 8 (t = 4 s), at right angles, 1 m/s each.
  const int a = static_cast<int>(scene.AddObject(-4.0, 6.0, 1.0, 0.0));
  const int b = static_cast<int>(scene.AddObject(0.0, 2.0, 0.0, 1.0));
  LandmarkDetector detector(scene.options_, scene.laser_);
  int leaks = 0, sightings = 0;
  for (int k = 1; k <= 16; ++k) {
    const auto step = scene.Next(detector);
    for (const int o : {a, b}) {
      if (k < 4 || !Scene::SeesObject(step, o)) continue;
      ++sightings;
      leaks += Scene::EmittedObject(step, o) ? 1 : 0;
    }
  }
  EXPECT_GT(sightings, 20);
  EXPECT_LE(leaks, 1);
}

TEST(LandmarkDetector, ObjectsEnteringAndLeavingRangeAreRejectedAndTheirTracksDropped) {
  Scene scene;
  AddLandmarkGrid(scene);
  // Comes in from the right at 1.5 m/s, crosses the scan and leaves it on the left.
  const int object = static_cast<int>(scene.AddObject(11.0, 6.0, -1.5, 0.0));
  LandmarkDetector detector(scene.options_, scene.laser_);
  int first_seen = -1, leaks_after_tracking = 0;
  int last_seen = -1;
  std::size_t tracks_while_seen = 0;
  for (int k = 1; k <= 30; ++k) {
    const auto step = scene.Next(detector);
    if (!Scene::SeesObject(step, object)) continue;
    if (first_seen < 0) first_seen = k;
    last_seen = k;
    tracks_while_seen = detector.tracks().size();
    if (k >= first_seen + 3) leaks_after_tracking += Scene::EmittedObject(step, object) ? 1 : 0;
  }
  ASSERT_GT(first_seen, 1) << "the object must enter the scan during the test";
  ASSERT_LT(last_seen, 30) << "and leave it";
  EXPECT_EQ(leaks_after_tracking, 0);
  // After it left, its track was deleted within the lifetime: no more tracks than landmarks in
  // view plus those coasting out.
  for (int k = 0; k < 5; ++k) scene.Next(detector);
  ASSERT_FALSE(detector.tracks().empty()) << "the landmarks in view keep their tracks";
  for (const auto& track : detector.tracks()) EXPECT_LT(track.speed(), 0.5);
  EXPECT_GT(tracks_while_seen, 0u);
}

TEST(LandmarkDetector, InvalidReturnsAreRejectedAndCountedAndTheRestProcessed) {
  const config::Scenario paper = testing::PaperScenario();
  LandmarkDetector detector(paper.detector(), paper.laser());
  OdometryStep odometry;
  odometry.stamp = {1, 1, 500000000};
  odometry.prev_from_current = Pose2(0.5, 0.0, 0.0);
  Scan scan;
  scan.stamp = odometry.stamp;
  scan.max_range_m = 10.0;
  scan.returns = {{NAN, 0.1}, {3.0, INFINITY}, {-1.0, 0.0}, {0.0, 0.0}, {50.0, 0.0}, {4.0, 0.3}};
  const Detection detection = detector.Process(odometry, scan);
  EXPECT_EQ(detection.rejected, 5u);
  EXPECT_EQ(detector.stats().rejected_nonfinite, 2u);
  EXPECT_EQ(detector.stats().rejected_range, 3u);
  EXPECT_EQ(detection.held, 1u);  // the one valid return, seen for the first time
  EXPECT_EQ(detector.tracks().size(), 1u);

  Scan empty;
  empty.stamp = {1, 2, 1000000000};
  odometry.stamp = empty.stamp;
  const Detection none = detector.Process(odometry, empty);
  EXPECT_TRUE(none.static_indices.empty());
  EXPECT_EQ(detector.stats().empty_scans, 1u);
  EXPECT_EQ(detector.stats().viewpoints, 2u);
}

TEST(LandmarkDetector, ATimeJumpResetsTheTracksInsteadOfPredictingAcrossIt) {
  const config::Scenario paper = testing::PaperScenario();
  LandmarkDetector detector(paper.detector(), paper.laser());
  OdometryStep odometry;
  Scan scan;
  scan.max_range_m = 10.0;
  scan.returns = {{4.0, 0.3}};
  odometry.stamp = scan.stamp = {1, 1, 1000000000};
  detector.Process(odometry, scan);
  odometry.stamp = scan.stamp = {1, 2, 500000000};  // backwards
  detector.Process(odometry, scan);
  EXPECT_EQ(detector.stats().resets, 1u);
}

TEST(LandmarkDetector, NonFiniteOdometryResetsTheTracksAndDoesNotPoisonLaterViewpoints) {
  Scene scene;
  AddLandmarkGrid(scene);
  LandmarkDetector detector(scene.options_, scene.laser_);
  for (int k = 0; k < 3; ++k) scene.Next(detector);
  OdometryStep bad;
  bad.stamp = {0, 4, 2000000000};
  bad.prev_from_current = Pose2(NAN, 0.0, 0.0);
  detector.Coast(bad);
  EXPECT_EQ(detector.stats().rejected_odometry, 1u);
  EXPECT_TRUE(detector.tracks().empty());
  EXPECT_TRUE(std::isfinite(detector.odom_from_robot().x()));
  // A mover is still rejected after the reset: nothing downstream is NaN.
  Scene fresh;
  AddLandmarkGrid(fresh);
  const int object = static_cast<int>(fresh.AddObject(4.0, 2.0, -0.6, 0.8));
  int leaks = 0;
  for (int k = 1; k <= 12; ++k) {
    const auto step = fresh.Next(detector);
    if (k >= 4) leaks += Scene::EmittedObject(step, object) ? 1 : 0;
    for (const auto& t : detector.tracks()) ASSERT_TRUE(std::isfinite(t.position().x()));
  }
  EXPECT_EQ(leaks, 0);
}

TEST(LandmarkDetector, ASkippedViewpointResetsTheTracks) {
  Scene scene;
  AddLandmarkGrid(scene);
  LandmarkDetector detector(scene.options_, scene.laser_);
  scene.Next(detector);
  scene.Next(detector);
  const auto resets = detector.stats().resets;
  OdometryStep odometry;
  odometry.stamp = {0, 5, 2500000000};  // 3 and 4 never came
  odometry.prev_from_current = Pose2(0.5, 0.0, 0.0);
  Scan scan;
  scan.stamp = odometry.stamp;
  scan.max_range_m = 10.0;
  scan.returns = {{4.0, 0.3}};
  detector.Process(odometry, scan);
  EXPECT_EQ(detector.stats().resets, resets + 1);
  EXPECT_EQ(detector.tracks().size(), 1u);
}

TEST(LandmarkDetector, MeetsItsTargetsOnThePapersScenarioWithItsOdometryNoise) {
  // The simulator's own noise: laser at the paper's sigmas, odometry 1 % plus heading drift,
  // 1000 moving objects at 0.5 to 1.5 m/s. Targets: precision >= 0.99, recall >= 0.95.
  const config::Scenario scenario = testing::PaperScenario();
  sim::Simulator simulator(scenario, 1);
  LandmarkDetector detector(scenario.detector(), scenario.laser());
  std::uint64_t emitted = 0, emitted_static = 0, static_returns = 0;
  while (!simulator.done()) {
    const sim::Viewpoint v = simulator.Next();
    const Detection detection = detector.Process(v.odometry, v.scan);
    if (v.scan.stamp.seq == 1) continue;
    for (const auto& r : v.truth.returns) static_returns += r.landmark_id >= 0 ? 1 : 0;
    for (const auto i : detection.static_indices) {
      ++emitted;
      emitted_static += v.truth.returns[i].landmark_id >= 0 ? 1 : 0;
    }
  }
  EXPECT_GE(static_cast<double>(emitted_static) / emitted, 0.99);
  EXPECT_GE(static_cast<double>(emitted_static) / static_returns, 0.95);
}

TEST(LandmarkDetector, PassingFirstSightingsEmitsMoreAndHoldsNothing) {
  config::Scenario scenario = testing::PaperScenario();
  auto run = [](const config::Scenario& s) {
    sim::Simulator simulator(s, 1);
    LandmarkDetector detector(s.detector(), s.laser());
    while (!simulator.done()) {
      const sim::Viewpoint v = simulator.Next();
      detector.Process(v.odometry, v.scan);
    }
    return detector.stats();
  };
  const DetectorStats hold = run(scenario);
  scenario.mutable_detector()->set_min_sightings(1);
  const DetectorStats pass = run(scenario);
  EXPECT_GT(pass.emitted, hold.emitted);
  EXPECT_EQ(pass.held, 0u);
  EXPECT_GT(hold.held, 0u);
}

TEST(LandmarkDetector, AConfirmationSpanHoldsEachTrackUntilItsSightingsSpanThatLong) {
  Scene scene;
  scene.AddLandmark(1.0, 6.0);  // in range from the start to the end
  scene.options_.set_confirm_span_s(2.0);
  LandmarkDetector detector(scene.options_, scene.laser_);
  for (int k = 1; k <= 10; ++k) {
    const auto step = scene.Next(detector);
    ASSERT_EQ(step.object_of_return.size(), 1u);
    // Viewpoints every 0.5 s: the track's span reaches 2 s at its fifth sighting.
    if (k < 5) {
      EXPECT_EQ(step.detection.held, 1u) << "viewpoint " << k;
      EXPECT_TRUE(step.detection.static_indices.empty()) << "viewpoint " << k;
    } else {
      EXPECT_EQ(step.detection.static_indices.size(), 1u) << "viewpoint " << k;
    }
  }
  ASSERT_EQ(detector.tracks().size(), 1u);
  EXPECT_NEAR(detector.tracks()[0].span_s(), 4.5, 1e-9);
}

TEST(LandmarkDetector, ATrackUnseenLongerThanItsLifetimeInSecondsIsDropped) {
  Scene scene;
  scene.AddLandmark(1.0, 3.0);  // behind the robot's range after a few viewpoints
  scene.options_.set_track_lifetime_viewpoints(1000);
  scene.options_.set_track_lifetime_s(2.0);
  LandmarkDetector detector(scene.options_, scene.laser_);
  int last_seen = 0;
  for (int k = 1; k <= 40; ++k) {
    const auto step = scene.Next(detector);
    if (!step.object_of_return.empty()) last_seen = k;
    // Kept while unseen for at most 2 s (4 viewpoints), dropped after.
    EXPECT_EQ(detector.tracks().size(), k - last_seen <= 4 ? 1u : 0u) << "viewpoint " << k;
  }
  EXPECT_GT(last_seen, 0);
  EXPECT_LT(last_seen, 30);
}

TEST(LandmarkDetector, EgoMotionCorrectionKeepsLandmarksStaticThroughDriftingOdometry) {
  // The odometry turns 0.015 rad too far at each viewpoint (and says its heading sigma is 0.03):
  // in the odometry frame the landmarks swing around the robot, up to 0.3 m/s at 10 m. Against
  // a slow-mover tracker (threshold 0.05 m/s): corrected by the static tracks, they stay put;
  // uncorrected, many look like moving objects.
  auto moving = [](bool correct) {
    Scene scene;
    AddLandmarkGrid(scene);
    scene.heading_bias_rad_ = 0.015;
    scene.odometry_sigma_m_ = 0.02;
    scene.odometry_sigma_rad_ = 0.03;
    scene.options_.set_speed_threshold_mps(0.05);
    scene.options_.set_accel_sigma_mps2(0.02);
    scene.options_.set_initial_speed_sigma_mps(0.3);
    scene.options_.set_ego_motion_correction(correct);
    LandmarkDetector detector(scene.options_, scene.laser_);
    std::size_t count = 0;
    for (int k = 0; k < 40; ++k) count += scene.Next(detector).detection.moving;
    EXPECT_EQ(detector.stats().ego_corrections > 0, correct);
    return count;
  };
  const std::size_t corrected = moving(true);
  const std::size_t uncorrected = moving(false);
  EXPECT_EQ(corrected, 0u);
  EXPECT_GT(uncorrected, 20u);
}

TEST(LandmarkDetector, EgoMotionCorrectionStillRejectsAMovingObject) {
  Scene scene;
  AddLandmarkGrid(scene);
  scene.heading_bias_rad_ = 0.02;
  scene.odometry_sigma_m_ = 0.05;
  scene.odometry_sigma_rad_ = 0.03;
  scene.options_.set_ego_motion_correction(true);
  const int object = static_cast<int>(scene.AddObject(4.0, 2.0, -0.6, 0.8));  // 1 m/s
  LandmarkDetector detector(scene.options_, scene.laser_);
  int emitted_after_tracking = 0, seen_after_tracking = 0;
  for (int k = 1; k <= 20; ++k) {
    const auto step = scene.Next(detector);
    if (k >= 4 && Scene::SeesObject(step, object)) {
      ++seen_after_tracking;
      emitted_after_tracking += Scene::EmittedObject(step, object) ? 1 : 0;
    }
  }
  EXPECT_GT(seen_after_tracking, 10);
  EXPECT_EQ(emitted_after_tracking, 0);
}

}  // namespace
}  // namespace reloc::detector
