#pragma once
// Incremental RANSAC (the paper's section IV): relocation of the local map in the global map.
//
// Kept across viewpoints: the feature list (every local-map feature, its latest position) and the
// hypothesis list S_h (psi, s_h inliers, q_h scorings). Each viewpoint (Process):
//  1. take the local map: new features join (and queue for generation), known ones take their
//     updated positions, features missing from the map (or not finite) leave the scoring;
//  2. generate hypotheses from at most max_new_features_per_viewpoint queued features: for each,
//     triples_per_feature triples of features covisible with it (observed at the viewpoint where
//     it arrived), matched to congruent landmark triples (TriangleIndex), psi the least-squares
//     rigid fit of the three pairs;
//  3. score exactly N_p feature-hypothesis pairs chosen by the order rule (or until the time
//     budget ends); the memory of pairs scored at this viewpoint is cleared at the next one;
//  4. prefer a hypothesis (preference rule), refine its psi over its inliers, and state how far
//     the answer can be trusted.
//
// Choices the paper leaves open (documented in services/ransac-relocator/README.md):
//  - follow_tolerance_m > 0: a hypothesis keeps its three feature-landmark pairs, and psi is
//    fitted again to its features' current positions once one has moved by more than that (as
//    long as the pairs stay congruent within triangle_tolerance_m); 0: psi fixed (the paper).
//  - A pair is counted (q_h, and the budget) only when it carries information: its feature is not
//    one of h's three generating features (inliers by construction), and h maps it inside the
//    mapped area (outside, no landmark can match).
//  - Order rules. Depth-first: a random unstarted hypothesis (S_h in random order) is scored with
//    every feature in arrival order before the next; when S_h is empty, started hypotheses take
//    the features that arrived since. Breadth-first: a random unstarted feature (S_o) is scored
//    with every hypothesis in creation order before the next; then started features take the
//    hypotheses created since. Hybrid: the paper's groups, n'(i) = ceil(alpha n(i) f_w(i)) draws
//    from group i (a hypothesis drawn uniformly, with replacement), groups fixed for the
//    viewpoint. Exhaustive: every (feature, hypothesis) pair exactly once, no budget.
//  - No pair is scored twice for a hypothesis (a repeat is no new evidence, and counting it makes
//    r_h of a hypothesis with few informative features look certain): each hypothesis walks the
//    features in arrival order, once. Feature choice (hybrid): CURSOR, that walk from a random
//    start; or the paper's NEAREST_TO_SAMPLE, the feature nearest under h to a uniform point of
//    the mapped area (the first of the 8 nearest that h maps inside and has not scored at this
//    viewpoint; the paper's rule repeats pairs across viewpoints), the walk when none is left.
//  - Preference: WILSON (lower confidence bound), SIGNIFICANCE (evidence against chance) or the
//    paper's RATIO; q_h = 0 is never preferred;
//    ties go to the larger q_h, then to the older hypothesis. The groups are always the paper's,
//    floor(k r_h) of the raw ratio (a first inlier lifts a hypothesis to the top group at once).
//
// Deterministic: the same options, seed and local maps give the same estimates (no clock enters
// the result unless time_budget_ms is set).
//
// Sources, one job each (src/): incremental_ransac.cpp (the maps in, the local map's features),
// generation.cpp (step 2), scoring.cpp (step 3: what the order rules share; each rule in its
// own order_*.cpp behind order_rule.h), preference.cpp (the ranking rules and the hybrid's
// groups), decision.cpp (step 4).

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "reloc/common/estimate.h"
#include "reloc/common/point_index.h"
#include "reloc/common/rng.h"
#include "reloc/common/se2.h"
#include "reloc/common/types.h"
#include "reloc/relocator/landmark_grid.h"
#include "reloc/relocator/order_rule.h"
#include "reloc/relocator/triangle_hash.h"
#include "reloc/relocator/triangle_index.h"
#include "scenario.pb.h"

