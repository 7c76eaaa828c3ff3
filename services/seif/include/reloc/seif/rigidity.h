#pragma once
// Whether a landmark keeps its distances to the landmarks seen with it: the test that it is
// static before it may localize the robot (config::Seif::localize_confirm_s). The distance
// between two returns of one viewpoint does not depend on the robot's pose, so odometry drift
// and a wrong pose do not enter it; a moving object walking at a few centimetres a second
// changes it steadily. Per pair of landmarks observed together: the least-squares trend of their
// distance against time over the current episode (the pair seen together with no gap longer
// than gap_s); once the episode spans min_span_s with at least kMinSamples viewpoints the pair
// has a verdict: drifting when the trend is above speed_mps and significant at z standard errors
// (its residual scatter, at least kMinScatterM), held otherwise. A landmark is confirmed static
// while more of its pairs held than drifted. No DDS.
//
// Memory: one entry per pair of landmarks ever observed together (the map's co-visibility
// edges), kept with the smaller landmark of the pair; time per viewpoint: the pairs of the
// landmarks it observes, each found among its landmark's partners (a few dozen where the
// landmarks are dense), so it does not grow with the map.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace reloc::seif {

class PairRigidity {
 public:
  struct Options {
    double min_span_s = 3.0;
    double speed_mps = 0.03;
    double z = 3.0;
    double gap_s = 10.0;
  };
  static constexpr int kMinSamples = 6;
  static constexpr double kMinScatterM = 0.05;

  explicit PairRigidity(const Options& options) : options_(options) {}

  // The landmarks observed at one viewpoint at time t_s, each with its return's point (any frame
  // common to them: only distances are used). A landmark listed twice counts once (the first);
  // non-finite points or times are ignored.
  void Observe(const std::vector<std::pair<int, Eigen::Vector2d>>& seen, double t_s);
  // More of landmark k's pairs held than drifted.
  bool Confirmed(int k) const;
  // Pairs with a verdict, per landmark: held and drifted.
  int held(int k) const { return Votes(k).held; }
  int drifted(int k) const { return Votes(k).drifted; }
  std::size_t pair_count() const { return pair_count_; }

 private:
  struct Pair {
    int n = 0;
    double t0 = 0.0, last_t = 0.0;
    // Sums over the episode, time from t0: t, t^2, d, t d, d^2.
    double sum_t = 0.0, sum_tt = 0.0, sum_d = 0.0, sum_td = 0.0, sum_dd = 0.0;
    int verdict = -1;  // -1 none yet, 0 held, 1 drifted
  };
  struct Partner {
    int other = 0;  // the larger landmark of the pair
    Pair pair;
  };
  struct Tally {
    int held = 0, drifted = 0;
  };
  Pair& Find(int a, int b);  // a < b; made on first sight
  void SetVerdict(int a, int b, Pair* pair, int verdict);
  int Judge(const Pair& pair) const;
  Tally Votes(int k) const;

  Options options_;
  std::vector<std::vector<Partner>> partners_;  // by the smaller landmark of each pair
  std::vector<Tally> tallies_;                  // by landmark
  std::size_t pair_count_ = 0;
};

}  // namespace reloc::seif
