// Sensor-simulator costs on the paper's world (scenarios/paper.textproto).
// Targets: world generation for 20000 landmarks < 50 ms; one viewpoint's scan < 0.2 ms.
#include <benchmark/benchmark.h>

#include "reloc/simulator/simulator.h"
#include "reloc/simulator/world.h"
#include "reloc/testing/test_support.h"

namespace reloc::sim {
namespace {

// Landmarks, change and global map: MakeWorld alone.
void BM_MakeWorld(benchmark::State& state) {
  const config::Scenario scenario = testing::PaperScenario();
  for (auto _ : state) {
    World world = MakeWorld(scenario);
    benchmark::DoNotOptimize(world.landmarks.data());
  }
  state.counters["landmarks"] = scenario.world().landmark_count();
}
BENCHMARK(BM_MakeWorld)->Unit(benchmark::kMillisecond);

// Everything a run needs before its first viewpoint: world, k-d tree, path, moving objects.
void BM_SimulatorSetUp(benchmark::State& state) {
  const config::Scenario scenario = testing::PaperScenario();
  for (auto _ : state) {
    Simulator simulator(scenario, 1);
    benchmark::DoNotOptimize(&simulator);
  }
}
BENCHMARK(BM_SimulatorSetUp)->Unit(benchmark::kMillisecond);

// One viewpoint's scan (landmarks by k-d tree, 1000 moving objects, noise, sort), in the
// mapped area.
void BM_Scan(benchmark::State& state) {
  Simulator simulator(testing::PaperScenario(), 1);
  const Pose2 robot(0.0, 0.0, M_PI / 2);
  Scan scan;
  GroundTruth truth;
  for (auto _ : state) {
    simulator.SenseAt(robot, &scan, &truth);
    benchmark::DoNotOptimize(scan.returns.data());
  }
  state.counters["returns"] = static_cast<double>(scan.returns.size());
}
BENCHMARK(BM_Scan)->Unit(benchmark::kMicrosecond);

// A whole viewpoint: moving the objects, odometry and scan.
void BM_Viewpoint(benchmark::State& state) {
  const config::Scenario scenario = testing::PaperScenario();
  auto simulator = std::make_unique<Simulator>(scenario, 1);
  for (auto _ : state) {
    if (simulator->done()) {
      state.PauseTiming();
      simulator = std::make_unique<Simulator>(scenario, 1);
      state.ResumeTiming();
    }
    Viewpoint v = simulator->Next();
    benchmark::DoNotOptimize(v.scan.returns.data());
  }
}
BENCHMARK(BM_Viewpoint)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace reloc::sim