namespace reloc::relocator {

const char* SchemeName(config::Relocator::Scheme scheme);  // "hybrid", "depth-first", ...
// Parses "hybrid", "depth-first", "breadth-first", "exhaustive"; false if unknown.
bool ParseScheme(const std::string& name, config::Relocator::Scheme* scheme);
// "significance", "wilson", "ratio"; and "cursor", "nearest" (command-line names).
const char* PreferenceName(config::Relocator::Preference preference);
bool ParsePreference(const std::string& name, config::Relocator::Preference* preference);
const char* FeatureChoiceName(config::Relocator::FeatureChoice choice);
bool ParseFeatureChoice(const std::string& name, config::Relocator::FeatureChoice* choice);

struct RelocatorStats {
  std::uint64_t viewpoints = 0;
  std::uint64_t rejected_viewpoints = 0;  // repeated or older than the last processed
  std::uint64_t non_finite_features = 0;  // per local map and feature
  // Known features missing from a later local map, or in it but not finite (then counted in both).
  std::uint64_t vanished_features = 0;
  std::uint64_t duplicate_feature_ids = 0;
  std::uint64_t triples = 0;
  std::uint64_t hypotheses = 0;
  std::uint64_t pairs_scored = 0;
  std::uint64_t refits = 0;            // hypotheses fitted again to their features' new positions
  std::uint64_t refits_refused = 0;    // ...not: the three pairs were no longer congruent
  std::uint64_t regenerations = 0;     // features queued again: moved beyond regenerate_moved_m
  std::uint64_t verify_rejected = 0;   // congruent triples' hypotheses that failed pre-verification
  std::uint64_t unscorable_draws = 0;  // draws that found no informative pair (budget not met)
  std::uint64_t map_updates = 0;
  std::uint64_t local_map_restarts = 0;  // a local map with a new map_id (the mapper restarted)
};

// One scored pair, recorded when a trace is set (tests, the paper's Fig. 6).
struct ScoredPair {
  std::uint32_t hypothesis;
  std::uint32_t feature_id;
  bool inlier;
  std::int32_t group;  // hybrid: the group it was drawn from; -1 otherwise
};

// n'(i) = ceil(alpha n(i) 2^(m i)) with alpha the largest that keeps sum n'(i) <= total; the
// remainder (fewer than the number of groups) goes to the groups whose next step comes first
// (ties: the higher group). With more non-empty groups than `total`, the highest get one each.
std::vector<std::uint32_t> PlanGroupDraws(const std::vector<std::uint32_t>& group_sizes,
                                          double exponent,
                                          std::uint32_t total);

// The Wilson score interval's lower bound for s successes in q trials (0 when q = 0).
double WilsonLowerBound(std::uint32_t s, std::uint32_t q, double z);
// q KL(s/q || p0) when s/q > p0, else 0: -log of the Chernoff bound on P(X >= s), X ~ B(q, p0).
double ChanceSurprise(std::uint32_t s, std::uint32_t q, double p0);

// The global map, indexed once: inlier grid, landmark pairs by distance, chance rate.
struct GlobalMapIndex {
  GlobalMapIndex(const GlobalMap& map, const config::Relocator& options);
  // `triangles` and `hashed` point at `grid`: never copied or moved (held by shared_ptr).
  GlobalMapIndex(const GlobalMapIndex&) = delete;
  GlobalMapIndex& operator=(const GlobalMapIndex&) = delete;
  // Congruent map triangles by the scenario's index (one of the two below is built).
  std::size_t MatchTriangle(const std::array<Eigen::Vector2d, 3>& triangle,
                            std::vector<TriangleMatch>* out) const;
  // What the scenario's index holds (landmark pairs or triangles) and its bytes.
  std::size_t index_entries() const;
  std::size_t index_bytes() const;
  // For a log line: "N landmark pairs (M MB)" or "N triangles (M MB)".
  std::string Describe() const;
  GlobalMap map;
  LandmarkGrid grid;
  config::Relocator::Index kind = config::Relocator::PAIR_BANDS;
  TriangleIndex triangles;   // PAIR_BANDS
  TriangleHash hashed;       // TRIANGLE_HASH
  double chance_rate = 0.0;  // P(a uniform point of the mapped area is within r of a landmark)
  double build_ms = 0.0;
};

class IncrementalRansac {
 public:
  IncrementalRansac(const config::Relocator& options, std::uint64_t seed);
  // With an order rule of one's own instead of the scheme's (order_rule.h; null: the scheme's).
  IncrementalRansac(const config::Relocator& options,
                    std::uint64_t seed,
                    std::unique_ptr<OrderRule> rule);

