#include "reloc/dataset/mrclam.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "reloc/common/config_error.h"

namespace reloc::dataset {
namespace {

// Calls `row` with the numbers of every data line of `path`; checks the column count, that every
// number parses and is finite, and (when `time_column` >= 0) that time never decreases.
void ReadTable(
    const std::string& path,
    std::size_t columns,
    int time_column,
    const std::function<void(const std::vector<double>&, const std::string& where)>& row) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open");
  std::string line;
  std::size_t number = 0;
  double last_time = -INFINITY;
  std::vector<double> values;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    values.clear();
    std::string field;
    while (fields >> field) {
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0') {
        throw ConfigError(where + ": '" + field + "' is not a number");
      }
      if (!std::isfinite(v)) throw ConfigError(where + ": '" + field + "' is not finite");
      values.push_back(v);
    }
    if (values.size() != columns) {
      throw ConfigError(where + ": " + std::to_string(values.size()) + " columns, expected " +
                        std::to_string(columns));
    }
    if (time_column >= 0) {
      const double t = values[static_cast<std::size_t>(time_column)];
      if (t < last_time) {
        std::ostringstream m;
        m.precision(15);
        m << where << ": time " << t << " is before the previous line's " << last_time;
        throw ConfigError(m.str());
      }
      last_time = t;
    }
    row(values, where);
  }
  if (in.bad()) throw ConfigError(path + ": read error");
}

int AsInteger(double v, const std::string& where, const std::string& what) {
  if (v != std::floor(v) || std::abs(v) > 1e6) {
    throw ConfigError(where + ": " + what + " must be an integer");
  }
  return static_cast<int>(v);
}

}  // namespace

MrclamRobotData ReadMrclam(const std::string& directory, int robot) {
  if (robot < 1 || robot > kMrclamRobots) {
    throw ConfigError("MR.CLAM robot " + std::to_string(robot) + ": there are robots 1 to 5");
  }
  MrclamRobotData data;
  data.robot = robot;
  const std::string dir = directory + "/";
  std::set<int> barcodes;
  ReadTable(dir + "Barcodes.dat", 2, -1, [&](const std::vector<double>& v, const std::string& w) {
    const int subject = AsInteger(v[0], w, "the subject");
    const int barcode = AsInteger(v[1], w, "the barcode");
    if (subject < 1 || subject > 20) throw ConfigError(w + ": subject must be 1 to 20");
    if (!barcodes.insert(barcode).second) throw ConfigError(w + ": barcode repeated");
    if (!data.subject_of_barcode.emplace(barcode, subject).second ||
        std::count_if(data.subject_of_barcode.begin(),
                      data.subject_of_barcode.end(),
                      [&](const auto& e) { return e.second == subject; }) > 1) {
      throw ConfigError(w + ": subject repeated");
    }
  });
  ReadTable(dir + "Landmark_Groundtruth.dat",
            5,
            -1,
            [&](const std::vector<double>& v, const std::string& w) {
              const int subject = AsInteger(v[0], w, "the subject");
              if (subject <= kMrclamRobots || subject > 20) {
                throw ConfigError(w + ": a landmark's subject must be 6 to 20");
              }
              if (!data.landmarks.emplace(subject, Eigen::Vector2d(v[1], v[2])).second) {
                throw ConfigError(w + ": subject repeated");
              }
            });
  if (data.landmarks.empty()) throw ConfigError(dir + "Landmark_Groundtruth.dat: no landmark");
  const std::string prefix = dir + "Robot" + std::to_string(robot) + "_";
  ReadTable(prefix + "Odometry.dat", 3, 0, [&](const std::vector<double>& v, const std::string&) {
    data.odometry.push_back({v[0], v[1], v[2]});
  });
  ReadTable(
      prefix + "Measurement.dat", 4, 0, [&](const std::vector<double>& v, const std::string& w) {
        const int barcode = AsInteger(v[1], w, "the barcode");
        if (v[2] < 0.0) throw ConfigError(w + ": negative range");
        data.measurements.push_back({v[0], barcode, v[2], v[3]});
      });
  ReadTable(
      prefix + "Groundtruth.dat", 4, 0, [&](const std::vector<double>& v, const std::string&) {
        data.truth.push_back({v[0], Pose2(v[1], v[2], v[3])});
      });
  for (const auto& [file, empty] :
       {std::pair<std::string, bool>{"Odometry.dat", data.odometry.empty()},
        {"Measurement.dat", data.measurements.empty()},
        {"Groundtruth.dat", data.truth.empty()}}) {
    if (empty) throw ConfigError(prefix + file + ": no data line");
  }
  return data;
}

Pose2 InterpolatePose(const std::vector<MrclamPose>& truth, double t) {
  if (t <= truth.front().t) return truth.front().pose;
  if (t >= truth.back().t) return truth.back().pose;
  const auto next = std::upper_bound(
      truth.begin(), truth.end(), t, [](double value, const MrclamPose& p) { return value < p.t; });
  const auto& b = *next;
  const auto& a = *(next - 1);
  const double span = b.t - a.t;
  const double u = span > 0.0 ? (t - a.t) / span : 0.0;
  const Eigen::Vector2d xy =
      a.pose.translation() + u * (b.pose.translation() - a.pose.translation());
  const double theta = a.pose.theta() + u * NormalizeAngle(b.pose.theta() - a.pose.theta());
  return Pose2(xy.x(), xy.y(), NormalizeAngle(theta));
}

std::size_t FrameEnd(const std::vector<MrclamMeasurement>& measurements,
                     std::size_t begin,
                     double tolerance_s) {
  std::size_t end = begin + 1;
  while (end < measurements.size() && measurements[end].t - measurements[begin].t <= tolerance_s) {
    ++end;
  }
  return end;
}

Pose2 IntegrateOdometry(const std::vector<MrclamOdometry>& odometry, double t0, double t1) {
  Pose2 motion;  // identity
  // The command in force at t0: the last one at or before it.
  auto it = std::upper_bound(
      odometry.begin(), odometry.end(), t0, [](double value, const MrclamOdometry& o) {
        return value < o.t;
      });
  double t = t0;
  double v = 0.0, w = 0.0;
  if (it != odometry.begin()) {
    v = (it - 1)->forward_mps;
    w = (it - 1)->angular_radps;
  }
  while (t < t1) {
    const double until = it == odometry.end() ? t1 : std::min(t1, it->t);
    const double dt = until - t;
    if (dt > 0.0) {
      // An arc of constant (v, w) for dt, in the frame at its start.
      const double dtheta = w * dt;
      double dx, dy;
      if (std::abs(dtheta) < 1e-9) {
        dx = v * dt;
        dy = 0.5 * v * dt * dtheta;
      } else {
        const double r = v / w;
        dx = r * std::sin(dtheta);
        dy = r * (1.0 - std::cos(dtheta));
      }
      motion = motion * Pose2(dx, dy, dtheta);
    }
    t = until;
    if (it != odometry.end() && it->t <= t) {
      v = it->forward_mps;
      w = it->angular_radps;
      ++it;
    }
  }
  return motion;
}

}  // namespace reloc::dataset
