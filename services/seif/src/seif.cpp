#include "reloc/seif/seif.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "reloc/common/range_bearing.h"

namespace reloc::seif {
namespace {

// Stacked-vector segment of `vars` gathered into one dense vector.
Eigen::VectorXd GatherVector(const InfoMatrix& info,
                             const std::vector<int>& vars,
                             const Eigen::VectorXd& v) {
  int n = 0;
  for (const int var : vars) n += info.dim(var);
  Eigen::VectorXd out(n);
  int at = 0;
  for (const int var : vars) {
    out.segment(at, info.dim(var)) = v.segment(info.offset(var), info.dim(var));
    at += info.dim(var);
  }
  return out;
}

void ScatterVector(const InfoMatrix& info,
                   const std::vector<int>& vars,
                   const Eigen::VectorXd& dense,
                   Eigen::VectorXd* v) {
  int at = 0;
  for (const int var : vars) {
    v->segment(info.offset(var), info.dim(var)) = dense.segment(at, info.dim(var));
    at += info.dim(var);
  }
}

// The robot and the landmarks linked to it, robot first, then ascending.
std::vector<int> RobotAndNeighbours(const InfoMatrix& info) {
  std::vector<int> vars{0};
  for (const auto& [j, block] : info.row(0)) {
    if (j != 0) vars.push_back(j);
  }
  std::sort(vars.begin() + 1, vars.end());
  return vars;
}

}  // namespace

Seif::Seif(const config::Seif& options) : options_(options) {
  info_.AddVariable(3);
  const double information = 1.0 / (options.start_pose_sigma() * options.start_pose_sigma());
  info_.AddBlock(0, 0, Eigen::Matrix3d::Identity() * information);
  xi_ = Eigen::VectorXd::Zero(64);
  mu_ = Eigen::VectorXd::Zero(64);
}

int Seif::AddLandmark(const Eigen::Vector2d& position) {
  const int var = info_.AddVariable(2);
  if (info_.total_dim() > xi_.size()) {
    // Capacity doubling: adding a landmark costs amortized constant time.
    const Eigen::Index old_size = xi_.size();
    const Eigen::Index new_size = std::max<Eigen::Index>(info_.total_dim(), 2 * old_size);
    xi_.conservativeResize(new_size);
    mu_.conservativeResize(new_size);
    xi_.tail(new_size - old_size).setZero();
    mu_.tail(new_size - old_size).setZero();
  }
  mu_.segment<2>(info_.offset(var)) = position;
  xi_.segment<2>(info_.offset(var)).setZero();  // no information yet: xi = Omega mu = 0
  return var - 1;
}

void Seif::Predict(const OdometryStep& odometry) {
  // The xi update below keeps the residual xi - Omega mu unchanged, while the robot's
  // information falls by the motion noise: a robot residual left by amortized recovery would be
  // magnified by (new / old robot covariance), e.g. 10^4 for a lost step's noise. Make the
  // robot's mean consistent with its row first (exact with exact recovery: then a no-op).
  GaussSeidel(0);
  const double theta = mu_(2);
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double dx = odometry.prev_from_current.x();
  const double dy = odometry.prev_from_current.y();
  const Eigen::Vector3d delta(c * dx - s * dy, s * dx + c * dy, odometry.prev_from_current.theta());
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  g(0, 2) = -s * dx - c * dy;
  g(1, 2) = c * dx - s * dy;

  const double sf = std::max(odometry.sigma_forward_m, options_.min_translation_sigma_m());
  const double sl = std::max(odometry.sigma_lateral_m, options_.min_translation_sigma_m());
  const double st = std::max(odometry.sigma_theta_rad, options_.min_rotation_sigma_rad());
  Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
  v.topLeftCorner<2, 2>() << c, -s, s, c;
  const Eigen::Matrix3d r =
      v * Eigen::Vector3d(sf * sf, sl * sl, st * st).asDiagonal() * v.transpose();

  // Omega_bar = Phi - Phi_{:,x} K Phi_{x,:}, Phi = T^T Omega T, T = diag(G^-1, I): only the
  // robot's rows and columns of Phi differ from Omega, and the correction has rank 3, so the
  // update costs O(n^2) in the active-set size n, not a dense O(n^3) product.
  const std::vector<int> vars = RobotAndNeighbours(info_);
  InfoMatrix::BlockCache cache;
  const Eigen::MatrixXd omega = info_.Gather(vars, &cache);
  const Eigen::Matrix3d g_inv = g.inverse();
  Eigen::MatrixXd omega_bar = omega;
  omega_bar.topRows<3>() = g_inv.transpose() * omega.topRows<3>();
  omega_bar.leftCols<3>() = omega_bar.leftCols<3>() * g_inv;
  const Eigen::Matrix3d k = (r.inverse() + omega_bar.topLeftCorner<3, 3>()).inverse();
  const Eigen::MatrixXd p = omega_bar.leftCols<3>();
  omega_bar.noalias() -= p * (k * p.transpose());
  omega_bar = 0.5 * (omega_bar + omega_bar.transpose());

  const Eigen::VectorXd mu = GatherVector(info_, vars, mu_);
  Eigen::VectorXd xi = GatherVector(info_, vars, xi_);
  xi.noalias() += omega_bar * mu;
  xi.noalias() -= omega * mu;
  xi.noalias() += omega_bar.leftCols<3>() * delta;
  ScatterVector(info_, vars, xi, &xi_);
  info_.Scatter(cache, omega_bar, 0.0);
  mu_.head<3>() += delta;
}

bool Seif::Observe(int landmark, const RangeBearing& z, const Eigen::Matrix2d& q) {
  return Update(landmark, z, q, nullptr);
}

bool Seif::ObserveLandmarkOnly(int landmark,
                               const RangeBearing& z,
                               const Eigen::Matrix2d& q,
                               const Eigen::Matrix3d& robot_cov) {
  return Update(landmark, z, q, &robot_cov);
}

bool Seif::Update(int landmark,
                  const RangeBearing& z,
                  const Eigen::Matrix2d& q,
                  const Eigen::Matrix3d* robot_cov) {
  const int j = Var(landmark);
  const Eigen::Vector3d x = mu_.head<3>();
  const Eigen::Vector2d m = mu_.segment<2>(info_.offset(j));
  RangeBearingModel model;
  if (!LinearizeRangeBearing(x, m, &model)) return false;  // a landmark on the robot
  const auto& hx = model.h_robot;
  const auto& hm = model.h_landmark;
  const Eigen::Vector2d innovation = RangeBearingInnovation(z, model);
  if (robot_cov != nullptr) {  // the landmark alone, the pose taken as known
    const Eigen::Matrix2d q_inv = (q + hx * *robot_cov * hx.transpose()).inverse();
    info_.AddBlock(j, j, hm.transpose() * q_inv * hm);
    xi_.segment<2>(info_.offset(j)) += hm.transpose() * q_inv * (innovation + hm * m);
    return true;
  }
  const Eigen::Matrix2d q_inv = q.inverse();
  const Eigen::Vector2d target = innovation + hx * x + hm * m;
  info_.AddBlock(0, 0, hx.transpose() * q_inv * hx);
  info_.AddBlock(0, j, hx.transpose() * q_inv * hm);
  info_.AddBlock(j, j, hm.transpose() * q_inv * hm);
  xi_.head<3>() += hx.transpose() * q_inv * target;
  xi_.segment<2>(info_.offset(j)) += hm.transpose() * q_inv * target;
  return true;
}

std::vector<int> Seif::ActiveLandmarks() const {
  std::vector<int> active;
  for (const auto& [j, block] : info_.row(0)) {
    if (j != 0) active.push_back(j - 1);
  }
  std::sort(active.begin(), active.end());
  return active;
}

void Seif::Sparsify(const std::vector<int>& preferred) {
  const std::vector<int> active = ActiveLandmarks();
  const std::size_t limit = options_.max_active_landmarks();
  if (active.size() <= limit) return;
  // Bookkeeping over the active set only (sorted), never over the whole map.
  std::vector<int> keep;
  std::vector<bool> kept(active.size(), false);
  auto try_keep = [&](int landmark) {
    const auto it = std::lower_bound(active.begin(), active.end(), landmark);
    if (keep.size() >= limit || it == active.end() || *it != landmark) return;
    const auto slot = static_cast<std::size_t>(it - active.begin());
    if (kept[slot]) return;
    keep.push_back(landmark);
    kept[slot] = true;
  };
  for (const int landmark : preferred) try_keep(landmark);
  for (const int landmark : active) try_keep(landmark);

  // Variables: x, m+ (kept), m0 (deactivated); local index sets into the gathered matrix.
  std::vector<int> vars{0};
  for (const int landmark : keep) vars.push_back(Var(landmark));
  for (std::size_t slot = 0; slot < active.size(); ++slot) {
    if (!kept[slot]) vars.push_back(Var(active[slot]));
  }
  InfoMatrix::BlockCache cache;
  const Eigen::MatrixXd omega = info_.Gather(vars, &cache);
  const int n = static_cast<int>(omega.rows());
  const int m0_begin = 3 + 2 * static_cast<int>(keep.size());
  std::vector<int> m0, x_m0;
  for (int i = 0; i < 3; ++i) x_m0.push_back(i);
  for (int i = m0_begin; i < n; ++i) {
    m0.push_back(i);
    x_m0.push_back(i);
  }
  const Eigen::MatrixXd omega_m0 = omega(Eigen::all, m0);
  const Eigen::MatrixXd omega_x_m0 = omega(Eigen::all, x_m0);
  const Eigen::MatrixXd t1 =
      omega_m0 * Eigen::LDLT<Eigen::MatrixXd>(omega(m0, m0)).solve(omega_m0.transpose());
  const Eigen::MatrixXd t2 =
      omega_x_m0 * Eigen::LDLT<Eigen::MatrixXd>(omega(x_m0, x_m0)).solve(omega_x_m0.transpose());
  const Eigen::MatrixXd t3 =
      omega.leftCols<3>() *
      Eigen::LDLT<Eigen::Matrix3d>(omega.topLeftCorner<3, 3>()).solve(omega.topRows<3>());
  Eigen::MatrixXd sparsified = omega - t1 + t2 - t3;
  sparsified = 0.5 * (sparsified + sparsified.transpose());
  // The robot-m0 links vanish in exact arithmetic; make them exactly zero so they are dropped.
  sparsification_residual_ = sparsified.block(0, m0_begin, 3, n - m0_begin).cwiseAbs().maxCoeff() /
                             sparsified.topLeftCorner<3, 3>().cwiseAbs().maxCoeff();
  sparsified.block(0, m0_begin, 3, n - m0_begin).setZero();
  sparsified.block(m0_begin, 0, n - m0_begin, 3).setZero();

  const Eigen::VectorXd mu = GatherVector(info_, vars, mu_);
  Eigen::VectorXd xi = GatherVector(info_, vars, xi_);
  xi += (sparsified - omega) * mu;
  ScatterVector(info_, vars, xi, &xi_);
  info_.Scatter(cache, sparsified, 0.0);
}

void Seif::GaussSeidel(int var) {
  const auto& row = info_.row(var);
  const auto self = row.find(var);
  if (self == row.end()) return;  // no information yet
  // Fixed-size 3-vectors (a landmark uses the top two entries): no allocation per call.
  const int dim = info_.dim(var);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  b.head(dim) = xi_.segment(info_.offset(var), dim);
  for (const auto& [j, block] : row) {
    if (j == var) continue;
    const int offset = info_.offset(j);
    if (info_.dim(j) == 2) {
      b -= block.leftCols<2>() * mu_.segment<2>(offset);
    } else {
      b -= block * mu_.segment<3>(offset);
    }
  }
  if (dim == 2) {
    mu_.segment<2>(info_.offset(var)) =
        self->second.topLeftCorner<2, 2>().ldlt().solve(b.head<2>());
  } else {
    mu_.segment<3>(info_.offset(var)) = self->second.ldlt().solve(b);
  }
}

void Seif::Recover() {
  if (options_.exact_recovery()) {
    RecoverExactly();
    return;
  }
  std::vector<int> vars{0};
  for (const int landmark : ActiveLandmarks()) vars.push_back(Var(landmark));
  const int count = landmark_count();
  const int extra = std::min<int>(count, static_cast<int>(options_.recovery_landmarks_per_step()));
  for (int i = 0; i < extra; ++i) {
    vars.push_back(Var(next_recovery_));
    next_recovery_ = (next_recovery_ + 1) % count;
  }
  for (std::uint32_t sweep = 0; sweep < options_.recovery_sweeps(); ++sweep) {
    for (const int var : vars) GaussSeidel(var);
  }
}

void Seif::RecoverExactly() {
  const int n = info_.total_dim();
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < info_.size(); ++i) {
    for (const auto& [j, block] : info_.row(i)) {
      for (int a = 0; a < info_.dim(i); ++a) {
        for (int b = 0; b < info_.dim(j); ++b) {
          triplets.emplace_back(info_.offset(i) + a, info_.offset(j) + b, block(a, b));
        }
      }
    }
  }
  Eigen::SparseMatrix<double> omega(n, n);
  omega.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(omega);
  if (solver.info() != Eigen::Success) return;  // a landmark without information yet
  mu_.head(n) = solver.solve(xi_.head(n));
}

Pose2 Seif::robot() const { return Pose2(mu_(0), mu_(1), mu_(2)); }

Eigen::Vector2d Seif::landmark(int k) const { return mu_.segment<2>(info_.offset(Var(k))); }

}  // namespace reloc::seif
