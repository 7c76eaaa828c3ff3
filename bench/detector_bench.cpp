// Landmark-detector cost per viewpoint on the default scenario (scenarios/paper.textproto):
// about 45 returns and 50 live tracks a viewpoint. Target: median < 0.1 ms.
#include <benchmark/benchmark.h>

#include "reloc/detector/detector.h"
#include "reloc/simulator/simulator.h"
#include "reloc/testing/test_support.h"

namespace reloc::detector {
namespace {

// The whole run's viewpoints are simulated once; each iteration processes the next one, and the
// detector restarts with the run (its set-up is outside the timing).
void BM_DetectorViewpoint(benchmark::State& state) {
  const config::Scenario scenario = testing::PaperScenario();
  std::vector<sim::Viewpoint> viewpoints;
  sim::Simulator simulator(scenario, 1);
  while (!simulator.done()) viewpoints.push_back(simulator.Next());
  auto detector = std::make_unique<LandmarkDetector>(scenario.detector(), scenario.laser());
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == viewpoints.size()) {
      state.PauseTiming();
      detector = std::make_unique<LandmarkDetector>(scenario.detector(), scenario.laser());
      k = 0;
      state.ResumeTiming();
    }
    Detection d = detector->Process(viewpoints[k].odometry, viewpoints[k].scan);
    benchmark::DoNotOptimize(d.static_indices.data());
    ++k;
  }
}
BENCHMARK(BM_DetectorViewpoint)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace reloc::detector
