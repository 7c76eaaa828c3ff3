#include "reloc/dataset/odometry_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "reloc/common/config_error.h"
#include "reloc/common/se2.h"

namespace reloc::dataset {
namespace {

constexpr double kTrimSigmas = 5.0;
constexpr std::size_t kMinWindows = 10;

struct Window {
  int robot = 0;
  double heading_error = 0.0;  // true - odometry (rad)
  double forward_error = 0.0;  // along the odometry's direction of travel (m)
  double rotation_sq = 0.0;    // sum of the steps' rotation^2 (rad^2)
  double length = 0.0;         // sum of the steps' lengths (m)
  double length_sq = 0.0;      // sum of the steps' length^2 (m^2)
  double odometry_turn = 0.0;  // the window's rotation by odometry, and by the truth
  double true_turn = 0.0;
  double odometry_distance = 0.0;
  double true_distance = 0.0;
};

// The windows of one robot: the player's steps (frame to frame) grouped until window_s passed.
void CollectWindows(const MrclamRobotData& data,
                    double frame_tolerance_s,
                    double window_s,
                    std::vector<Window>* windows,
                    std::uint64_t* steps) {
  if (data.odometry.empty() || data.truth.empty()) return;
  const double lo = std::max(data.odometry.front().t, data.truth.front().t);
  const double hi = std::min(data.odometry.back().t, data.truth.back().t);
  std::vector<double> times;
  ForEachFrame(data, frame_tolerance_s, [&](std::size_t begin, std::size_t) {
    const double t = data.measurements[begin].t;
    if (t >= lo && t <= hi) times.push_back(t);
  });
  Window w;
  Pose2 odometry;  // the window's steps composed
  std::size_t begin = 0;
  for (std::size_t k = 1; k < times.size(); ++k) {
    const Pose2 step = IntegrateOdometry(data.odometry, times[k - 1], times[k]);
    ++*steps;
    odometry = odometry * step;
    w.rotation_sq += step.theta() * step.theta();
    const double d = step.translation().norm();
    w.length += d;
    w.length_sq += d * d;
    if (times[k] - times[begin] < window_s) continue;
    const Pose2 truth =
        InterpolatePose(data.truth, times[begin]).Inverse() * InterpolatePose(data.truth, times[k]);
    w.robot = data.robot;
    w.heading_error = NormalizeAngle(truth.theta() - odometry.theta());
    const double travelled = odometry.translation().norm();
    if (travelled > 1e-6) {
      w.forward_error =
          (truth.translation() - odometry.translation()).dot(odometry.translation()) / travelled;
    }
    w.odometry_turn = odometry.theta();
    w.true_turn = truth.theta();
    w.odometry_distance = travelled;
    w.true_distance = truth.translation().norm();
    windows->push_back(w);
    w = Window{};
    odometry = Pose2();
    begin = k;
  }
}

// Weighted least squares of e^2 on (rotation_sq, length) with non-negative coefficients,
// weights 1 / predicted^2, iterated from the unweighted fit; `use` selects the windows.
Eigen::Vector2d FitHeading(const std::vector<Window>& windows, const std::vector<bool>& use) {
  Eigen::Vector2d c(-1.0, -1.0);  // unknown: the first pass is unweighted
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (!use[i]) continue;
      const Eigen::Vector2d x(windows[i].rotation_sq, windows[i].length);
      const double predicted = c.x() < 0.0 ? 1.0 : std::max(c.dot(x), 1e-12);
      const double weight = 1.0 / (predicted * predicted);
      const double e2 = windows[i].heading_error * windows[i].heading_error;
      normal += weight * x * x.transpose();
      rhs += weight * x * e2;
    }
    Eigen::Vector2d next = normal.ldlt().solve(rhs);
    if (!next.allFinite() || next.x() < 0.0 || next.y() < 0.0) {
      // One coefficient alone (the other zero): the better of the two one-term fits.
      const double a = normal(0, 0) > 0.0 ? std::max(0.0, rhs.x() / normal(0, 0)) : 0.0;
      const double b = normal(1, 1) > 0.0 ? std::max(0.0, rhs.y() / normal(1, 1)) : 0.0;
      const auto cost = [&](const Eigen::Vector2d& v) {
        double sum = 0.0;
        for (std::size_t i = 0; i < windows.size(); ++i) {
          if (!use[i]) continue;
          const double r = windows[i].heading_error * windows[i].heading_error -
                           v.dot(Eigen::Vector2d(windows[i].rotation_sq, windows[i].length));
          sum += r * r;
        }
        return sum;
      };
      next = cost(Eigen::Vector2d(a, 0.0)) <= cost(Eigen::Vector2d(0.0, b))
                 ? Eigen::Vector2d(a, 0.0)
                 : Eigen::Vector2d(0.0, b);
    }
    c = next;
  }
  return c;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

// Least squares of y on x through the origin over the windows turning less than pi/2.
double Scale(const std::vector<Window>& windows, int robot, bool turn) {
  double xy = 0.0, xx = 0.0;
  for (const auto& w : windows) {
    if (robot != 0 && w.robot != robot) continue;
    if (std::abs(w.odometry_turn) >= M_PI / 2 || std::abs(w.true_turn) >= M_PI / 2) continue;
    const double x = turn ? w.odometry_turn : w.odometry_distance;
    const double y = turn ? w.true_turn : w.true_distance;
    xy += x * y;
    xx += x * x;
  }
  return xx > 0.0 ? xy / xx : 1.0;
}

}  // namespace

