// Incremental RANSAC (services/ransac-relocator). The inlier test as scored for one pair (a
// feature mapped by a hypothesis, then "is a landmark within r?") over the paper's global map, on
// the landmark grid and on the k-d tree it replaced; and one viewpoint's total
// (IncrementalRansac::Process: new features, generation, N_p = 1000 scorings, refinement) on the
// default scenario, timed over the 10 viewpoints ending at 150, 200, 250, 300, 400 (the robot
// sees the mapped area from about viewpoint 140 to 260), with each index of generation (pair
// bands, triangle hash). One iteration = all pairs of the set, or 10 viewpoints.
// Targets: >= 10 M pairs/s on one core for the grid's inlier test.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <type_traits>
#include <vector>

#include "reloc/common/point_index.h"
#include "reloc/pipeline/pipeline.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/landmark_grid.h"
#include "reloc/simulator/simulator.h"
#include "reloc/testing/test_support.h"

namespace reloc::relocator {
namespace {

const GlobalMap& PaperMap() {
  static const GlobalMap map = sim::Simulator(testing::PaperScenario(), 1).global_map();
  return map;
}

// Pairs for the inlier test, made outside the timed loop, as structures of arrays: hypotheses
// (global = R(theta) local + t, with cos and sin precomputed as the relocator keeps them) and one
// feature per pair in its local frame, read in order; the hypothesis of each pair is random.
// A quarter of the pairs are inliers by construction (a landmark seen through the pair's
// hypothesis, plus 2 cm of noise); the others land at uniform points of the mapped area, where a
// landmark lies within r by chance (3.5 % at the paper's density).
struct PairSet {
  std::vector<double> hx, hy, hc, hs;  // per hypothesis
  std::vector<double> fx, fy;          // per pair: the feature, local frame
  std::vector<std::uint32_t> hyp;      // per pair: its hypothesis
  std::size_t size() const { return hyp.size(); }
};

const PairSet& Pairs() {
  static const PairSet set = [] {
    constexpr std::size_t kHypotheses = 4096;
    constexpr std::size_t kPairs = std::size_t{1} << 18;
    const GlobalMap& map = PaperMap();
    const Box2& area = map.mapped_area;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ux(area.min_x_m, area.max_x_m);
    std::uniform_real_distribution<double> uy(area.min_y_m, area.max_y_m);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<std::uint32_t> pick_h(0, kHypotheses - 1);
    std::uniform_int_distribution<std::size_t> pick_l(0, map.landmarks.size() - 1);
    std::normal_distribution<double> noise(0.0, 0.02);
    PairSet s;
    for (std::size_t h = 0; h < kHypotheses; ++h) {
      const double theta = angle(rng);
      s.hx.push_back(ux(rng));
      s.hy.push_back(uy(rng));
      s.hc.push_back(std::cos(theta));
      s.hs.push_back(std::sin(theta));
    }
    for (std::size_t k = 0; k < kPairs; ++k) {
      const std::uint32_t h = pick_h(rng);
      Eigen::Vector2d g(ux(rng), uy(rng));
      if (unit(rng) < 0.25) {
        g = map.landmarks[pick_l(rng)] + Eigen::Vector2d(noise(rng), noise(rng));
      }
      // local = R^T (g - t)
      const double dx = g.x() - s.hx[h], dy = g.y() - s.hy[h];
      s.hyp.push_back(h);
      s.fx.push_back(s.hc[h] * dx + s.hs[h] * dy);
      s.fy.push_back(-s.hs[h] * dx + s.hc[h] * dy);
    }
    return s;
  }();
  return set;
}

// The per-pair work of IncrementalRansac::TryPair: transform, then the inlier query.
template <typename Inlier>
std::uint64_t ScoreAll(const PairSet& s, Inlier&& inlier) {
  std::uint64_t inliers = 0;
  const std::size_t n = s.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t h = s.hyp[k];
    const double x = s.fx[k], y = s.fy[k];
    const double gx = s.hc[h] * x - s.hs[h] * y + s.hx[h];
    const double gy = s.hs[h] * x + s.hc[h] * y + s.hy[h];
    inliers += inlier(gx, gy) ? 1 : 0;
  }
  return inliers;
}

void BM_PairScoringGrid(benchmark::State& state) {
  const GlobalMap& map = PaperMap();
  const config::Relocator options = testing::PaperScenario().relocator();
  const LandmarkGrid grid(map.landmarks, map.mapped_area, options.inlier_radius_m());
  const PairSet& s = Pairs();
  std::uint64_t inliers = 0;
  for (auto _ : state) {
    inliers = ScoreAll(s, [&](double x, double y) { return grid.AnyWithin(x, y); });
    benchmark::DoNotOptimize(inliers);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
  state.counters["inlier_share"] = static_cast<double>(inliers) / s.size();
  state.counters["landmarks"] = static_cast<double>(grid.size());
  state.counters["grid_bytes"] = static_cast<double>(grid.memory_bytes());
}
BENCHMARK(BM_PairScoringGrid)->Unit(benchmark::kMillisecond);

// The same inlier test on nanoflann's k-d tree (reloc::PointIndex2d): the nearest landmark within
// r (0), or a radius query (1).
void BM_PairScoringKdTree(benchmark::State& state) {
  const GlobalMap& map = PaperMap();
  const config::Relocator options = testing::PaperScenario().relocator();
  const double r = options.inlier_radius_m();
  std::vector<Eigen::Vector2d> inside;
  for (const auto& p : map.landmarks) {
    if (map.mapped_area.Contains(p)) inside.push_back(p);
  }
  const PointIndex2d tree(inside);
  const PairSet& s = Pairs();
  const bool radius_query = state.range(0) == 1;
  std::vector<std::size_t> found;
  std::uint64_t inliers = 0;
  for (auto _ : state) {
    if (radius_query) {
      inliers = ScoreAll(s, [&](double x, double y) {
        tree.RadiusSearch(Eigen::Vector2d(x, y), r, &found);
        return !found.empty();
      });
    } else {
      inliers = ScoreAll(s, [&](double x, double y) {
        std::size_t index;
        double d2;
        return tree.Nearest(Eigen::Vector2d(x, y), &index, &d2) && d2 <= r * r;
      });
    }
    benchmark::DoNotOptimize(inliers);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
  state.counters["inlier_share"] = static_cast<double>(inliers) / s.size();
  state.SetLabel(radius_query ? "radius" : "nearest");
}
BENCHMARK(BM_PairScoringKdTree)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Building the global map's index (GlobalMapIndex: the grid, then the pair bands or the triangle
// hash) for the paper's map; the index's size as counters.
void BM_IndexBuild(benchmark::State& state) {
  config::Relocator options = testing::PaperScenario().relocator();
  options.set_index(static_cast<config::Relocator::Index>(state.range(0)));
  std::size_t entries = 0;
  for (auto _ : state) {
    const GlobalMapIndex index(PaperMap(), options);
    entries = index.index_entries();
    state.counters["MB"] = static_cast<double>(index.index_bytes()) / (1 << 20);
  }
  state.counters["entries"] = static_cast<double>(entries);
}
BENCHMARK(BM_IndexBuild)
    ->Arg(config::Relocator::PAIR_BANDS)
    ->Arg(config::Relocator::TRIANGLE_HASH)
    ->Unit(benchmark::kMillisecond);

// The index's build for a map `scale` times the paper's at its density (uniform landmarks in a
// mapped band scale x 800 m long, 40 m wide): 100 is the 100x scenario's, 500 the city-scale
// one's (2 000 000 landmarks; target: index build <= 30 s). Second argument: the index (0 pair
// bands, 1 triangle hash; the hash at 100x holds 1.4 GB). One iteration each.
void BM_IndexBuildScaled(benchmark::State& state) {
  const double length = 800.0 * static_cast<double>(state.range(0));
  GlobalMap map;
  map.mapped_area = Box2{-length / 2, -20.0, length / 2, 20.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-length / 2, length / 2), y(-20.0, 20.0);
  const auto count = static_cast<std::size_t>(0.126 * length * 40.0);
  for (std::size_t i = 0; i < count; ++i) map.landmarks.emplace_back(x(rng), y(rng));
  config::Relocator options = testing::PaperScenario().relocator();
  options.set_index(static_cast<config::Relocator::Index>(state.range(1)));
  for (auto _ : state) {
    const GlobalMapIndex index(map, options);
    state.counters["entries"] = static_cast<double>(index.index_entries());
  }
  state.counters["landmarks"] = static_cast<double>(count);
}
BENCHMARK(BM_IndexBuildScaled)
    ->Args({10, config::Relocator::PAIR_BANDS})
    ->Args({100, config::Relocator::PAIR_BANDS})
    ->Args({500, config::Relocator::PAIR_BANDS})
    ->Args({10, config::Relocator::TRIANGLE_HASH})
    ->Args({100, config::Relocator::TRIANGLE_HASH})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// The whole run's local maps (simulator, detector, SEIF; no relocator), once.
struct Recorded {
  config::Scenario scenario;
  GlobalMap map;
  std::vector<LocalMap> local_maps;
};

const Recorded& Run() {
  static const Recorded recorded = [] {
    Recorded r;
    r.scenario = testing::PaperScenario();
    pipeline::InProcessPipeline pipeline(r.scenario, {});
    r.map = pipeline.global_map();
    while (!pipeline.done()) r.local_maps.push_back(pipeline.Next().local_map);
    return r;
  }();
  return recorded;
}

// The relocator after the local maps [0, count).
IncrementalRansac Replay(const config::Relocator& options, std::size_t count) {
  const Recorded& r = Run();
  IncrementalRansac relocator(options, r.scenario.seed());
  std::string why;
  relocator.SetGlobalMap(r.map, &why);
  for (std::size_t k = 0; k < count; ++k) relocator.Process(r.local_maps[k]);
  return relocator;
}

// The state before the window, fresh for every iteration: a copy of `before` when the relocator
// can be copied (like seif_bench copies the LocalMapper), else the run replayed up to the window
// (IncrementalRansac holds a std::unique_ptr, so it is move-only at present).
template <typename Relocator>
Relocator StateBefore(const Relocator& before,
                      const config::Relocator& options,
                      std::size_t count) {
  if constexpr (std::is_copy_constructible_v<Relocator>) {
    (void)options;
    (void)count;
    return before;
  } else {
    (void)before;
    return Replay(options, count);
  }
}

void BM_RelocatorViewpoint(benchmark::State& state) {
  constexpr std::size_t kWindow = 10;
  const auto last = static_cast<std::size_t>(state.range(0));
  const Recorded& r = Run();
  config::Relocator options = pipeline::SchemeOptions(r.scenario, config::Relocator::HYBRID);
  options.set_index(static_cast<config::Relocator::Index>(state.range(1)));
  const IncrementalRansac before = Replay(options, last - kWindow);
  double generation_ms = 0.0, scoring_ms = 0.0;
  std::uint64_t hypotheses = 0, features = 0, pairs = 0, new_features = 0, new_hypotheses = 0;
  for (auto _ : state) {
    state.PauseTiming();
    IncrementalRansac relocator = StateBefore(before, options, last - kWindow);
    state.ResumeTiming();
    for (std::size_t k = last - kWindow; k < last; ++k) {
      const std::optional<Estimate> e = relocator.Process(r.local_maps[k]);
      benchmark::DoNotOptimize(e);
      generation_ms += e->generation_ms;
      scoring_ms += e->scoring_ms;
      pairs += e->pairs_scored;
      new_features += e->new_features;
      new_hypotheses += e->new_hypotheses;
      hypotheses = e->hypotheses;
      features = e->features;
    }
  }
  const double viewpoints = static_cast<double>(kWindow * state.iterations());
  state.counters["viewpoints"] = kWindow;
  // Seconds per viewpoint (the iteration time covers the whole window).
  state.counters["per_viewpoint"] = benchmark::Counter(
      kWindow, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["generation_ms"] = generation_ms / viewpoints;  // per viewpoint
  state.counters["scoring_ms"] = scoring_ms / viewpoints;
  state.counters["pairs"] = static_cast<double>(pairs) / viewpoints;
  state.counters["new_features"] = static_cast<double>(new_features) / viewpoints;
  state.counters["new_hypotheses"] = static_cast<double>(new_hypotheses) / viewpoints;
  state.counters["hypotheses"] = static_cast<double>(hypotheses);  // at the window's end
  state.counters["features"] = static_cast<double>(features);
}
void Windows(benchmark::internal::Benchmark* b) {
  // Second argument: the index (0 pair bands, the default; 1 triangle hash), side by side.
  for (const int last : {150, 200, 250, 300, 400}) {
    for (const int index : {config::Relocator::PAIR_BANDS, config::Relocator::TRIANGLE_HASH}) {
      b->Args({last, index});
    }
  }
  b->Unit(benchmark::kMillisecond);
  // A replay per iteration is untimed but costs up to 0.3 s: a fixed count instead of ~100.
  if (!std::is_copy_constructible_v<IncrementalRansac>) b->Iterations(20);
}
BENCHMARK(BM_RelocatorViewpoint)->Apply(Windows);

}  // namespace
}  // namespace reloc::relocator
