#include "reloc/seif/seif.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "reloc/common/rng.h"

namespace reloc::seif {
namespace {

// The textbook EKF-SLAM over the same state, dense, as the reference the information form must
// reproduce when sparsification and amortization are off.
class DenseEkf {
 public:
  explicit DenseEkf(double start_sigma) : mean_(Eigen::VectorXd::Zero(3)) {
    cov_ = Eigen::MatrixXd::Identity(3, 3) * start_sigma * start_sigma;
  }

  void Predict(const OdometryStep& o, double min_t, double min_r) {
    const double th = mean_(2), c = std::cos(th), s = std::sin(th);
    const double dx = o.prev_from_current.x(), dy = o.prev_from_current.y();
    Eigen::MatrixXd g = Eigen::MatrixXd::Identity(mean_.size(), mean_.size());
    g(0, 2) = -s * dx - c * dy;
    g(1, 2) = c * dx - s * dy;
    const double sf = std::max(o.sigma_forward_m, min_t), sl = std::max(o.sigma_lateral_m, min_t);
    const double st = std::max(o.sigma_theta_rad, min_r);
    Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
    v.topLeftCorner<2, 2>() << c, -s, s, c;
    const Eigen::Matrix3d r =
        v * Eigen::Vector3d(sf * sf, sl * sl, st * st).asDiagonal() * v.transpose();
    mean_.head<3>() +=
        Eigen::Vector3d(c * dx - s * dy, s * dx + c * dy, o.prev_from_current.theta());
    cov_ = g * cov_ * g.transpose();
    cov_.topLeftCorner<3, 3>() += r;
  }

  // The textbook initialization through the inverse observation model, p = f(x, z): equal, in
  // the linearized filter, to an uninformative prior updated by z (what the SEIF does).
  int AddLandmark(const RangeBearing& z, const Eigen::Matrix2d& q) {
    const Eigen::Index n = mean_.size();
    const double a = mean_(2) + z.bearing_rad, c = std::cos(a), s = std::sin(a);
    const Eigen::Vector2d p = mean_.head<2>() + z.range_m * Eigen::Vector2d(c, s);
    Eigen::Matrix<double, 2, 3> gx;
    gx << 1, 0, -z.range_m * s, 0, 1, z.range_m * c;
    Eigen::Matrix2d gz;
    gz << c, -z.range_m * s, s, z.range_m * c;
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n + 2, n + 2);
    cov.topLeftCorner(n, n) = cov_;
    const Eigen::MatrixXd cross = gx * cov_.topRows<3>();  // 2 x n
    cov.bottomLeftCorner(2, n) = cross;
    cov.topRightCorner(n, 2) = cross.transpose();
    cov.bottomRightCorner<2, 2>() =
        gx * cov_.topLeftCorner<3, 3>() * gx.transpose() + gz * q * gz.transpose();
    cov_ = cov;
    mean_.conservativeResize(n + 2);
    mean_.tail<2>() = p;
    return static_cast<int>((n - 3) / 2);
  }

  // One batch update with every measurement linearized at the current mean.
  void Update(const std::vector<std::pair<int, RangeBearing>>& z, const Eigen::Matrix2d& q) {
    const Eigen::Index n = mean_.size();
    const Eigen::Index k = static_cast<Eigen::Index>(z.size());
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2 * k, n);
    Eigen::VectorXd nu(2 * k);
    Eigen::MatrixXd qq = Eigen::MatrixXd::Zero(2 * k, 2 * k);
    for (Eigen::Index i = 0; i < k; ++i) {
      const int j = 3 + 2 * z[i].first;
      const Eigen::Vector2d d = mean_.segment<2>(j) - mean_.head<2>();
      const double q2 = d.squaredNorm(), r = std::sqrt(q2);
      h.block<2, 3>(2 * i, 0) << -d.x() / r, -d.y() / r, 0, d.y() / q2, -d.x() / q2, -1;
      h.block<2, 2>(2 * i, j) << d.x() / r, d.y() / r, -d.y() / q2, d.x() / q2;
      nu(2 * i) = z[i].second.range_m - r;
      nu(2 * i + 1) =
          NormalizeAngle(z[i].second.bearing_rad - (std::atan2(d.y(), d.x()) - mean_(2)));
      qq.block<2, 2>(2 * i, 2 * i) = q;
    }
    const Eigen::MatrixXd s = h * cov_ * h.transpose() + qq;
    const Eigen::MatrixXd gain = cov_ * h.transpose() * s.inverse();
    mean_ += gain * nu;
    cov_ = (Eigen::MatrixXd::Identity(n, n) - gain * h) * cov_;
    cov_ = 0.5 * (cov_ + cov_.transpose());
  }

  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& cov() const { return cov_; }

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd cov_;
};

