#pragma once
// One in-process run of simulator + detector over a scenario, measured against ground truth.

#include <vector>

#include "reloc/eval/detection_quality.h"
#include "scenario.pb.h"

namespace reloc::eval {

struct DetectorRun {
  DetectionQuality quality;     // over viewpoints 2..n (the first has no speeds yet)
  std::vector<double> cost_us;  // detector time per viewpoint
};

DetectorRun RunDetector(const config::Scenario& scenario);

double Median(std::vector<double> values);

}  // namespace reloc::eval
