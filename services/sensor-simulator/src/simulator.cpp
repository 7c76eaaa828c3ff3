#include "reloc/simulator/simulator.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reloc/common/scenario.h"
#include "reloc/common/sensor_model.h"
#include "reloc/simulator/trajectory.h"

namespace reloc::sim {
namespace {

std::vector<Eigen::Vector2d> Positions(const std::vector<WorldLandmark>& landmarks) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(landmarks.size());
  for (const auto& l : landmarks) out.push_back(l.position_m);
  return out;
}

// Reflects a coordinate into [lo, hi] in constant time, however many bounces: the reflected
// position is a triangle wave of period 2 (hi - lo); in its second half the motion along this
// axis is reversed (an odd number of bounces), which *reversed tells.
double Reflect(double value, double lo, double hi, bool* reversed) {
  *reversed = false;
  if (!(hi > lo) || !std::isfinite(value)) return lo;
  const double width = hi - lo;
  double folded = std::fmod(value - lo, 2.0 * width);
  if (folded < 0.0) folded += 2.0 * width;
  if (folded <= width) return lo + folded;
  *reversed = true;
  return hi - (folded - width);
}

// A robot's own noise: robot 1's streams keep the names of a run of one robot, so that a fleet's
// first robot draws what it would alone.
std::string RobotStream(std::uint32_t robot, const char* what) {
  return robot <= 1 ? std::string("sensor-simulator/") + what
                    : "sensor-simulator/robot" + std::to_string(robot) + "/" + what;
}

}  // namespace

Simulator::Simulator(const config::Scenario& scenario, std::uint64_t run_id, std::uint32_t robot)
    : scenario_(scenario),
      run_id_(run_id),
      robot_(robot == 0 ? scenario.fleet().robot() : robot),
      world_(MakeWorld(scenario)),
      landmark_index_(std::make_unique<PointIndex2d>(Positions(world_.landmarks))),
      poses_(TruePoses(RobotPath(scenario, robot_))),
      odometry_rng_(MakeRandomStream(scenario.seed(), RobotStream(robot_, "odometry"))),
      laser_rng_(MakeRandomStream(scenario.seed(), RobotStream(robot_, "laser"))),
      object_rng_(MakeRandomStream(scenario.seed(), "sensor-simulator/objects")),
      dt_s_(scenario.path().step_m() / scenario.path().speed_mps()) {
  for (std::uint32_t r = 1; r <= scenario.fleet().robots(); ++r) {
    others_.push_back(r == robot_ ? std::vector<Pose2>() : TruePoses(RobotPath(scenario, r)));
  }
  const auto& config = scenario.moving_objects();
  std::uniform_real_distribution<double> ux(world_.bounds.min_x_m, world_.bounds.max_x_m);
  std::uniform_real_distribution<double> uy(world_.bounds.min_y_m, world_.bounds.max_y_m);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  std::uniform_real_distribution<double> speed(config.min_speed_mps(), config.max_speed_mps());
  objects_.resize(config.count());
  for (auto& object : objects_) {
    object.position_m.x() = ux(object_rng_);
    object.position_m.y() = uy(object_rng_);
    object.heading_rad = heading(object_rng_);
    object.speed_mps = speed(object_rng_);
  }
}

GlobalMap Simulator::global_map() const {
  GlobalMap map = world_.global_map;
  map.stamp = StampedSeq{run_id_, 0, 0, 0};
  return map;
}

RunInfo Simulator::run_info(bool finished) const {
  return MakeRunInfo(scenario_, run_id_, {RobotRun{robot(), viewpoint_count()}}, finished);
}

std::map<int, Eigen::Vector2d> Simulator::world_landmarks() const {
  std::map<int, Eigen::Vector2d> out;
  for (const auto& l : world_.landmarks) out[static_cast<int>(l.id)] = l.position_m;
  return out;
}

std::string Simulator::Describe() const {
  return "world: " + std::to_string(world_.landmarks.size()) + " landmarks (" +
         std::to_string(world_.changed_count) +
         " changed), global map: " + std::to_string(world_.global_map.landmarks.size()) +
         " landmarks, " + std::to_string(objects_.size()) + " moving objects";
}

Viewpoint Simulator::Next() {
  const std::uint64_t k = next_++;
  MoveObjects(dt_s_);
  const auto stamp_ns =
      static_cast<std::int64_t>(std::llround(static_cast<double>(k) * dt_s_ * 1e9));
  const StampedSeq stamp{run_id_, k, stamp_ns, robot()};

  Viewpoint viewpoint;
  viewpoint.odometry = MeasureOdometry(poses_[k - 1], poses_[k]);
  viewpoint.odometry.stamp = stamp;
  sensing_ = k;
  SenseAt(poses_[k], &viewpoint.scan, &viewpoint.truth);
  sensing_ = 0;
  viewpoint.scan.stamp = stamp;
  viewpoint.truth.stamp = stamp;
  return viewpoint;
}

