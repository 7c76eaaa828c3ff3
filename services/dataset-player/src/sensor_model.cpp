#include "reloc/dataset/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "reloc/common/config_error.h"
#include "reloc/common/se2.h"
#include "reloc/common/types.h"

namespace reloc::dataset {
namespace {

double Median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// 1.4826 x the median absolute deviation from the median: the standard deviation of a normal
// distribution, unmoved by a few gross errors.
double RobustSigma(const std::vector<double>& v, double median) {
  std::vector<double> deviation;
  deviation.reserve(v.size());
  for (const double x : v) deviation.push_back(std::abs(x - median));
  return 1.4826 * Median(std::move(deviation));
}

// The root mean square of the errors within kTrimSigmas robust sigmas of the median: the
// spread a Gaussian model has to cover once the gross errors are left out.
double TrimmedRms(const std::vector<double>& v, double median, double sigma) {
  constexpr double kTrimSigmas = 5.0;
  double sum = 0.0;
  std::size_t n = 0;
  for (const double x : v) {
    if (std::abs(x - median) > kTrimSigmas * sigma) continue;
    sum += (x - median) * (x - median);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// Whether the motion capture covers time t (outside, InterpolatePose holds the end pose).
bool Covered(const MrclamRobotData& data, double t) {
  return !data.truth.empty() && t >= data.truth.front().t && t <= data.truth.back().t;
}

}  // namespace

SensorModelFit FitSensorModel(const std::vector<MrclamRobotData>& robots,
                              double frame_tolerance_s) {
  SensorModelFit fit;
  std::vector<double> range_errors, bearing_errors;
  double widest = 0.0;
  // First pass: the noise, the view's extent.
  for (const auto& data : robots) {
    for (const auto& m : data.measurements) {
      const auto subject = data.subject_of_barcode.find(m.barcode);
      if (subject == data.subject_of_barcode.end() || !Covered(data, m.t)) continue;
      widest = std::max(widest, std::abs(m.bearing_rad));
      fit.max_range_m = std::max(fit.max_range_m, m.range_m);
      const auto landmark = data.landmarks.find(subject->second);
      if (landmark == data.landmarks.end()) {
        ++fit.robot_returns;
        continue;
      }
      const RangeBearing e = PointToReturn(InterpolatePose(data.truth, m.t), landmark->second);
      range_errors.push_back(m.range_m - e.range_m);
      bearing_errors.push_back(NormalizeAngle(m.bearing_rad - e.bearing_rad));
    }
  }
  if (range_errors.empty()) throw ConfigError("sensor model: no landmark return in the data");
  fit.landmark_returns = range_errors.size();
  fit.range_bias_m = Median(range_errors);
  fit.range_sigma_m = RobustSigma(range_errors, fit.range_bias_m);
  fit.bearing_bias_rad = Median(bearing_errors);
  fit.bearing_sigma_rad = RobustSigma(bearing_errors, fit.bearing_bias_rad);
  fit.range_rms_m = TrimmedRms(range_errors, fit.range_bias_m, fit.range_sigma_m);
  fit.bearing_rms_rad = TrimmedRms(bearing_errors, fit.bearing_bias_rad, fit.bearing_sigma_rad);
  fit.field_of_view_deg = 2.0 * widest / kDegToRad;

  // Second pass: which landmarks inside that view each frame detected.
  const auto bins = static_cast<std::size_t>(std::floor(fit.max_range_m)) + 1;
  std::vector<std::uint64_t> in_view(bins, 0), detected(bins, 0);
  for (const auto& data : robots) {
    ForEachFrame(data, frame_tolerance_s, [&](std::size_t begin, std::size_t end) {
      if (!Covered(data, data.measurements[begin].t)) return;
      ++fit.frames;
      std::set<int> seen;
      for (std::size_t i = begin; i < end; ++i) {
        const auto subject = data.subject_of_barcode.find(data.measurements[i].barcode);
        if (subject != data.subject_of_barcode.end()) seen.insert(subject->second);
      }
      const Pose2 robot = InterpolatePose(data.truth, data.measurements[begin].t);
      for (const auto& [subject, position] : data.landmarks) {
        const RangeBearing e = PointToReturn(robot, position);
        if (std::abs(e.bearing_rad) > widest + 1e-9 || e.range_m > fit.max_range_m) continue;
        const auto bin = std::min(bins - 1, static_cast<std::size_t>(e.range_m));
        ++in_view[bin];
        if (seen.count(subject) > 0) ++detected[bin];
      }
    });
  }
  // A bin with too few landmarks in view to measure takes the nearest measured one's value.
  std::vector<std::size_t> measured;
  for (std::size_t b = 0; b < bins; ++b) {
    if (in_view[b] >= SensorModelFit::kMinInView) measured.push_back(b);
  }
  if (measured.empty()) return fit;
  for (std::size_t b = 0; b <= measured.back(); ++b) {
    std::size_t from = measured.front();
    for (const std::size_t m : measured) {
      const auto distance = [b](std::size_t x) { return x > b ? x - b : b - x; };
      if (distance(m) < distance(from)) from = m;
    }
    fit.in_view.push_back(in_view[b]);
    fit.detection_probability.push_back(static_cast<double>(detected[from]) /
                                        static_cast<double>(in_view[from]));
  }
  return fit;
}

void PrintSensorModel(const SensorModelFit& fit, std::ostream& out) {
  std::ostringstream pd, counts;
  for (std::size_t b = 0; b < fit.detection_probability.size(); ++b) {
    pd << (b > 0 ? ", " : "") << std::fixed << std::setprecision(2) << fit.detection_probability[b];
    counts << (b > 0 ? ", " : "") << fit.in_view[b];
  }
  std::ostringstream laser;
  laser << std::setprecision(3) << "laser { max_range_m: " << fit.max_range_m
        << " range_sigma_m: " << fit.range_rms_m
        << " bearing_sigma_deg: " << fit.bearing_rms_rad / kDegToRad
        << " field_of_view_deg: " << fit.field_of_view_deg << " detection_probability: ["
        << pd.str() << "] }";
  out << std::setprecision(6) << "{\"frames\": " << fit.frames
      << ", \"landmark_returns\": " << fit.landmark_returns
      << ", \"robot_returns\": " << fit.robot_returns
      << ", \"range_sigma_m\": " << fit.range_sigma_m << ", \"range_bias_m\": " << fit.range_bias_m
      << ", \"bearing_sigma_rad\": " << fit.bearing_sigma_rad
      << ", \"bearing_bias_rad\": " << fit.bearing_bias_rad
      << ", \"range_rms_m\": " << fit.range_rms_m
      << ", \"bearing_rms_rad\": " << fit.bearing_rms_rad
      << ", \"field_of_view_deg\": " << fit.field_of_view_deg
      << ", \"max_range_m\": " << fit.max_range_m << ", \"detection_probability\": [" << pd.str()
      << "], \"in_view\": [" << counts.str() << "], \"laser\": \"" << laser.str() << "\"}\n";
}

}  // namespace reloc::dataset
