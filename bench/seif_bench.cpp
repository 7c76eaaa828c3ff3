// SEIF local mapper: the full update (motion, association, measurements, sparsification,
// amortized recovery) on the default scenario, timed over the 10 viewpoints ending at 50, 100,
// ..., 400 (single viewpoints vary with their number of returns). One iteration = 10 viewpoints.
// Targets: <= 1 ms per viewpoint; the window at 400 <= 1.5 x the window at 50.
#include <benchmark/benchmark.h>

#include "reloc/detector/detector.h"
#include "reloc/seif/local_mapper.h"
#include "reloc/simulator/simulator.h"
#include "reloc/testing/test_support.h"

namespace reloc::seif {
namespace {

struct Recorded {
  std::vector<OdometryStep> odometry;
  std::vector<Features> features;
};

// The whole run through the simulator and the detector, once.
const Recorded& Run() {
  static const Recorded recorded = [] {
    const config::Scenario scenario = testing::PaperScenario();
    sim::Simulator simulator(scenario, 1);
    detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
    Recorded r;
    while (!simulator.done()) {
      const sim::Viewpoint v = simulator.Next();
      const auto detection = detector.Process(v.odometry, v.scan);
      Features f;
      f.stamp = v.scan.stamp;
      f.max_range_m = v.scan.max_range_m;
      for (const auto i : detection.static_indices) f.returns.push_back(v.scan.returns[i]);
      r.odometry.push_back(v.odometry);
      r.features.push_back(f);
    }
    return r;
  }();
  return recorded;
}

// range(0): the window's last viewpoint; range(1): 1 joint compatibility (the default), 0 each
// return on its own (greedy nearest-first), side by side; range(2): 1 with landmarks localizing
// only once confirmed static (localize_confirm_s 3 s, as on MR.CLAM: every pair of landmarks
// observed together is tested), 0 without (the default).
void BM_SeifViewpoint(benchmark::State& state) {
  constexpr std::size_t kWindow = 10;
  const auto last = static_cast<std::size_t>(state.range(0));
  config::Scenario scenario = testing::PaperScenario();
  scenario.mutable_seif()->set_joint_compatibility(state.range(1) != 0);
  scenario.mutable_seif()->set_localize_confirm_s(state.range(2) != 0 ? 3.0 : 0.0);
  const Recorded& r = Run();
  LocalMapper before(scenario.seif(), scenario.laser());
  for (std::size_t k = 0; k + kWindow < last; ++k) before.Process(r.odometry[k], r.features[k]);
  for (auto _ : state) {
    state.PauseTiming();
    LocalMapper mapper = before;  // the state just before the window, every iteration
    state.ResumeTiming();
    for (std::size_t k = last - kWindow; k < last; ++k) {
      LocalMapUpdate update = mapper.Process(r.odometry[k], r.features[k]);
      benchmark::DoNotOptimize(update.features.data());
    }
  }
  state.counters["viewpoints"] = kWindow;
  // Seconds per viewpoint (the iteration time covers the whole window).
  state.counters["per_viewpoint"] = benchmark::Counter(
      kWindow, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["landmarks"] = before.filter().landmark_count();
  state.counters["rigidity_pairs"] = static_cast<double>(before.rigidity().pair_count());
  // Memory: stored information blocks (3x3 doubles each, both triangles) plus the vectors.
  state.counters["omega_blocks"] = static_cast<double>(before.filter().information().block_count());
  state.counters["approx_bytes"] = static_cast<double>(
      before.filter().information().block_count() * (sizeof(InfoMatrix::Block) + 32) +
      before.filter().information().total_dim() * 2 * sizeof(double));
}
BENCHMARK(BM_SeifViewpoint)
    ->ArgNames({"last", "joint", "confirm"})
    ->ArgsProduct({{50, 100, 200, 300, 400}, {1, 0}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace reloc::seif
