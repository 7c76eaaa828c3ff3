#include "reloc/seif/local_mapper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

#include "local_mapper_scenes.h"
#include "reloc/detector/detector.h"
#include "reloc/simulator/simulator.h"
#include "reloc/testing/test_support.h"

namespace reloc::seif {
namespace {

Features StaticFeatures(const sim::Viewpoint& v, const detector::Detection& detection) {
  Features f;
  f.stamp = v.scan.stamp;
  f.max_range_m = v.scan.max_range_m;
  for (const auto i : detection.static_indices) {
    f.returns.push_back(v.scan.returns[i]);
    f.scan_indices.push_back(static_cast<std::uint32_t>(i));
  }
  return f;
}

TEST(LocalMapper, AssociatesReturnsWithTheRightLandmarksAtTheScenariosNoise) {
  // The small world with the paper's sensors, through the real detector: every association is
  // checked against the landmark id of the return that created the landmark.
  const config::Scenario scenario = testing::SmallScenario();
  sim::Simulator simulator(scenario, 1);
  detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
  LocalMapper mapper(scenario.seif(), scenario.laser());
  std::map<int, int> owner;
  int associations = 0, wrong = 0;
  while (!simulator.done()) {
    const sim::Viewpoint v = simulator.Next();
    const Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
    const LocalMapUpdate update = mapper.Process(v.odometry, f);
    ASSERT_EQ(update.return_landmarks.size(), f.returns.size());
    for (std::size_t i = 0; i < f.returns.size(); ++i) {
      const int k = update.return_landmarks[i];
      if (k < 0) continue;
      const int truth = v.truth.returns[f.scan_indices[i]].landmark_id;
      if (owner.emplace(k, truth).second) continue;  // created by this return
      ++associations;
      wrong += owner[k] != truth ? 1 : 0;
    }
    EXPECT_EQ(update.features.size(), static_cast<std::size_t>(mapper.filter().landmark_count()));
  }
  EXPECT_GT(associations, 2000);
  EXPECT_LE(static_cast<double>(wrong) / associations, 0.005);
}

// A return, seen from the current pose estimate, at least `clearance` from every mapped landmark.
RangeBearing StrayReturn(const LocalMapper& mapper, double clearance) {
  const Pose2 robot = mapper.filter().robot();
  for (double bearing = -3.0; bearing < 3.0; bearing += 0.05) {
    for (double range = 2.0; range < 9.5; range += 0.25) {
      const RangeBearing z{range, bearing};
      const Eigen::Vector2d p = ReturnToPoint(robot, z);
      bool clear = true;
      for (int k = 0; k < mapper.filter().landmark_count() && clear; ++k) {
        clear = (mapper.filter().landmark(k) - p).norm() >= clearance;
      }
      if (clear) return z;
    }
  }
  ADD_FAILURE() << "no clear spot for a stray return";
  return RangeBearing{5.0, 0.0};
}

TEST(LocalMapper, ASingleStrayReturnNeverEntersTheMap) {
  const config::Scenario scenario = testing::SmallScenario();
  auto run = [&](bool stray) {
    sim::Simulator simulator(scenario, 1);
    detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
    LocalMapper mapper(scenario.seif(), scenario.laser());
    while (!simulator.done()) {
      const sim::Viewpoint v = simulator.Next();
      Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
      // A return 2 m from the nearest landmark: no association can take it.
      if (stray && v.scan.stamp.seq == 20) f.returns.push_back(StrayReturn(mapper, 2.0));
      const LocalMapUpdate update = mapper.Process(v.odometry, f);
      if (stray && v.scan.stamp.seq == 20) {
        EXPECT_EQ(update.return_landmarks.back(), -1) << "the stray must stay provisional";
      }
    }
    return mapper.filter().landmark_count();
  };
  EXPECT_EQ(run(true), run(false));
}

TEST(LocalMapper, RejectsNonFiniteReturnsAndOdometryAndKeepsRunning) {
  const config::Scenario scenario = testing::SmallScenario();
  sim::Simulator simulator(scenario, 1);
  detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
  LocalMapper mapper(scenario.seif(), scenario.laser());
  while (!simulator.done()) {
    sim::Viewpoint v = simulator.Next();
    Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
    if (v.scan.stamp.seq == 10) f.returns.push_back(RangeBearing{NAN, 0.1});
    if (v.scan.stamp.seq == 11) v.odometry.prev_from_current = Pose2(NAN, 0.0, 0.0);
    const LocalMapUpdate update = mapper.Process(v.odometry, f);
    EXPECT_TRUE(std::isfinite(update.robot_in_local.x()));
  }
  EXPECT_EQ(mapper.stats().rejected_returns, 1u);
  EXPECT_EQ(mapper.stats().rejected_odometry, 1u);
  EXPECT_GT(mapper.filter().landmark_count(), 100);
}

TEST(LocalMapper, ALostOdometryStepIsPredictedAndTheNextMeasurementsCorrectIt) {
  // The same run twice; in the second, viewpoint 10's odometry never arrives (the node calls
  // LoseStep). The robot still moved 0.5 m: dropping the step would leave the pose a step behind.
  const config::Scenario scenario = testing::SmallScenario();
  auto run = [&](bool lose) {
    sim::Simulator simulator(scenario, 1);
    detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
    LocalMapper mapper(scenario.seif(), scenario.laser());
    std::vector<Pose2> poses;
    while (!simulator.done()) {
      const sim::Viewpoint v = simulator.Next();
      const Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
      const LocalMapUpdate update =
          lose && v.scan.stamp.seq == 10 ? mapper.LoseStep(f.stamp) : mapper.Process(v.odometry, f);
      EXPECT_EQ(update.stamp.seq, v.scan.stamp.seq);
      poses.push_back(update.robot_in_local);
    }
    EXPECT_EQ(mapper.stats().lost_steps, lose ? 1u : 0u);
    return poses;
  };
  const std::vector<Pose2> full = run(false);
  const std::vector<Pose2> lost = run(true);
  ASSERT_EQ(full.size(), lost.size());
  ASSERT_GT(full.size(), 20u);
  // At the lost viewpoint: the prediction (constant step) is close; one viewpoint later the
  // measurements have pulled it to the full run's estimate.
  EXPECT_LT((lost[9].translation() - full[9].translation()).norm(), 0.1);
  EXPECT_LT((lost[10].translation() - full[10].translation()).norm(), 0.03);
  EXPECT_LT((lost.back().translation() - full.back().translation()).norm(), 0.05);
  EXPECT_LT(std::abs(NormalizeAngle(lost.back().theta() - full.back().theta())), 0.002);
}

TEST(LocalMapper, AReturnFarFromItsLandmarkUnderAnUncertainHeadingIsStillItsCandidate) {
  // A landmark 6 m ahead, mapped from rest; then a step of unknown rotation (heading sigma
  // 0.3 rad) that in truth turned the robot by 0.35 rad. Seen from the mean pose the return lands
  // 2.1 m from the landmark, yet well inside its gate (about 1.2 sigma): the candidate search
  // must reach as far as the gate does, not stop at a fixed radius.
  const config::Scenario scenario = testing::SmallScenario();
  LocalMapper mapper(scenario.seif(), scenario.laser());
  const Eigen::Vector2d landmark(6.0, 0.0);
  auto viewpoint = [&](std::uint64_t seq, double sigma_theta, double true_heading) {
    OdometryStep step;
    step.stamp.seq = seq;
    step.stamp.stamp_ns = static_cast<std::int64_t>(seq) * 500000000;
    step.sigma_forward_m = 0.001;
    step.sigma_lateral_m = 0.001;
    step.sigma_theta_rad = sigma_theta;
    Features f;
    f.stamp = step.stamp;
    f.max_range_m = scenario.laser().max_range_m();
    f.returns.push_back(RangeBearing{landmark.norm(), -true_heading});
    f.scan_indices.push_back(0);
    return mapper.Process(step, f);
  };
  std::uint64_t seq = 1;
  for (; seq <= 6; ++seq) viewpoint(seq, 0.0005, 0.0);
  ASSERT_EQ(mapper.filter().landmark_count(), 1);
  const double turn = 0.35;
  ASSERT_GT((ReturnToPoint(mapper.filter().robot(), RangeBearing{6.0, -turn}) - landmark).norm(),
            2.05);
  const LocalMapUpdate update = viewpoint(seq, 0.3, turn);
  EXPECT_EQ(update.return_landmarks.front(), 0);
  EXPECT_EQ(mapper.filter().landmark_count(), 1);
  EXPECT_NEAR(mapper.filter().robot().theta(), turn, 0.05);  // the landmark corrected it
}

TEST(LocalMapper, KnownCorrespondencesCreateALandmarkPerLabelAndUpdateItAfter) {
  const config::Scenario scenario = testing::SmallScenario();
  sim::Simulator simulator(scenario, 1);
  detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
  LocalMapper mapper(scenario.seif(), scenario.laser());
  std::map<std::int64_t, int> landmark_of_label;
  for (int step = 0; step < 40 && !simulator.done(); ++step) {
    const sim::Viewpoint v = simulator.Next();
    const Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
    std::vector<std::int64_t> labels;
    for (const auto i : f.scan_indices) labels.push_back(v.truth.returns[i].landmark_id);
    const LocalMapUpdate update = mapper.ProcessWithKnownCorrespondences(v.odometry, f, labels);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const int k = update.return_landmarks[i];
      if (k < 0) continue;  // an outlier against its own landmark
      const auto [it, added] = landmark_of_label.emplace(labels[i], k);
      EXPECT_EQ(it->second, k) << "label " << labels[i] << " moved to another landmark";
    }
  }
  EXPECT_EQ(static_cast<std::size_t>(mapper.filter().landmark_count()), landmark_of_label.size());
  EXPECT_GT(mapper.stats().associations, 100u);
  // One label per return, or it is a programming error.
  const sim::Viewpoint v = simulator.Next();
  const Features f = StaticFeatures(v, detector.Process(v.odometry, v.scan));
  EXPECT_THROW(mapper.ProcessWithKnownCorrespondences(v.odometry, f, {}), std::invalid_argument);
}

// A robot at rest seeing a static point and, from viewpoint 1, an object moving at `speed` m/s
// along y; `options` the mapper's. Returns the mapper after `steps` viewpoints 0.5 s apart, and
// the landmark ids the last update published.
struct DriftRun {
  MapperStats stats;
  std::vector<std::uint32_t> published;
  int static_landmark = -1;
};
DriftRun RunWithMover(const config::Seif& options, double speed, int steps) {
  LocalMapper mapper(options, PreciseLaser());
  DriftRun run;
  LocalMapUpdate update;
  for (int t = 1; t <= steps; ++t) {
    const StampedSeq stamp = StampAt(t, 0.5);
    const Eigen::Vector2d fixed(3.0, -1.0);
    const Eigen::Vector2d mover(4.0, 1.0 + speed * 0.5 * t);
    update = mapper.Process(PreciseStep(stamp, Pose2()), FeaturesAt(stamp, {fixed, mover}));
    if (run.static_landmark < 0) run.static_landmark = update.return_landmarks[0];
  }
  for (const auto& feature : update.features) run.published.push_back(feature.id);
  run.stats = mapper.stats();
  return run;
}

TEST(LandmarkRecord, TheDriftTestFitsTheObservedPositionsVelocity) {
  // Observations every 0.5 s over 10 s: one record still, one moving at 0.1 m/s, one at
  // 0.02 m/s (slower than the test's 0.03 m/s), with positions exact.
  LandmarkRecord still(1, 100.0, Eigen::Vector2d::Zero());
  LandmarkRecord moving(1, 100.0, Eigen::Vector2d::Zero());
  LandmarkRecord slow(1, 100.0, Eigen::Vector2d::Zero());
  const double variance = 0.15 * 0.15;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.5 * k;
    if (k == 2) {
      EXPECT_FALSE(moving.Drifting(0.03, 13.8, variance)) << "fewer than 3 observations";
    }
    still.Observe(Eigen::Vector2d(1.0, 2.0), 100.0 + t, Eigen::Vector2d::Zero());
    moving.Observe(Eigen::Vector2d(1.0 + 0.1 * t, 2.0), 100.0 + t, Eigen::Vector2d::Zero());
    slow.Observe(Eigen::Vector2d(1.0, 2.0 + 0.02 * t), 100.0 + t, Eigen::Vector2d::Zero());
  }
  EXPECT_FALSE(still.Drifting(0.03, 13.8, variance));
  EXPECT_TRUE(moving.Drifting(0.03, 13.8, variance));
  EXPECT_FALSE(moving.Drifting(0.0, 13.8, variance)) << "speed 0: no test";
  EXPECT_FALSE(moving.Drifting(0.03, 1e9, variance)) << "not significant at that level";
  EXPECT_FALSE(slow.Drifting(0.03, 13.8, variance));
  EXPECT_EQ(moving.observations, 21u);
  EXPECT_DOUBLE_EQ(moving.span_s(), 10.0);
}

