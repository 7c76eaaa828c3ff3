#include "batch_reference.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>

#include "reloc/common/range_bearing.h"

namespace reloc::eval {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Adds J^T W J and J^T W r of one factor whose Jacobian blocks act on the given state offsets.
void Accumulate(const std::vector<std::pair<int, Eigen::MatrixXd>>& blocks,
                const Eigen::MatrixXd& w,
                const Eigen::VectorXd& r,
                Triplets* h,
                Eigen::VectorXd* g) {
  for (const auto& [oa, ja] : blocks) {
    if (oa < 0) continue;
    g->segment(oa, ja.cols()) += ja.transpose() * w * r;
    for (const auto& [ob, jb] : blocks) {
      if (ob < 0) continue;
      const Eigen::MatrixXd block = ja.transpose() * w * jb;
      for (int i = 0; i < block.rows(); ++i) {
        for (int j = 0; j < block.cols(); ++j) h->emplace_back(oa + i, ob + j, block(i, j));
      }
    }
  }
}

}  // namespace

BatchSolution SolveBatch(const BatchProblem& p, int max_iterations) {
  const int n = static_cast<int>(p.odometry.size());
  BatchSolution s;
  s.poses.assign(n + 1, Pose2());
  for (int i = 0; i < n; ++i) s.poses[i + 1] = s.poses[i] * p.odometry[i].prev_from_current;
  if (p.poses.size() == s.poses.size()) s.poses = p.poses;
  s.landmarks = p.landmarks;
  const int pose_dim = 3 * n;  // pose 0 is fixed: poses 1..n, then landmarks
  const int dim = pose_dim + 2 * static_cast<int>(s.landmarks.size());
  auto pose_offset = [](std::size_t i) { return i == 0 ? -1 : 3 * static_cast<int>(i - 1); };
  const Eigen::Matrix2d q_inv = Eigen::Vector2d(1.0 / (p.range_sigma_m * p.range_sigma_m),
                                                1.0 / (p.bearing_sigma_rad * p.bearing_sigma_rad))
                                    .asDiagonal();

  for (s.iterations = 0; s.iterations < max_iterations; ++s.iterations) {
    Triplets h;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
    for (int i = 0; i < n; ++i) {  // odometry factors
      const Pose2& a = s.poses[i];
      const Pose2& b = s.poses[i + 1];
      const Eigen::Matrix2d rt = a.Rotation().transpose();
      const Eigen::Vector2d d = b.translation() - a.translation();
      const Eigen::Vector3d predicted((rt * d).x(), (rt * d).y(), b.theta() - a.theta());
      const auto& o = p.odometry[i];
      Eigen::Vector3d r(o.prev_from_current.x() - predicted(0),
                        o.prev_from_current.y() - predicted(1),
                        NormalizeAngle(o.prev_from_current.theta() - predicted(2)));
      const double sf = std::max(o.sigma_forward_m, p.min_translation_sigma_m);
      const double sl = std::max(o.sigma_lateral_m, p.min_translation_sigma_m);
      const double st = std::max(o.sigma_theta_rad, p.min_rotation_sigma_rad);
      const Eigen::Matrix3d w =
          Eigen::Vector3d(1 / (sf * sf), 1 / (sl * sl), 1 / (st * st)).asDiagonal();
      Eigen::Matrix2d drt;  // d R^T / d theta
      const double c = std::cos(a.theta()), sn = std::sin(a.theta());
      drt << -sn, c, -c, -sn;
      Eigen::MatrixXd ja = Eigen::MatrixXd::Zero(3, 3), jb = Eigen::MatrixXd::Zero(3, 3);
      ja.topLeftCorner<2, 2>() = -rt;
      ja.block<2, 1>(0, 2) = drt * d;
      ja(2, 2) = -1.0;
      jb.topLeftCorner<2, 2>() = rt;
      jb(2, 2) = 1.0;
      Accumulate({{pose_offset(i), ja}, {pose_offset(i + 1), jb}}, w, r, &h, &g);
    }
    for (const auto& obs : p.observations) {  // range-bearing factors
      const Pose2& x = s.poses[obs.pose];
      RangeBearingModel model;
      if (!LinearizeRangeBearing(
              Eigen::Vector3d(x.x(), x.y(), x.theta()), s.landmarks[obs.landmark], &model)) {
        continue;
      }
      Accumulate(
          {{pose_offset(obs.pose), model.h_robot}, {pose_dim + 2 * obs.landmark, model.h_landmark}},
          q_inv,
          RangeBearingInnovation(obs.z, model),
          &h,
          &g);
    }
    // A landmark without observations has no information: a tiny diagonal keeps the system
    // solvable without moving anything else measurably.
    for (int i = 0; i < dim; ++i) h.emplace_back(i, i, 1e-9);
    Eigen::SparseMatrix<double> hessian(dim, dim);
    hessian.setFromTriplets(h.begin(), h.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(hessian);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd step = solver.solve(g);  // J^T W J dx = J^T W r
    for (int i = 1; i <= n; ++i) {
      const auto seg = step.segment<3>(3 * (i - 1));
      s.poses[i] =
          Pose2(s.poses[i].x() + seg(0), s.poses[i].y() + seg(1), s.poses[i].theta() + seg(2));
    }
    for (std::size_t k = 0; k < s.landmarks.size(); ++k) {
      s.landmarks[k] += step.segment<2>(pose_dim + 2 * static_cast<int>(k));
    }
    if (step.cwiseAbs().maxCoeff() < 1e-6) {
      s.converged = true;
      break;
    }
  }
  return s;
}

}  // namespace reloc::eval
