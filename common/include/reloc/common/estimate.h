#pragma once
// A relocator's answer at one viewpoint: what every relocator produces (the core's Process), the
// `estimate` topic carries (reloc/node/convert.h) and the evaluator judges. Fields the topic does
// not carry (final_inliers, answer_held, generated_from, scoring_ms, moved_draws) are the core's
// diagnostics for the in-process tools.

#include <cstdint>
#include <vector>

#include "reloc/common/se2.h"
#include "reloc/common/types.h"

namespace reloc {

enum class RelocationState : std::uint8_t {
  kWaitingForMap = 0,  // no usable global map yet
  kNoHypothesis = 1,   // no hypothesis has been scored
  kCandidate = 2,      // a best hypothesis exists, not yet trustworthy
  kRelocated = 3,      // the confidence rule holds for the best hypothesis
};
const char* ToString(RelocationState state);  // "waiting-for-map", "relocated", ...

struct Estimate {
  StampedSeq stamp;
  RelocationState state = RelocationState::kWaitingForMap;
  bool valid = false;                 // a best hypothesis exists
  Pose2 global_from_local;            // psi (refined when options.refine)
  Pose2 raw_global_from_local;        // the best hypothesis' own psi
  Pose2 robot_in_global;              // psi * robot_in_local
  double best_ratio = 0.0;            // r_h = s_h / q_h
  double best_preference = 0.0;       // the preference rule's value
  double false_alarms = 0.0;          // |S_h| exp(-q_h KL(r_h || p0)): the confidence rule's value
  std::uint32_t best_inliers = 0;     // s_h
  std::uint32_t best_scorings = 0;    // q_h
  std::uint32_t refined_inliers = 0;  // features matched by the refinement
  // final_candidates: the chosen finalist's features within final_radius_m after refinement
  // (0 without finalists).
  std::uint32_t final_inliers = 0;
  // hold_answer: psi is the previous answer (refined again when that matched more), not the
  // chosen finalist's, which matched no more of the local map than it.
  bool answer_held = false;
  std::uint64_t best_id = 0;          // the best hypothesis' index (creation order)
  std::uint64_t hypotheses = 0;       // |S_h| after this viewpoint
  std::uint64_t features = 0;         // features in the local map that can be scored
  std::uint64_t new_features = 0;     // features first seen in this local map
  std::uint64_t generated_from = 0;   // queued features that made hypotheses at this viewpoint
  std::uint64_t queued_features = 0;  // new features still waiting for generation
  std::uint64_t new_hypotheses = 0;
  std::uint64_t pairs_scored = 0;
  double generation_ms = 0.0;
  double scoring_ms = 0.0;
  double compute_ms = 0.0;  // the whole viewpoint
  // Hybrid: n(i) and n'(i) of this viewpoint (the paper's Fig. 6); empty for other schemes.
  std::vector<std::uint32_t> group_sizes;
  std::vector<std::uint32_t> group_draws;
  // Hybrid: draws served by another group because theirs had no informative pair left (each
  // hypothesis scores a feature once, so a small top group runs dry).
  std::uint64_t moved_draws = 0;
};

}  // namespace reloc