OdometryModelFit FitOdometryModel(const std::vector<MrclamRobotData>& robots,
                                  double frame_tolerance_s,
                                  double window_s) {
  if (!(window_s > 0.0) || !std::isfinite(window_s)) {
    throw ConfigError("odometry model: the window must be a positive number of seconds");
  }
  OdometryModelFit fit;
  fit.window_s = window_s;
  std::vector<Window> windows;
  for (const auto& data : robots) {
    CollectWindows(data, frame_tolerance_s, window_s, &windows, &fit.steps);
    fit.robots.push_back(data.robot);
  }
  if (windows.size() < kMinWindows) {
    throw ConfigError("odometry model: " + std::to_string(windows.size()) + " windows of " +
                      std::to_string(window_s) + " s in the data (at least " +
                      std::to_string(kMinWindows) + " are needed)");
  }
  fit.windows = windows.size();

  // Heading: fitted on every window, then again without those beyond kTrimSigmas.
  std::vector<bool> use(windows.size(), true);
  Eigen::Vector2d c = FitHeading(windows, use);
  const auto heading_var = [&](const Window& w) {
    return std::max(c.dot(Eigen::Vector2d(w.rotation_sq, w.length)), 1e-12);
  };
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const double e2 = windows[i].heading_error * windows[i].heading_error;
    use[i] = e2 <= kTrimSigmas * kTrimSigmas * heading_var(windows[i]);
  }
  c = FitHeading(windows, use);
  fit.rotation_sigma_ratio = std::sqrt(c.x());
  fit.heading_sigma_rad_per_sqrt_m = std::sqrt(c.y());

  // Forward: the maximum likelihood of a scaled chi-square, trimmed alike.
  const auto forward_ratio_sq = [&](const std::vector<bool>* keep) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (windows[i].length_sq <= 0.0 || (keep != nullptr && !(*keep)[i])) continue;
      sum += windows[i].forward_error * windows[i].forward_error / windows[i].length_sq;
      ++n;
    }
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  };
  const double g2_all = forward_ratio_sq(nullptr);
  std::vector<bool> keep(windows.size(), true);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const double e2 = windows[i].forward_error * windows[i].forward_error;
    keep[i] = e2 <= kTrimSigmas * kTrimSigmas * g2_all * windows[i].length_sq;
    if (!use[i] || !keep[i]) ++fit.trimmed_windows;
  }
  fit.translation_sigma_ratio = std::sqrt(forward_ratio_sq(&keep));

  std::vector<double> magnitude;
  std::size_t within = 0;
  double length = 0.0, rotation = 0.0;
  for (const auto& w : windows) {
    magnitude.push_back(std::abs(w.heading_error));
    within += w.heading_error * w.heading_error <= 4.0 * heading_var(w) ? 1 : 0;
    length += w.length;
    rotation += std::abs(w.odometry_turn);
  }
  const auto n = static_cast<double>(windows.size());
  fit.heading_within_2_sigma = static_cast<double>(within) / n;
  fit.heading_error_p50_rad = Quantile(magnitude, 0.5);
  fit.heading_error_p90_rad = Quantile(magnitude, 0.9);
  fit.mean_window_length_m = length / n;
  fit.mean_window_rotation_rad = rotation / n;
  fit.turn_rate_scale = Scale(windows, 0, true);
  fit.forward_scale = Scale(windows, 0, false);
  for (const int robot : fit.robots) {
    fit.turn_rate_scale_per_robot.push_back(Scale(windows, robot, true));
  }
  return fit;
}

void PrintOdometryModel(const OdometryModelFit& fit, std::ostream& out) {
  std::ostringstream robots, scales, section;
  for (std::size_t i = 0; i < fit.robots.size(); ++i) {
    robots << (i > 0 ? ", " : "") << fit.robots[i];
    scales << (i > 0 ? ", " : "") << std::fixed << std::setprecision(3)
           << fit.turn_rate_scale_per_robot[i];
  }
  section << std::setprecision(3)
          << "odometry { translation_sigma_ratio: " << fit.translation_sigma_ratio
          << " rotation_sigma_ratio: " << fit.rotation_sigma_ratio
          << " heading_sigma_rad_per_sqrt_m: " << fit.heading_sigma_rad_per_sqrt_m << " }";
  out << std::setprecision(6) << "{\"robots\": [" << robots.str()
      << "], \"window_s\": " << fit.window_s << ", \"steps\": " << fit.steps
      << ", \"windows\": " << fit.windows << ", \"trimmed_windows\": " << fit.trimmed_windows
      << ", \"mean_window_length_m\": " << fit.mean_window_length_m
      << ", \"mean_window_rotation_rad\": " << fit.mean_window_rotation_rad
      << ", \"translation_sigma_ratio\": " << fit.translation_sigma_ratio
      << ", \"rotation_sigma_ratio\": " << fit.rotation_sigma_ratio
      << ", \"heading_sigma_rad_per_sqrt_m\": " << fit.heading_sigma_rad_per_sqrt_m
      << ", \"heading_within_2_sigma\": " << fit.heading_within_2_sigma
      << ", \"heading_error_p50_rad\": " << fit.heading_error_p50_rad
      << ", \"heading_error_p90_rad\": " << fit.heading_error_p90_rad
      << ", \"turn_rate_scale\": " << fit.turn_rate_scale
      << ", \"forward_scale\": " << fit.forward_scale << ", \"turn_rate_scale_per_robot\": ["
      << scales.str() << "], \"odometry\": \"" << section.str() << "\"}\n";
}

}  // namespace reloc::dataset
