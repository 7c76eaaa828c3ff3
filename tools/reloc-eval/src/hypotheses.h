#pragma once
// reloc-eval --hypotheses-at: every hypothesis a relocator holds at a viewpoint, beside the
// truth (evaluation only): where it puts the robot against where the robot is, its s_h, q_h and
// preference, and how many features of the current local map it matches at the inlier radius
// as it stands and at the final radius once refined (what the finalists are chosen by). What
// generation made and what the decision could choose from, for a run that failed.
#include <cstdint>
#include <string>

#include "reloc/common/se2.h"
#include "reloc/relocator/incremental_ransac.h"

namespace reloc::evaluation {

// The columns after the caller's prefix.
std::string HypothesesCsvHeader();

// One CSV line per hypothesis of `relocator`, each starting with `prefix`. `chosen`: the
// estimate's hypothesis (-1: none); the local map's robot pose and the true one place the robot.
std::string HypothesisRows(const std::string& prefix,
                           const std::string& scheme,
                           std::uint64_t seq,
                           const relocator::IncrementalRansac& relocator,
                           std::int64_t chosen,
                           const Pose2& robot_in_local,
                           const Pose2& true_robot_in_world);

}  // namespace reloc::evaluation