config::Seif Options(bool exact, std::uint32_t max_active) {
  config::Seif options;
  options.set_exact_recovery(exact);
  options.set_max_active_landmarks(max_active);
  return options;
}

// A small synthetic run: landmarks around a curved path, noisy range-bearing observations within
// 6 m with the paper's laser noise, noisy odometry. Known data association (by index).
struct Scene {
  std::vector<Eigen::Vector2d> landmarks;
  std::vector<Pose2> poses;
  Eigen::Matrix2d q;
  RandomStream rng = MakeRandomStream(11, "seif-test");

  Scene() {
    std::uniform_real_distribution<double> u(-8.0, 8.0);
    for (int i = 0; i < 24; ++i) landmarks.emplace_back(u(rng), u(rng) + 4.0);
    for (int k = 0; k <= 30; ++k)
      poses.emplace_back(0.5 * k * std::cos(0.05 * k) - 4.0, 0.2 * k, 0.05 * k);
    const double sb = 0.5 * M_PI / 180.0;
    q << 0.01 * 0.01, 0.0, 0.0, sb * sb;
  }

  OdometryStep Odometry(int k) {
    std::normal_distribution<double> unit(0.0, 1.0);
    const Pose2 truth = poses[k - 1].Inverse() * poses[k];
    OdometryStep o;
    o.stamp.seq = static_cast<std::uint64_t>(k);
    o.sigma_forward_m = 0.01 * truth.translation().norm();
    o.sigma_theta_rad = 0.002;
    o.prev_from_current =
        Pose2(truth.x() * (1 + 0.01 * unit(rng)), truth.y(), truth.theta() + 0.002 * unit(rng));
    return o;
  }

  std::vector<std::pair<int, RangeBearing>> Observe(int k) {
    std::normal_distribution<double> unit(0.0, 1.0);
    std::vector<std::pair<int, RangeBearing>> z;
    for (int i = 0; i < static_cast<int>(landmarks.size()); ++i) {
      const Eigen::Vector2d d = landmarks[i] - poses[k].translation();
      if (d.norm() > 6.0) continue;
      z.push_back({i,
                   RangeBearing{d.norm() + 0.01 * unit(rng),
                                NormalizeAngle(std::atan2(d.y(), d.x()) - poses[k].theta() +
                                               0.5 * M_PI / 180.0 * unit(rng))}});
    }
    return z;
  }
};

// Runs the scene through a SEIF (and the EKF when given). Returns the SEIF.
Seif RunScene(const config::Seif& options,
              DenseEkf* ekf,
              int steps,
              const std::function<void(const Seif&)>& after_step = nullptr) {
  Scene scene;
  Seif seif(options);
  std::vector<int> seif_index(scene.landmarks.size(), -1);
  for (int k = 1; k <= steps; ++k) {
    const OdometryStep o = scene.Odometry(k);
    seif.Predict(o);
    if (ekf) ekf->Predict(o, options.min_translation_sigma_m(), options.min_rotation_sigma_rad());
    const auto z = scene.Observe(k);
    std::vector<std::pair<int, RangeBearing>> ekf_z;  // re-observations only
    std::vector<int> observed;
    for (const auto& [truth_index, rb] : z) {
      if (seif_index[truth_index] < 0) {
        seif_index[truth_index] = seif.AddLandmark(ReturnToPoint(seif.robot(), rb));
        if (ekf) {
          EXPECT_EQ(ekf->AddLandmark(rb, scene.q), seif_index[truth_index]);
        }
      } else {
        ekf_z.push_back({seif_index[truth_index], rb});
      }
      seif.Observe(seif_index[truth_index], rb, scene.q);
      observed.push_back(seif_index[truth_index]);
    }
    if (ekf && !ekf_z.empty()) ekf->Update(ekf_z, scene.q);
    seif.Sparsify(observed);
    seif.Recover();
    if (after_step) after_step(seif);
  }
  return seif;
}

