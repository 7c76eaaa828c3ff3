#pragma once
// Joint compatibility branch and bound (J. Neira, J. D. Tardos, "Data Association in Stochastic
// Mapping Using the Joint Compatibility Test", IEEE T-RA 17(6), 2001), for the returns of one
// viewpoint against the map's landmarks. No DDS.
//
// A hypothesis pairs some returns with distinct landmarks (mutual exclusion: two returns of one
// viewpoint are never one landmark); the others stay unpaired. It is jointly compatible when the
// stacked innovation nu of its k pairs passes D^2 = nu^T S^-1 nu <= chi2(2k, p), where
//   S_ab = H_x,a P_xx H_x,b^T + [a = b] (H_m,a P_a H_m,a^T + Q)
// couples every pair through the one robot pose (the landmarks' own errors taken independent).
// The search keeps the jointly compatible hypothesis with the most pairs, the least D^2 among
// equals, visiting candidates nearest first and pruning branches that cannot pair more returns
// than the best so far. D^2 grows incrementally (a Cholesky factor extended two rows per pair),
// so a node costs O(k^2). A node budget bounds the worst case: past it the best hypothesis found
// so far is returned (and `exhausted` says so).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace reloc::seif {

struct PairCandidate {
  int landmark = -1;
  Eigen::Vector2d innovation = Eigen::Vector2d::Zero();  // z - h(mu), bearing wrapped
  Eigen::Matrix<double, 2, 3> h_robot = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Matrix2d own_covariance = Eigen::Matrix2d::Identity();  // H_m P_m H_m^T + Q
  double d2 = 0.0;  // the individual test: nu^T (H_x P_xx H_x^T + own)^-1 nu
};

struct JointAssociation {
  std::vector<int> landmark_of_return;  // per return: a landmark, or -1 (unpaired)
  int pairs = 0;
  double d2 = 0.0;  // the joint D^2 of the hypothesis
  std::uint64_t nodes = 0;
  bool exhausted = false;  // the node budget ran out: the best hypothesis found until then
};

// The chi-square quantile of `dof` degrees of freedom at probability p (0 < p < 1), by the
// Wilson-Hilferty approximation (relative error under 1 % from 2 degrees of freedom).
double ChiSquareQuantile(int dof, double p);

// `candidates[i]`: the individually compatible landmarks of return i (any order). `p`: the
// joint test's probability, e.g. 0.99.
JointAssociation AssociateJointly(const std::vector<std::vector<PairCandidate>>& candidates,
                                  const Eigen::Matrix3d& robot_covariance,
                                  double p,
                                  std::uint64_t node_budget);

// The earlier rule, for comparison: pairs taken nearest first (least d2), one to one; per return
// its landmark or -1.
std::vector<int> AssociateNearestFirst(const std::vector<std::vector<PairCandidate>>& candidates);

}  // namespace reloc::seif
