#pragma once
// The least-squares rigid 2-D transform (rotation and translation, no scale) that maps points
// `from` onto points `to` (Umeyama / Kabsch in the plane, closed form): the psi of a hypothesis
// from its three matched pairs, and the refinement of psi over all inliers.

#include <Eigen/Core>
#include <vector>

#include "reloc/common/se2.h"

namespace reloc::relocator {

// False when fewer than two pairs are given or the points coincide (no rotation is defined).
bool FitRigid2d(const Eigen::Vector2d* from,
                const Eigen::Vector2d* to,
                std::size_t count,
                Pose2* to_from_from);

inline bool FitRigid2d(const std::vector<Eigen::Vector2d>& from,
                       const std::vector<Eigen::Vector2d>& to,
                       Pose2* to_from_from) {
  if (from.size() != to.size()) return false;
  return FitRigid2d(from.data(), to.data(), from.size(), to_from_from);
}

}  // namespace reloc::relocator
