#include "reloc/seif/joint_compatibility.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace reloc::seif {
namespace {

// The standard normal quantile, by bisection on the distribution function (erfc): exact to
// double precision in 80 halvings, and called once per search.
double NormalQuantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double WilsonHilferty(int dof, double z) {
  const double k = static_cast<double>(dof);
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

class Search {
 public:
  Search(const std::vector<std::vector<PairCandidate>>& candidates,
         const Eigen::Matrix3d& robot_covariance,
         double p,
         std::uint64_t budget)
      : candidates_(candidates), p_xx_(robot_covariance), budget_(budget) {
    const std::size_t n = candidates.size();
    const double z = NormalQuantile(p);
    quantile_.resize(n + 1, 0.0);
    for (std::size_t k = 1; k <= n; ++k) quantile_[k] = WilsonHilferty(static_cast<int>(2 * k), z);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      order_[i].resize(candidates[i].size());
      for (std::size_t c = 0; c < order_[i].size(); ++c) order_[i][c] = c;
      std::sort(order_[i].begin(), order_[i].end(), [&](std::size_t a, std::size_t b) {
        const auto& ca = candidates[i][a];
        const auto& cb = candidates[i][b];
        return ca.d2 < cb.d2 || (ca.d2 == cb.d2 && ca.landmark < cb.landmark);
      });
    }
    l_ = Eigen::MatrixXd::Zero(2 * static_cast<Eigen::Index>(n), 2 * static_cast<Eigen::Index>(n));
    y_ = Eigen::VectorXd::Zero(2 * static_cast<Eigen::Index>(n));
    current_.assign(n, -1);
    best_.landmark_of_return.assign(n, -1);
  }

  JointAssociation Run() {
    Visit(0, 0, 0.0);
    return best_;
  }

 private:
  struct Paired {
    std::size_t return_index;
    const PairCandidate* candidate;
  };

  void Visit(std::size_t i, int pairs, double d2) {
    ++best_.nodes;
    const std::size_t n = candidates_.size();
    if (i == n) {
      if (pairs > best_.pairs || (pairs == best_.pairs && d2 < best_.d2)) {
        best_.pairs = pairs;
        best_.d2 = d2;
        best_.landmark_of_return = current_;
      }
      return;
    }
    for (const std::size_t c : order_[i]) {
      if (best_.nodes >= budget_) {
        best_.exhausted = true;
        return;
      }
      const PairCandidate& cand = candidates_[i][c];
      const bool taken = std::any_of(paired_.begin(), paired_.end(), [&](const Paired& q) {
        return q.candidate->landmark == cand.landmark;
      });
      if (taken) continue;
      double next_d2 = 0.0;
      if (!Extend(cand, pairs, d2, &next_d2)) continue;
      paired_.push_back({i, &cand});
      current_[i] = cand.landmark;
      Visit(i + 1, pairs + 1, next_d2);
      current_[i] = -1;
      paired_.pop_back();
    }
    if (best_.nodes >= budget_) {
      best_.exhausted = true;
      return;
    }
    // Return i unpaired, only while that can still pair more returns than the best so far.
    if (pairs + static_cast<int>(n - i - 1) > best_.pairs) Visit(i + 1, pairs, d2);
  }

  // Adds `cand` as pair number `k` to the factor L of S and y = L^-1 nu; false when the joint
  // test fails (then L and y past 2k are garbage, overwritten by the next try).
  bool Extend(const PairCandidate& cand, int k, double d2, double* next_d2) {
    const Eigen::Index m = 2 * k;
    const Eigen::Matrix<double, 3, 2> px_ht = p_xx_ * cand.h_robot.transpose();
    Eigen::Matrix2d s_nn = cand.h_robot * px_ht + cand.own_covariance;
    Eigen::Vector2d nu = cand.innovation;
    if (m > 0) {
      Eigen::MatrixXd cross(m, 2);  // S between the pairs so far and the new one
      for (int q = 0; q < k; ++q) cross.middleRows<2>(2 * q) = paired_[q].candidate->h_robot * px_ht;
      const Eigen::MatrixXd u =
          l_.topLeftCorner(m, m).triangularView<Eigen::Lower>().solve(cross);
      s_nn -= u.transpose() * u;
      nu -= u.transpose() * y_.head(m);
      l_.block(m, 0, 2, m) = u.transpose();
    }
    const Eigen::LLT<Eigen::Matrix2d> llt(s_nn);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Matrix2d l_nn = llt.matrixL();
    const Eigen::Vector2d y_n = l_nn.triangularView<Eigen::Lower>().solve(nu);
    *next_d2 = d2 + y_n.squaredNorm();
    if (!(*next_d2 <= quantile_[k + 1])) return false;
    l_.block<2, 2>(m, m) = l_nn;
    y_.segment<2>(m) = y_n;
    return true;
  }

  const std::vector<std::vector<PairCandidate>>& candidates_;
  Eigen::Matrix3d p_xx_;
  std::uint64_t budget_;
  std::vector<double> quantile_;
  std::vector<std::vector<std::size_t>> order_;
  Eigen::MatrixXd l_;
  Eigen::VectorXd y_;
  std::vector<Paired> paired_;
  std::vector<int> current_;
  JointAssociation best_;
};

}  // namespace