TEST(Seif, WithoutSparsificationAndWithExactRecoveryItIsTheEkf) {
  DenseEkf ekf(config::Seif().start_pose_sigma());
  const Seif seif = RunScene(Options(true, 100000), &ekf, 30);
  ASSERT_GT(seif.landmark_count(), 10);
  const Eigen::Index n = ekf.mean().size();
  const Eigen::VectorXd seif_mean = seif.mean().head(n);
  EXPECT_LT((seif_mean - ekf.mean()).cwiseAbs().maxCoeff(), 1e-6);
  // The information matrix is the EKF's inverse covariance (relative to its scale).
  const Eigen::MatrixXd omega = seif.information().ToDense();
  const Eigen::MatrixXd ekf_information = ekf.cov().inverse();
  EXPECT_LT((omega - ekf_information).cwiseAbs().maxCoeff() / ekf_information.cwiseAbs().maxCoeff(),
            1e-6);
}

TEST(Seif, SparsificationKeepsTheActiveSetBounded) {
  int largest = 0;
  double worst_residual = 0.0;
  const Seif seif = RunScene(Options(false, 6), nullptr, 30, [&](const Seif& s) {
    largest = std::max<int>(largest, static_cast<int>(s.ActiveLandmarks().size()));
    worst_residual = std::max(worst_residual, s.sparsification_residual());
  });
  EXPECT_LE(largest, 6);
  EXPECT_GT(seif.landmark_count(), 10);
  // The formula itself removes the robot's links to the deactivated landmarks.
  EXPECT_LT(worst_residual, 1e-9);
}

TEST(Seif, SparsificationKeepsTheExactMeanAndAPositiveDefiniteInformation) {
  // Run without sparsifying (a large active limit), then sparsify once to a small one.
  Seif seif = RunScene(Options(true, 100000), nullptr, 20);
  ASSERT_GT(seif.ActiveLandmarks().size(), 6u);
  Seif copy = seif;
  copy.SetMaxActiveLandmarks(6);
  copy.RecoverExactly();
  const Eigen::Index n = copy.information().total_dim();
  const Eigen::VectorXd before = copy.mean().head(n);
  copy.Sparsify({});
  EXPECT_LE(copy.ActiveLandmarks().size(), 6u);
  copy.RecoverExactly();
  EXPECT_LT((copy.mean().head(n) - before).cwiseAbs().maxCoeff(), 1e-8);
  const Eigen::MatrixXd omega = copy.information().ToDense();
  Eigen::LLT<Eigen::MatrixXd> llt(omega);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(Seif, SparsifiedEstimatesStayCloseToTheEkf) {
  DenseEkf ekf(config::Seif().start_pose_sigma());
  const Seif seif = RunScene(Options(false, 6), &ekf, 30);
  EXPECT_LT((seif.robot().translation() - ekf.mean().head<2>()).norm(), 0.05);
  for (int k = 0; k < seif.landmark_count(); ++k) {
    EXPECT_LT((seif.landmark(k) - ekf.mean().segment<2>(3 + 2 * k)).norm(), 0.1)
        << "landmark " << k;
  }
}

TEST(Seif, AmortizedRecoveryWithASmallRoundRobinBudgetConvergesToTheExactSolution) {
  config::Seif options = Options(false, 6);
  options.set_recovery_landmarks_per_step(3);  // far fewer than the scene's landmarks
  Seif amortized = RunScene(options, nullptr, 30);
  Seif exact = amortized;
  exact.RecoverExactly();
  // Each landmark is refreshed every landmark_count / 3 calls: convergence takes many calls.
  for (int i = 0; i < 3000; ++i) amortized.Recover();
  const Eigen::Index n = amortized.information().total_dim();
  EXPECT_LT((amortized.mean().head(n) - exact.mean().head(n)).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace reloc::seif