  // Indexes the map. An empty map, or one with no landmark inside a valid mapped area, is refused
  // (false, *why says why) and the relocator keeps waiting. A different map replaces the current
  // one and restarts the estimation (hypotheses refer to landmarks of the old map); the same map
  // again changes nothing.
  bool SetGlobalMap(const GlobalMap& map, std::string* why);
  bool has_map() const { return index_ != nullptr; }
  const GlobalMapIndex* map_index() const { return index_.get(); }

  // One viewpoint. std::nullopt for a viewpoint already processed or older (counted). A local
  // map with another map_id than the last one (the mapper started over) restarts the estimation
  // first (counted in local_map_restarts).
  std::optional<Estimate> Process(const LocalMap& local);

  const RelocatorStats& stats() const { return stats_; }
  const config::Relocator& options() const { return options_; }
  std::size_t hypothesis_count() const { return hyps_.size(); }
  // Records every scored pair into `trace` (nullptr: off).
  void set_trace(std::vector<ScoredPair>* trace) { trace_ = trace; }

  // psi refined by least squares over the active features it puts within the inlier radius of a
  // landmark (kRefineRounds rounds); *matched: the features of the last fit (0: psi unchanged,
  // fewer than 3 matched).
  Pose2 Refine(const Pose2& psi, std::uint32_t* matched) const;
  // Active features that psi puts within `radius` of a landmark.
  std::uint32_t CountWithin(const Pose2& psi, double radius) const;

  struct HypothesisView {
    Pose2 global_from_local;
    std::uint32_t inliers, scorings;
    double preference;
    std::array<std::uint32_t, 3> feature_ids;
    std::vector<std::uint32_t> verified_ids;  // the features its pre-verification used
  };
  HypothesisView hypothesis(std::size_t h) const;

  // verify_features at most (the scenario's validation holds it there).
  static constexpr std::uint32_t kMaxVerifyFeatures = 16;

 private:
  struct Hypothesis {
    double x, y, c, s, theta;  // global = R(theta) local + (x, y); c, s = cos, sin theta
    std::uint32_t inliers = 0, scorings = 0;
    std::array<std::uint32_t, 3> generators;  // feature slots
    // The features its pre-verification used, never scored for it: verified_pool_[verified_begin,
    // verified_begin + verified_count) (nothing held per hypothesis when verification is off).
    std::uint32_t verified_begin = 0;
    std::uint32_t verified_count = 0;
    std::array<int, 3> landmarks;  // their global landmarks
    std::uint64_t fitted_at = 0;   // move counter when psi was fitted
    // Its walk through arrival_, each feature examined once in the hypothesis' life: forward
    // from `start` to the newest feature (`forward`), then from 0 up to `start` (`back`). The
    // depth-first and exhaustive rules start at 0; the hybrid at a random arrived feature.
    std::uint32_t start = 0;
    std::uint32_t forward = 0;
    std::uint32_t back = 0;
    std::int32_t group = 0;
    std::uint32_t group_pos = 0;
    double preference = 0.0;
  };
  struct Feature {
    std::uint32_t id = 0;
    double x = 0.0, y = 0.0;
    bool active = false;
    std::int32_t order_pos = -1;           // position in order_ while active
    std::vector<std::uint32_t> covisible;  // ids observed with it when it arrived (until used)
    std::uint32_t next_hypothesis = 0;     // breadth-first: hypotheses [0, next) scored with it
    std::uint64_t seen_seq = 0;            // last local map that held it
    double fit_x = 0.0, fit_y = 0.0;       // its position when it last counted as moved
    std::uint64_t moved_at = 0;            // move counter then
    double gen_x = 0.0, gen_y = 0.0;       // its position when it last generated
    bool generated = false;                // it has generated at least once
    bool queued = false;                   // waiting in queue_
  };