double ChiSquareQuantile(int dof, double p) { return WilsonHilferty(dof, NormalQuantile(p)); }

JointAssociation AssociateJointly(const std::vector<std::vector<PairCandidate>>& candidates,
                                  const Eigen::Matrix3d& robot_covariance,
                                  double p,
                                  std::uint64_t node_budget) {
  // Only returns with a candidate take part: the others stay unpaired whatever the hypothesis,
  // and would only loosen the bound.
  std::vector<std::size_t> with;
  std::vector<std::vector<PairCandidate>> reduced;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].empty()) continue;
    with.push_back(i);
    reduced.push_back(candidates[i]);
  }
  JointAssociation out;
  out.landmark_of_return.assign(candidates.size(), -1);
  if (reduced.empty()) return out;
  JointAssociation found;
  // Every return with exactly one candidate, all distinct: the hypothesis that pairs them all is
  // the only one with that many pairs, so when it passes the joint test it is the search's
  // answer. One test instead of a search (the common case of a well-localized robot).
  bool unique = true;
  std::vector<int> landmarks;
  for (const auto& c : reduced) {
    unique = unique && c.size() == 1;
    if (unique) landmarks.push_back(c.front().landmark);
  }
  if (unique) {
    std::sort(landmarks.begin(), landmarks.end());
    unique = std::adjacent_find(landmarks.begin(), landmarks.end()) == landmarks.end();
  }
  if (unique) {
    const auto k = static_cast<Eigen::Index>(reduced.size());
    Eigen::MatrixXd s(2 * k, 2 * k);
    Eigen::VectorXd nu(2 * k);
    for (Eigen::Index a = 0; a < k; ++a) {
      const PairCandidate& ca = reduced[a].front();
      nu.segment<2>(2 * a) = ca.innovation;
      const Eigen::Matrix<double, 3, 2> px_ht = robot_covariance * ca.h_robot.transpose();
      for (Eigen::Index b = 0; b < k; ++b) {
        s.block<2, 2>(2 * b, 2 * a) = reduced[b].front().h_robot * px_ht;
      }
      s.block<2, 2>(2 * a, 2 * a) += ca.own_covariance;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(s);
    const double d2 = llt.info() == Eigen::Success ? nu.dot(llt.solve(nu)) : INFINITY;
    if (d2 <= ChiSquareQuantile(static_cast<int>(2 * k), p)) {
      found.landmark_of_return.resize(reduced.size());
      for (std::size_t a = 0; a < reduced.size(); ++a) {
        found.landmark_of_return[a] = reduced[a].front().landmark;
      }
      found.pairs = static_cast<int>(k);
      found.d2 = d2;
      found.nodes = 1;
      unique = true;
    } else {
      unique = false;
    }
  }
  if (!unique) {
    found = Search(reduced, robot_covariance, p, std::max<std::uint64_t>(node_budget, 1)).Run();
  }
  for (std::size_t a = 0; a < with.size(); ++a) {
    out.landmark_of_return[with[a]] = found.landmark_of_return[a];
  }
  out.pairs = found.pairs;
  out.d2 = found.d2;
  out.nodes = found.nodes;
  out.exhausted = found.exhausted;
  return out;
}

std::vector<int> AssociateNearestFirst(const std::vector<std::vector<PairCandidate>>& candidates) {
  struct Pair {
    double d2;
    std::size_t return_index;
    int landmark;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    for (const auto& c : candidates[i]) pairs.push_back(Pair{c.d2, i, c.landmark});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d2 < b.d2 ||
           (a.d2 == b.d2 && (a.return_index < b.return_index ||
                             (a.return_index == b.return_index && a.landmark < b.landmark)));
  });
  std::vector<int> landmark_of_return(candidates.size(), -1);
  std::vector<int> taken;
  for (const Pair& p : pairs) {
    if (landmark_of_return[p.return_index] >= 0 ||
        std::find(taken.begin(), taken.end(), p.landmark) != taken.end()) {
      continue;
    }
    landmark_of_return[p.return_index] = p.landmark;
    taken.push_back(p.landmark);
  }
  return landmark_of_return;
}

}  // namespace reloc::seif