TEST(LocalMapper, ALandmarkWhoseObservationsDriftLeavesThePublishedMap) {
  config::Seif options;
  options.set_drift_speed_mps(0.03);
  // 0.05 m/s: 2.5 cm a viewpoint, inside the association gate, so one landmark follows it.
  const DriftRun moving = RunWithMover(options, 0.05, 60);
  EXPECT_GE(moving.stats.drifting_landmarks, 1u);
  ASSERT_GE(moving.static_landmark, 0);
  ASSERT_EQ(moving.published.size(), 1u) << "only the static landmark stays";
  EXPECT_EQ(moving.published.front(), static_cast<std::uint32_t>(moving.static_landmark));
  // Without the drift test the follower stays in the map.
  const DriftRun untested = RunWithMover(config::Seif(), 0.05, 60);
  EXPECT_EQ(untested.stats.drifting_landmarks, 0u);
  EXPECT_GE(untested.published.size(), 2u);
  // Static objects never drift.
  const DriftRun still = RunWithMover(options, 0.0, 60);
  EXPECT_EQ(still.stats.drifting_landmarks, 0u);
  EXPECT_EQ(still.published.size(), 2u);
}

TEST(LocalMapper, ALandmarkIsPublishedOnlyOnceItsObservationsSpanTheConfirmationTime) {
  config::Seif options;
  options.set_confirm_span_s(3.0);
  // Viewpoints 0.5 s apart, created at the second sighting (t = 1 s): confirmed from t = 4 s.
  EXPECT_TRUE(RunWithMover(options, 0.0, 7).published.empty());
  EXPECT_EQ(RunWithMover(options, 0.0, 8).published.size(), 2u);
}