  void Reset();
  void TakeLocalMap(const LocalMap& local, Estimate* out);
  void Activate(std::uint32_t slot);
  void Deactivate(std::uint32_t slot);
  void Generate(Estimate* out);
  void GenerateFrom(std::uint32_t slot);
  void AddHypothesis(const Pose2& psi,
                     const std::array<std::uint32_t, 3>& generators,
                     const std::array<int, 3>& landmarks,
                     const std::uint32_t* verified = nullptr,
                     std::uint32_t verified_count = 0);
  // psi fitted again to the current positions of h's features if one has moved since.
  void Follow(Hypothesis& h);
  void SetPsi(Hypothesis& h, const Pose2& psi);
  // Step 3: the order rule spends the budget, through a Context (scoring.cpp: the
  // ScoringContext over this relocator's state).
  class Context;
  void Score(Estimate* out);
  // Scores (h, feature slot) if informative; returns whether it was scored.
  bool TryPair(std::uint32_t h, std::uint32_t slot, std::int32_t group);
  bool Informative(const Hypothesis& h, std::uint32_t slot, double* gx, double* gy) const;
  int NextCursorFeature(Hypothesis& h, std::uint32_t h_index);
  int NearestToSample(std::uint32_t h_index);
  bool DeadlinePassed() const;
  void Touch(std::uint32_t h);
  void Regroup();
  int GroupOf(double ratio) const;
  double Preference(std::uint32_t s, std::uint32_t q) const;
  void Conclude(const LocalMap& local, Estimate* out);
  // The finalist that matches most features (final_candidates), or `best` itself.
  std::int64_t ChooseFinalist(std::int64_t best, std::uint32_t* final_inliers) const;
  // hold_answer: the previous answer instead of `out`'s when the chosen finalist, elsewhere,
  // matches no more features at the final radius; remembers the answer given.
  void HoldAnswer(const Pose2& robot_in_local, Estimate* out);
  double FinalRadius() const;  // final_radius_m, or the inlier radius

  config::Relocator options_;
  std::uint64_t seed_;
  RandomStream rng_;
  std::shared_ptr<const GlobalMapIndex> index_;
  RelocatorStats stats_;
  std::vector<ScoredPair>* trace_ = nullptr;
  std::uint64_t last_seq_ = 0;
  std::optional<Pose2> held_;  // hold_answer: the last answer's psi
  bool any_viewpoint_ = false;
  std::uint64_t map_id_ = 0;  // of the local maps being processed
  std::uint64_t moves_ = 0;   // features moved beyond follow_tolerance_m, ever (a clock)

  std::vector<Feature> features_;
  std::unordered_map<std::uint32_t, std::uint32_t> slot_of_id_;
  std::vector<std::uint32_t> order_;    // active feature slots (any order)
  std::vector<std::uint32_t> arrival_;  // every slot, arrival order (batches shuffled)
  std::vector<std::uint32_t> queue_;    // slots waiting for generation (FIFO)
  std::size_t queue_head_ = 0;

  std::vector<Hypothesis> hyps_;
  std::vector<std::uint32_t> verified_pool_;        // feature slots, see Hypothesis::verified_begin
  std::vector<std::vector<std::uint32_t>> groups_;  // hybrid: members per group
  std::vector<std::uint32_t> touched_;
  std::vector<bool> is_touched_;
  std::unordered_set<std::uint64_t> scored_now_;  // pairs scored at this viewpoint

  OrderRuleHolder rule_;  // the scheme's order rule and its bookkeeping

  // NEAREST_TO_SAMPLE: the active features, rebuilt at every viewpoint (read-only: copies share).
  std::shared_ptr<const PointIndex2d> local_index_;
  std::vector<std::uint32_t> local_index_slots_;
  bool nearest_choice_ = false;  // the hybrid with NEAREST_TO_SAMPLE: keeps scored_now_
  std::chrono::steady_clock::time_point deadline_;
  bool has_deadline_ = false;
};

}  // namespace reloc::relocator