OdometryStep Simulator::MeasureOdometry(const Pose2& from, const Pose2& to) {
  const auto& config = scenario_.odometry();
  const Pose2 truth = from.Inverse() * to;
  const double d = truth.translation().norm();
  const double dtheta = truth.theta();
  std::normal_distribution<double> unit(0.0, 1.0);
  const double sigma_t = config.translation_sigma_ratio() * d;
  const double sigma_r = std::sqrt(std::pow(config.rotation_sigma_ratio() * std::abs(dtheta), 2) +
                                   std::pow(config.heading_sigma_rad_per_sqrt_m(), 2) * d);
  const double scale = 1.0 + config.translation_sigma_ratio() * unit(odometry_rng_);
  const double measured_theta =
      dtheta + config.heading_bias_rad_per_m() * d + sigma_r * unit(odometry_rng_);

  OdometryStep step;
  step.prev_from_current = Pose2(truth.translation() * scale, measured_theta);
  step.sigma_forward_m = sigma_t;
  step.sigma_lateral_m = 0.0;
  step.sigma_theta_rad = sigma_r;
  return step;
}

void Simulator::MoveObjects(double dt_s) {
  const double turn_sigma =
      scenario_.moving_objects().heading_sigma_rad_per_sqrt_s() * std::sqrt(dt_s);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (auto& object : objects_) {
    object.heading_rad = NormalizeAngle(object.heading_rad + turn_sigma * unit(object_rng_));
    double vx = object.speed_mps * std::cos(object.heading_rad);
    double vy = object.speed_mps * std::sin(object.heading_rad);
    bool bounced_x = false;
    bool bounced_y = false;
    object.position_m.x() = Reflect(object.position_m.x() + vx * dt_s,
                                    world_.bounds.min_x_m,
                                    world_.bounds.max_x_m,
                                    &bounced_x);
    object.position_m.y() = Reflect(object.position_m.y() + vy * dt_s,
                                    world_.bounds.min_y_m,
                                    world_.bounds.max_y_m,
                                    &bounced_y);
    if (bounced_x) vx = -vx;
    if (bounced_y) vy = -vy;
    if (bounced_x || bounced_y) object.heading_rad = std::atan2(vy, vx);
  }
}

void Simulator::SenseAt(const Pose2& robot_in_world, Scan* scan, GroundTruth* truth) {
  const auto& laser = scenario_.laser();
  const double max_range = laser.max_range_m();
  const double bearing_sigma = laser.bearing_sigma_deg() * kDegToRad;
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> detect(0.0, 1.0);

  struct Sensed {
    RangeBearing measured;
    TrueReturn truth;
  };
  std::vector<Sensed> sensed;
  auto sense = [&](const Eigen::Vector2d& point, const TrueReturn& origin) {
    const Eigen::Vector2d delta = point - robot_in_world.translation();
    const double range = delta.norm();
    if (range > max_range) return;
    const double bearing = std::atan2(delta.y(), delta.x()) - robot_in_world.theta();
    if (!InFieldOfView(laser, bearing)) return;
    // Missed detections: drawn only when the scenario gives a detection probability, so that
    // a laser that sees every landmark in view draws exactly the noise it always did.
    if (laser.detection_probability_size() > 0 &&
        detect(laser_rng_) >= DetectionProbability(laser, range)) {
      return;
    }
    const double noisy_range = range + laser.range_sigma_m() * unit(laser_rng_);
    const double noisy_bearing = NormalizeAngle(bearing + bearing_sigma * unit(laser_rng_));
    // A return closer than the noise can place it: the laser reports nothing sensible, drop it.
    if (noisy_range <= 0.0) return;
    sensed.push_back(Sensed{RangeBearing{noisy_range, noisy_bearing}, origin});
  };

  landmark_index_->RadiusSearch(robot_in_world.translation(), max_range, &scratch_indices_);
  // The k-d tree returns matches in tree order; sort by id so that noise draws are reproducible.
  std::sort(scratch_indices_.begin(), scratch_indices_.end());
  for (const std::size_t i : scratch_indices_) {
    const auto& landmark = world_.landmarks[i];
    sense(landmark.position_m, TrueReturn{landmark.id, landmark.map_index, -1, landmark.changed});
  }
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    sense(objects_[i].position_m, TrueReturn{-1, -1, static_cast<std::int32_t>(i), false});
  }
  // The fleet's other robots, where they are at this viewpoint (all drive at one pace).
  for (std::size_t r = 0; r < others_.size(); ++r) {
    if (sensing_ == 0 || sensing_ >= others_[r].size()) continue;
    const auto id = static_cast<std::int32_t>(objects_.size() + r);
    sense(others_[r][sensing_].translation(), TrueReturn{-1, -1, id, false});
  }
  // A laser sweeps by bearing; the order must not reveal which return is a landmark.
  std::sort(sensed.begin(), sensed.end(), [](const Sensed& a, const Sensed& b) {
    return a.measured.bearing_rad < b.measured.bearing_rad;
  });

  scan->max_range_m = max_range;
  scan->returns.clear();
  truth->returns.clear();
  truth->robot_in_world = robot_in_world;
  for (const auto& s : sensed) {
    scan->returns.push_back(s.measured);
    truth->returns.push_back(s.truth);
  }
}

}  // namespace reloc::sim
