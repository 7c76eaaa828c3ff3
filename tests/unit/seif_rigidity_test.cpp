// The rigidity test (seif/rigidity.h), the landmark-only update and the mapper's
// localize_confirm_s: a landmark localizes the robot only once confirmed static. Pure core code:
// no DDS, no network.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "local_mapper_scenes.h"
#include "reloc/seif/local_mapper.h"
#include "reloc/seif/rigidity.h"
#include "reloc/seif/seif.h"

namespace reloc::seif {
namespace {

using Seen = std::vector<std::pair<int, Eigen::Vector2d>>;

// Three static points and one walking at `speed` m/s along x, away from them, observed every 0.3 s
// for `seconds` with `noise` m per axis; t0 the first time.
PairRigidity Observed(double speed, double seconds, double noise, double t0 = 100.0) {
  PairRigidity rigidity(PairRigidity::Options{});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, noise);
  const auto jitter = [&] {
    const double x = n(rng);  // in this order on every compiler
    const double y = n(rng);
    return Eigen::Vector2d(x, y);
  };
  for (double t = 0.0; t <= seconds + 1e-9; t += 0.3) {
    rigidity.Observe({{0, Eigen::Vector2d(1, 0.5) + jitter()},
                      {1, Eigen::Vector2d(0, -0.5) + jitter()},
                      {2, Eigen::Vector2d(2, 1) + jitter()},
                      {3, Eigen::Vector2d(4 + speed * t, 0) + jitter()}},
                     t0 + t);
  }
  return rigidity;
}

TEST(PairRigidity, StaticLandmarksAreConfirmedAndAWalkerIsNot) {
  // 0.06 m/s, the MR.CLAM robots' pace, at 5 cm of noise per axis, over 6 s.
  const PairRigidity r = Observed(0.06, 6.0, 0.05);
  for (const int k : {0, 1, 2}) {
    EXPECT_TRUE(r.Confirmed(k)) << k;
    EXPECT_EQ(r.held(k), 2) << k;     // with the two other static ones
    EXPECT_EQ(r.drifted(k), 1) << k;  // with the walker
  }
  EXPECT_FALSE(r.Confirmed(3));
  EXPECT_EQ(r.drifted(3), 3);
  EXPECT_EQ(r.pair_count(), 6u);
  // A walker too slow for the test (0.01 m/s) is not told apart: below rigidity_speed_mps.
  EXPECT_TRUE(Observed(0.01, 6.0, 0.05).Confirmed(3));
}

TEST(PairRigidity, NoVerdictBeforeTheSpanAndANewEpisodeAfterAGap) {
  // 2 cm of noise: every static pair holds once it has a verdict.
  EXPECT_FALSE(Observed(0.0, 2.7, 0.02).Confirmed(0)) << "2.7 s < min_span_s 3";
  EXPECT_TRUE(Observed(0.0, 3.05, 0.02).Confirmed(0));
  // Seen together again after more than gap_s (10 s): the pairs start over, no verdict yet.
  PairRigidity r = Observed(0.0, 3.05, 0.02);
  r.Observe({{0, Eigen::Vector2d(1, 0.5)}, {1, Eigen::Vector2d(0, -0.5)}}, 100.0 + 3.0 + 10.5);
  EXPECT_EQ(r.held(0), 2) << "the pair (0, 1) started over; those with 2 and 3 keep theirs";
  EXPECT_EQ(r.held(1), 2);
  EXPECT_EQ(r.held(2), 3);
}

TEST(PairRigidity, IgnoresRepeatedLandmarksAndNonFiniteInput) {
  PairRigidity r(PairRigidity::Options{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k <= 12; ++k) {
    const double t = 0.3 * k;
    r.Observe({{0, Eigen::Vector2d(2, 0)},
               {0, Eigen::Vector2d(9, 9)},  // the same landmark again: the first counts
               {1, Eigen::Vector2d(3, 1)},
               {2, Eigen::Vector2d(nan, 1)}},
              t);
    r.Observe({{0, Eigen::Vector2d(2, 0)}, {1, Eigen::Vector2d(3, 5)}}, nan);
  }
  EXPECT_EQ(r.pair_count(), 1u);
  EXPECT_TRUE(r.Confirmed(0));
  EXPECT_TRUE(r.Confirmed(1));
  EXPECT_FALSE(r.Confirmed(2));
}

TEST(Seif, ALandmarkOnlyUpdateInformsTheLandmarkAndNeitherTheRobotNorALink) {
  config::Seif options;
  Seif filter(options);
  const int k = filter.AddLandmark(Eigen::Vector2d(3.02, 0.03));
  const Eigen::Matrix3d robot_before = filter.information().row(0).at(0);
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  q.diagonal() << 0.05 * 0.05, 0.01 * 0.01;
  const Eigen::Matrix3d robot_cov = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  // The landmark is at (3, 0): range 3, bearing 0 from the robot at the origin.
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(filter.ObserveLandmarkOnly(k, RangeBearing{3.0, 0.0}, q, robot_cov));
    filter.RecoverExactly();
  }
  EXPECT_TRUE(filter.information().row(0).at(0).isApprox(robot_before));
  EXPECT_TRUE(filter.ActiveLandmarks().empty()) << "no robot-landmark link";
  EXPECT_NEAR((filter.landmark(k) - Eigen::Vector2d(3.0, 0.0)).norm(), 0.0, 1e-3);
  EXPECT_NEAR(filter.robot().translation().norm(), 0.0, 1e-12);
}

// A robot at rest with loose odometry, two static points and an object walking at 0.05 m/s
// (2.5 cm a viewpoint: one landmark follows it), viewpoints 0.5 s apart for 40 s. The walker's
// landmark, fused as static, drags the pose along; confirmed first, it never localizes. With
// `flag_walker` its returns are flagged pose-free instead (ProcessWithPoseFreeReturns).
struct MoverRun {
  double robot_error_m = 0.0;
  MapperStats stats;
  bool walker_confirmed = true;
};
MoverRun RunMover(double localize_confirm_s, bool flag_walker = false) {
  config::Seif options;
  options.set_localize_confirm_s(localize_confirm_s);
  LocalMapper mapper(options, PreciseLaser());
  int walker = -1;
  for (int t = 1; t <= 80; ++t) {
    const StampedSeq stamp = StampAt(t, 0.5);
    OdometryStep step = PreciseStep(stamp, Pose2());
    step.sigma_forward_m = step.sigma_lateral_m = 0.02;
    step.sigma_theta_rad = 0.01;
    const Features features = FeaturesAt(stamp,
                                         {Eigen::Vector2d(3.0, -1.0),
                                          Eigen::Vector2d(2.5, 1.5),
                                          Eigen::Vector2d(4.0 + 0.05 * 0.5 * t, 0.5)});
    const LocalMapUpdate update =
        flag_walker ? mapper.ProcessWithPoseFreeReturns(step, features, {false, false, true})
                    : mapper.Process(step, features);
    if (walker < 0) walker = update.return_landmarks[2];
  }
  MoverRun run;
  run.robot_error_m = mapper.filter().robot().translation().norm();
  run.stats = mapper.stats();
  run.walker_confirmed = walker >= 0 && mapper.rigidity().Confirmed(walker);
  return run;
}

TEST(LocalMapper, PoseFreeReturnsUpdateTheirLandmarkAloneAndNeedOneFlagEach) {
  // The walker's returns flagged (the tools' movers-pose-free ablation): no drag either.
  const MoverRun flagged = RunMover(0.0, true);
  EXPECT_LT(flagged.robot_error_m, 0.5 * RunMover(0.0).robot_error_m);
  EXPECT_GT(flagged.stats.unconfirmed_returns, 70u);
  LocalMapper mapper(config::Seif(), PreciseLaser());
  const StampedSeq stamp = StampAt(1, 0.5);
  EXPECT_THROW(
      mapper.ProcessWithPoseFreeReturns(
          PreciseStep(stamp, Pose2()), FeaturesAt(stamp, {Eigen::Vector2d(3.0, -1.0)}), {}),
      std::invalid_argument);
}

TEST(LocalMapper, AWalkerNeverConfirmedStaticNeverDragsTheRobot) {
  const MoverRun plain = RunMover(0.0);
  const MoverRun gated = RunMover(3.0);
  EXPECT_EQ(plain.stats.unconfirmed_returns, 0u);
  EXPECT_GT(gated.stats.unconfirmed_returns, 0u);
  EXPECT_FALSE(gated.walker_confirmed);
  std::printf("robot error after 40 s: %.3f m localizing by every landmark, %.3f m gated\n",
              plain.robot_error_m,
              gated.robot_error_m);
  EXPECT_LT(gated.robot_error_m, 0.5 * plain.robot_error_m);
}

}  // namespace
}  // namespace reloc::seif