TEST(LocalMapper, ALandmarkUnobservedOverTheTravelWindowLeavesThePublishedMapAndComesBack) {
  // The robot drives along x at 0.1 m a viewpoint; landmark A (at x = 1) is seen for the first
  // 10 viewpoints, B (at x = 3) throughout, A again from viewpoint 40 (at 4 m, looking back).
  const auto run = [&](double window_m, int steps) {
    config::Seif options;
    options.set_publish_travel_m(window_m);
    LocalMapper mapper(options, PreciseLaser());
    LocalMapUpdate update;
    for (int t = 1; t <= steps; ++t) {
      const StampedSeq stamp = StampAt(t, 0.25);
      const Eigen::Vector2d robot(0.1 * t, 0.0);
      std::vector<Eigen::Vector2d> seen{Eigen::Vector2d(3.0, 1.0) - robot};
      if (t <= 10 || t >= 40) seen.push_back(Eigen::Vector2d(1.0, -1.0) - robot);
      update = mapper.Process(PreciseStep(stamp, Pose2(0.1, 0.0, 0.0)), FeaturesAt(stamp, seen));
    }
    return update.features.size();
  };
  // By viewpoint 35 the robot has travelled 2.5 m since it last saw A.
  EXPECT_EQ(run(2.0, 35), 1u) << "A left the published map";
  EXPECT_EQ(run(3.0, 35), 2u) << "not yet 3 m";
  EXPECT_EQ(run(0.0, 35), 2u) << "0: every landmark stays";
  EXPECT_EQ(run(2.0, 41), 2u) << "A observed again";
}

