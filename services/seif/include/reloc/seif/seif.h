#pragma once
// The Sparse Extended Information Filter (Thrun, Liu, Koller, Ng, Ghahramani, Durrant-Whyte,
// IJRR 2004; Probabilistic Robotics, tables 12.2 to 12.5) over the robot pose x = (x, y, theta)
// and 2-D landmarks m_j, in the local frame whose origin is the start pose. The state is kept in
// information form, Omega (block-sparse, info_matrix.h) and xi, with a recovered mean mu. Every
// operation touches the robot, its active landmarks (those linked to it) and a bounded number of
// others, so its cost does not grow with the map.
//
// Motion (odometry u in the robot frame, x' = g(x, u), G_x = dg/dx, noise R in the world):
//   Phi = G^-T Omega G^-1   (only the robot's row and column change)
//   Omega' = Phi - Phi F_x^T (R^-1 + F_x Phi F_x^T)^-1 F_x Phi
//   xi' = xi + (Omega' - Omega) mu + Omega' F_x^T delta,   mu_x' = mu_x + delta
// Measurement of landmark j, z = (range, bearing), Jacobian H = [H_x 0 .. H_j ..], noise Q:
//   Omega += H^T Q^-1 H,   xi += H^T Q^-1 (z - h(mu) + H mu)
// or of landmark j alone (the pose taken as known, Q' = Q + H_x Sigma_x H_x^T):
//   Omega_jj += H_j^T Q'^-1 H_j,   xi_j += H_j^T Q'^-1 (z - h(mu) + H_j mu_j)
// Sparsification, active set m+ kept, m0 deactivated (m- the rest), Omega0 = Omega over x, m+, m0:
//   Omega~ = Omega - Omega0 F_m0 (F_m0^T Omega0 F_m0)^-1 F_m0^T Omega0
//                  + Omega0 F_x,m0 (F_x,m0^T Omega0 F_x,m0)^-1 F_x,m0^T Omega0
//                  - Omega F_x (F_x^T Omega F_x)^-1 F_x^T Omega,     xi~ = xi + (Omega~ - Omega) mu
// Amortized recovery: Gauss-Seidel, mu_i = Omega_ii^-1 (xi_i - sum_{j != i} Omega_ij mu_j), over
// the robot, the active landmarks and a round-robin share of the others.

#include <Eigen/Core>
#include <vector>

#include "reloc/common/types.h"
#include "reloc/seif/info_matrix.h"
#include "scenario.pb.h"

namespace reloc::seif {

class Seif {
 public:
  explicit Seif(const config::Seif& options);

  // Motion update by one odometry step (measured in the previous robot frame).
  void Predict(const OdometryStep& odometry);

  // A new landmark at `position` (local frame) with no information yet; returns its index
  // (0-based, stable). Its first Observe gives it information.
  int AddLandmark(const Eigen::Vector2d& position);

  // Measurement update: landmark `landmark` seen as `z` with noise covariance `q` (range, bearing).
  // False (and nothing changed) when the landmark's mean is on the robot: no bearing there.
  bool Observe(int landmark, const RangeBearing& z, const Eigen::Matrix2d& q);
  // The same for the landmark alone: the robot's pose taken as known (its covariance `robot_cov`
  // added to the measurement's, projected), so the landmark gains information and the robot
  // none, and no link between them is made.
  bool ObserveLandmarkOnly(int landmark,
                           const RangeBearing& z,
                           const Eigen::Matrix2d& q,
                           const Eigen::Matrix3d& robot_cov);

  // Keeps at most max_active_landmarks linked to the robot: those in `preferred` first (e.g. the
  // ones observed now, most informative first), then the others in index order.
  void Sparsify(const std::vector<int>& preferred);

  // Changes the active-set limit (e.g. to sparsify a filter built without sparsification).
  void SetMaxActiveLandmarks(std::uint32_t limit) { options_.set_max_active_landmarks(limit); }

  // Refreshes the mean: amortized (bounded) or exact, per the options.
  void Recover();
  void RecoverExactly();

  Pose2 robot() const;
  Eigen::Vector2d landmark(int k) const;
  int landmark_count() const { return info_.size() - 1; }
  std::vector<int> ActiveLandmarks() const;  // linked to the robot, ascending

  // Largest |robot-m0 entry| the last sparsification computed (zero in exact arithmetic; it is
  // then cleared), relative to the largest robot-block entry: a check on the formula.
  double sparsification_residual() const { return sparsification_residual_; }

  const InfoMatrix& information() const { return info_; }
  const Eigen::VectorXd& information_vector() const { return xi_; }
  const Eigen::VectorXd& mean() const { return mu_; }

 private:
  static int Var(int landmark) { return landmark + 1; }
  // Observe (robot_cov null) and ObserveLandmarkOnly.
  bool Update(int landmark,
              const RangeBearing& z,
              const Eigen::Matrix2d& q,
              const Eigen::Matrix3d* robot_cov);
  void GaussSeidel(int var);

  config::Seif options_;
  InfoMatrix info_;
  Eigen::VectorXd xi_;
  Eigen::VectorXd mu_;
  int next_recovery_ = 0;  // round-robin cursor over landmarks
  double sparsification_residual_ = 0.0;
};

}  // namespace reloc::seif
