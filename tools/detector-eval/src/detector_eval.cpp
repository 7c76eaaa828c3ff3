#include "detector_eval.h"

#include <algorithm>
#include <chrono>

#include "reloc/detector/detector.h"
#include "reloc/pipeline/pipeline.h"

namespace reloc::eval {

DetectorRun RunDetector(const config::Scenario& scenario) {
  const auto source = pipeline::MakeSensorSource(scenario, 1);
  detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
  DetectorRun run;
  run.cost_us.reserve(source->viewpoint_count());
  while (!source->done()) {
    const SensorViewpoint v = source->Next();
    const auto start = std::chrono::steady_clock::now();
    const detector::Detection detection = detector.Process(v.odometry, v.scan);
    run.cost_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
    if (v.scan.stamp.seq > 1) run.quality.Add(v.truth, detection.static_indices);
  }
  return run;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace reloc::eval