TEST(LocalMapper, KnownClosuresPairAReturnItsAssociationLeavesUnpairedWithItsOldLandmark) {
  // A robot at rest sees landmark A (label 6) 3 m ahead; at viewpoint 11 its odometry reports a
  // turn of 0.3 rad that never happened, with sigmas too small to doubt it, so from then on A's
  // return lands 0.9 m from A's estimate and fails the gate. Its own association maps A again;
  // with closures known it pairs the return with A. A label of -1 (a mover) gets no help.
  const auto run = [&](bool closures, std::int64_t label, int* a) {
    LocalMapper mapper(config::Seif(), PreciseLaser());
    LocalMapUpdate update;
    for (int t = 1; t <= 20; ++t) {
      const StampedSeq stamp = StampAt(t, 0.25);
      const OdometryStep step = PreciseStep(stamp, Pose2(0.0, 0.0, t == 11 ? 0.3 : 0.0));
      const Features f = FeaturesAt(stamp, {Eigen::Vector2d(3.0, 0.0)});
      update =
          closures ? mapper.ProcessWithKnownClosures(step, f, {label}) : mapper.Process(step, f);
      if (t == 10) *a = update.return_landmarks[0];  // A, mapped by now
    }
    EXPECT_EQ(mapper.stats().lost_steps, 0u);
    return std::make_pair(mapper.filter().landmark_count(), update.return_landmarks[0]);
  };
  int a = -1;
  const auto own = run(false, 6, &a);
  ASSERT_GE(a, 0);
  EXPECT_EQ(own.first, 2) << "its own association maps A again";
  EXPECT_NE(own.second, a);
  const auto known = run(true, 6, &a);
  EXPECT_EQ(known.first, 1);
  EXPECT_EQ(known.second, a) << "the return is paired with A";
  EXPECT_EQ(run(true, -1, &a).first, 2) << "no label, no closure";
  LocalMapper mapper(config::Seif(), PreciseLaser());
  const StampedSeq stamp = StampAt(1, 0.25);
  EXPECT_THROW(mapper.ProcessWithKnownClosures(
                   PreciseStep(stamp, Pose2()), FeaturesAt(stamp, {Eigen::Vector2d(3.0, 0.0)}), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace reloc::seif
