// The scenario's validation (scenario.h: ValidateScenario, CheckScenario): every field's range
// and the sections' consistency, each problem naming its field path.
#include <cmath>
#include <sstream>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"

namespace reloc {
namespace {

// Accumulates validation messages, each naming the field path.
class Problems {
 public:
  void Require(bool ok, const std::string& field, const std::string& what) {
    if (!ok) messages_.push_back(field + ": " + what);
  }
  void Finite(double value, const std::string& field) {
    Require(std::isfinite(value), field, "must be a finite number");
  }
  // lo <= value <= hi (hi_open: value < hi).
  void InRange(double value,
               double lo,
               double hi,
               bool hi_open,
               const std::string& field,
               const std::string& range_text) {
    const bool ok = std::isfinite(value) && value >= lo && (hi_open ? value < hi : value <= hi);
    std::ostringstream what;
    what << "is " << value << ", allowed " << range_text;
    Require(ok, field, what.str());
  }
  void NonNegative(double value, const std::string& field) {
    InRange(value, 0.0, INFINITY, false, field, "[0, inf)");
  }
  void Positive(double value, const std::string& field) {
    const bool ok = std::isfinite(value) && value > 0.0;
    std::ostringstream what;
    what << "is " << value << ", allowed (0, inf)";
    Require(ok, field, what.str());
  }
  void Box(const config::Box& box, const std::string& field) {
    Finite(box.min_x_m(), field + ".min_x_m");
    Finite(box.min_y_m(), field + ".min_y_m");
    Finite(box.max_x_m(), field + ".max_x_m");
    Finite(box.max_y_m(), field + ".max_y_m");
    Require(box.min_x_m() < box.max_x_m(), field, "min_x_m must be less than max_x_m");
    Require(box.min_y_m() < box.max_y_m(), field, "min_y_m must be less than max_y_m");
  }
  std::vector<std::string> Take() { return std::move(messages_); }

 private:
  std::vector<std::string> messages_;
};

bool BoxContains(const config::Box& outer, const config::Box& inner) {
  return inner.min_x_m() >= outer.min_x_m() && inner.max_x_m() <= outer.max_x_m() &&
         inner.min_y_m() >= outer.min_y_m() && inner.max_y_m() <= outer.max_y_m();
}

bool BoxContains(const config::Box& box, const config::Vec2& p) {
  return p.x_m() >= box.min_x_m() && p.x_m() <= box.max_x_m() && p.y_m() >= box.min_y_m() &&
         p.y_m() <= box.max_y_m();
}

}  // namespace

std::vector<std::string> ValidateScenario(const config::Scenario& s) {
  Problems p;
  p.Require(!s.name().empty(), "name", "required (a short identifier of the scenario)");

  p.InRange(s.change().ratio(), 0.0, 1.0, true, "change.ratio", "[0, 1)");
  if (s.has_dataset()) {
    // A dataset replaces the world and the path (services/dataset-player).
    const auto& d = s.dataset();
    p.Require(!d.directory().empty(), "dataset.directory", "required");
    p.Require(d.robot() >= 1 && d.robot() <= 5,
              "dataset.robot",
              "is " + std::to_string(d.robot()) + ", MR.CLAM has robots 1 to 5");
    for (int i = 0; i < d.robots_size(); ++i) {
      const auto robot = d.robots(i);
      p.Require(robot >= 1 && robot <= 5,
                "dataset.robots",
                "holds " + std::to_string(robot) + ", MR.CLAM has robots 1 to 5");
      for (int j = 0; j < i; ++j) {
        p.Require(d.robots(j) != robot,
                  "dataset.robots",
                  "holds robot " + std::to_string(robot) + " twice");
      }
    }
    p.NonNegative(d.start_s(), "dataset.start_s");
    p.NonNegative(d.duration_s(), "dataset.duration_s");
    p.InRange(d.frame_tolerance_s(), 0.0, 1.0, false, "dataset.frame_tolerance_s", "[0, 1] s");
    p.NonNegative(d.min_period_s(), "dataset.min_period_s");
    p.NonNegative(d.min_travel_m(), "dataset.min_travel_m");
    p.NonNegative(d.map_margin_m(), "dataset.map_margin_m");
    if (s.has_mapped_area()) p.Box(s.mapped_area(), "mapped_area");
    p.Require(
        !s.has_fleet(), "fleet", "is the simulation's: a dataset's robots are dataset.robots");
  } else {
    p.Require(s.world().has_bounds(), "world.bounds", "required");
    p.Box(s.world().bounds(), "world.bounds");
    p.Require(s.world().landmark_count() > 0 && s.world().landmark_count() <= 10000000,
              "world.landmark_count",
              "is " + std::to_string(s.world().landmark_count()) + ", allowed [1, 10000000]");

    p.Require(s.has_mapped_area(), "mapped_area", "required");
    p.Box(s.mapped_area(), "mapped_area");
    p.Require(BoxContains(s.world().bounds(), s.mapped_area()),
              "mapped_area",
              "must lie inside world.bounds");

    const auto& fleet = s.fleet();
    p.Require(fleet.robots() >= 1 && fleet.robots() <= 1024,
              "fleet.robots",
              "is " + std::to_string(fleet.robots()) + ", allowed [1, 1024]");
    p.Require(fleet.robot() >= 1 && fleet.robot() <= fleet.robots(),
              "fleet.robot",
              "is " + std::to_string(fleet.robot()) + ", the fleet has robots 1 to " +
                  std::to_string(fleet.robots()));
    p.Finite(fleet.offset().x_m(), "fleet.offset.x_m");
    p.Finite(fleet.offset().y_m(), "fleet.offset.y_m");
    if (fleet.robots() > 1 && fleet.robots() <= 1024) {
      const config::Path last = RobotPath(s, fleet.robots());
      p.Require(BoxContains(s.world().bounds(), last.start()) &&
                    BoxContains(s.world().bounds(), last.goal()),
                "fleet",
                "robot " + std::to_string(fleet.robots()) +
                    "'s path (shifted by offset) must lie inside world.bounds");
    }

    const auto& path = s.path();
    p.Require(path.has_start(), "path.start", "required");
    p.Require(path.has_goal(), "path.goal", "required");
    p.Require(BoxContains(s.world().bounds(), path.start()),
              "path.start",
              "must lie inside world.bounds");
    p.Require(
        BoxContains(s.world().bounds(), path.goal()), "path.goal", "must lie inside world.bounds");
    for (int i = 0; i < path.waypoints_size(); ++i) {
      p.Require(BoxContains(s.world().bounds(), path.waypoints(i)),
                "path.waypoints[" + std::to_string(i) + "]",
                "must lie inside world.bounds");
    }
    p.Positive(path.step_m(), "path.step_m");
    p.Positive(path.speed_mps(), "path.speed_mps");
    // The time between viewpoints: stamps must advance, and a tracker predicts across it.
    const double interval_s = path.step_m() / path.speed_mps();
    if (path.step_m() > 0.0 && path.speed_mps() > 0.0) {
      p.InRange(interval_s,
                1e-3,
                10.0,
                false,
                "path.step_m / path.speed_mps",
                "[0.001, 10] s between viewpoints");
    }
    if (path.step_m() > 0.0 && std::isfinite(path.step_m())) {
      const double length = PathLength(path);
      p.Require(std::isfinite(length) && length >= path.step_m(),
                "path",
                "must be at least one path.step_m long");
      p.Require(!(length / path.step_m() > 1e7), "path", "has more than 10^7 viewpoints");
      p.Require(!(length / path.speed_mps() > 1e9), "path", "takes more than 10^9 s");
    }
  }

  p.Positive(s.laser().max_range_m(), "laser.max_range_m");
  p.NonNegative(s.laser().range_sigma_m(), "laser.range_sigma_m");
  p.InRange(
      s.laser().bearing_sigma_deg(), 0.0, 180.0, false, "laser.bearing_sigma_deg", "[0, 180]");
  p.Require(s.laser().field_of_view_deg() > 0.0 && s.laser().field_of_view_deg() <= 360.0,
            "laser.field_of_view_deg",
            "must be in (0, 360]");
  for (const double pd : s.laser().detection_probability()) {
    p.InRange(pd, 0.0, 1.0, false, "laser.detection_probability", "[0, 1]");
  }

  p.NonNegative(s.odometry().translation_sigma_ratio(), "odometry.translation_sigma_ratio");
  p.NonNegative(s.odometry().rotation_sigma_ratio(), "odometry.rotation_sigma_ratio");
  p.NonNegative(s.odometry().heading_sigma_rad_per_sqrt_m(),
                "odometry.heading_sigma_rad_per_sqrt_m");
  p.Finite(s.odometry().heading_bias_rad_per_m(), "odometry.heading_bias_rad_per_m");

  const auto& objects = s.moving_objects();
  p.Require(objects.count() <= 1000000,
            "moving_objects.count",
            "is " + std::to_string(objects.count()) + ", allowed [0, 1000000]");
  p.InRange(objects.min_speed_mps(), 0.0, 100.0, false, "moving_objects.min_speed_mps", "[0, 100]");
  p.InRange(objects.max_speed_mps(), 0.0, 100.0, false, "moving_objects.max_speed_mps", "[0, 100]");
  p.Require(objects.min_speed_mps() <= objects.max_speed_mps(),
            "moving_objects",
            "min_speed_mps must not exceed max_speed_mps");
  p.NonNegative(objects.heading_sigma_rad_per_sqrt_s(),
                "moving_objects.heading_sigma_rad_per_sqrt_s");

  const auto& detector = s.detector();
  p.NonNegative(detector.speed_threshold_mps(), "detector.speed_threshold_mps");
  p.Positive(detector.moving_chi2(), "detector.moving_chi2");
  p.Positive(detector.gating_distance_m(), "detector.gating_distance_m");
  p.Positive(detector.gate_chi2(), "detector.gate_chi2");
  p.InRange(detector.track_lifetime_viewpoints(),
            0,
            1000,
            false,
            "detector.track_lifetime_viewpoints",
            "[0, 1000]");
  p.InRange(detector.min_sightings(), 1, 100, false, "detector.min_sightings", "[1, 100]");
  p.InRange(detector.confirm_span_s(), 0.0, 3600.0, false, "detector.confirm_span_s", "[0, 3600]");
  p.InRange(
      detector.track_lifetime_s(), 0.0, 3600.0, false, "detector.track_lifetime_s", "[0, 3600]");
  p.Positive(detector.initial_speed_sigma_mps(), "detector.initial_speed_sigma_mps");
  p.NonNegative(detector.accel_sigma_mps2(), "detector.accel_sigma_mps2");
  // Positive: with zero noise everywhere the trackers' covariances become singular.
  p.Positive(detector.position_floor_sigma_m(), "detector.position_floor_sigma_m");

  const auto& seif = s.seif();
  p.InRange(
      seif.max_active_landmarks(), 1, 10000, false, "seif.max_active_landmarks", "[1, 10000]");
  p.InRange(seif.recovery_landmarks_per_step(),
            0,
            1000000,
            false,
            "seif.recovery_landmarks_per_step",
            "[0, 1000000]");
  p.InRange(seif.recovery_sweeps(), 1, 100, false, "seif.recovery_sweeps", "[1, 100]");
  p.Positive(seif.min_translation_sigma_m(), "seif.min_translation_sigma_m");
  p.Positive(seif.min_rotation_sigma_rad(), "seif.min_rotation_sigma_rad");
  p.Positive(seif.start_pose_sigma(), "seif.start_pose_sigma");
  p.Positive(seif.association_chi2(), "seif.association_chi2");
  p.InRange(seif.association_window_viewpoints(),
            1,
            1000,
            false,
            "seif.association_window_viewpoints",
            "[1, 1000]");
  p.InRange(seif.provisional_sightings(), 1, 100, false, "seif.provisional_sightings", "[1, 100]");
  p.Positive(seif.provisional_distance_m(), "seif.provisional_distance_m");
  p.Positive(seif.lost_step_translation_sigma_ratio(), "seif.lost_step_translation_sigma_ratio");
  p.Positive(seif.lost_step_rotation_sigma_rad(), "seif.lost_step_rotation_sigma_rad");
  p.Require(seif.joint_probability() > 0.0 && seif.joint_probability() < 1.0,
            "seif.joint_probability",
            "must be in (0, 1)");
  p.InRange(seif.joint_node_budget(), 1, 10000000, false, "seif.joint_node_budget", "[1, 1e7]");
  p.NonNegative(seif.resolution_range_sigmas(), "seif.resolution_range_sigmas");
  p.NonNegative(seif.ambiguity_margin_chi2(), "seif.ambiguity_margin_chi2");
  p.NonNegative(seif.confirm_span_s(), "seif.confirm_span_s");
  p.NonNegative(seif.publish_travel_m(), "seif.publish_travel_m");
  p.NonNegative(seif.localize_confirm_s(), "seif.localize_confirm_s");
  p.NonNegative(seif.rigidity_speed_mps(), "seif.rigidity_speed_mps");
  p.Positive(seif.rigidity_z(), "seif.rigidity_z");
  p.Positive(seif.rigidity_gap_s(), "seif.rigidity_gap_s");
  p.NonNegative(seif.drift_speed_mps(), "seif.drift_speed_mps");
  p.Positive(seif.drift_chi2(), "seif.drift_chi2");

  const auto& reloc = s.relocator();
  p.InRange(reloc.pairs_per_viewpoint(),
            1,
            100000000,
            false,
            "relocator.pairs_per_viewpoint",
            "[1, 1e8]");
  p.NonNegative(reloc.time_budget_ms(), "relocator.time_budget_ms");
  p.InRange(reloc.preference_groups(), 1, 64, false, "relocator.preference_groups", "[1, 64]");
  p.InRange(
      reloc.preemption_exponent(), 0.0, 16.0, false, "relocator.preemption_exponent", "[0, 16]");
  p.Positive(reloc.wilson_z(), "relocator.wilson_z");
  p.Positive(reloc.inlier_radius_m(), "relocator.inlier_radius_m");
  p.InRange(
      reloc.triples_per_feature(), 1, 1000, false, "relocator.triples_per_feature", "[1, 1000]");
  p.Positive(reloc.triangle_tolerance_m(), "relocator.triangle_tolerance_m");
  p.Positive(reloc.min_triangle_side_m(), "relocator.min_triangle_side_m");
  p.Positive(reloc.max_triangle_side_m(), "relocator.max_triangle_side_m");
  p.Require(reloc.max_triangle_side_m() > reloc.min_triangle_side_m(),
            "relocator.max_triangle_side_m",
            "must exceed relocator.min_triangle_side_m");
  p.InRange(reloc.max_new_features_per_viewpoint(),
            1,
            100000,
            false,
            "relocator.max_new_features_per_viewpoint",
            "[1, 1e5]");
  p.Positive(reloc.relocated_max_false_alarms(), "relocator.relocated_max_false_alarms");
  p.NonNegative(reloc.follow_tolerance_m(), "relocator.follow_tolerance_m");
  p.NonNegative(reloc.regenerate_moved_m(), "relocator.regenerate_moved_m");
  p.InRange(reloc.verify_features(),
            0,
            16,  // IncrementalRansac::kMaxVerifyFeatures
            false,
            "relocator.verify_features",
            "[0, 16]");
  p.InRange(reloc.final_candidates(), 0, 1000, false, "relocator.final_candidates", "[0, 1000]");
  p.NonNegative(reloc.final_radius_m(), "relocator.final_radius_m");
  p.Require(reloc.final_radius_m() <= reloc.inlier_radius_m(),
            "relocator.final_radius_m",
            "must not exceed relocator.inlier_radius_m");
  p.Require(!reloc.hold_answer() || reloc.final_candidates() > 1,
            "relocator.hold_answer",
            "needs relocator.final_candidates > 1 (the held answer is weighed against the chosen "
            "finalist)");
  if (reloc.verify_features() > 0) {
    p.InRange(reloc.verify_min_inliers(),
              1,
              reloc.verify_features(),
              false,
              "relocator.verify_min_inliers",
              "[1, relocator.verify_features]");
  }

  const auto& timing = s.timing();
  if (timing.mode() == config::Timing::REALTIME) p.Positive(timing.rate_hz(), "timing.rate_hz");
  p.Positive(timing.lockstep_warn_after_s(), "timing.lockstep_warn_after_s");
  p.Require(timing.lockstep_window() >= 1 && timing.lockstep_window() <= 32,
            "timing.lockstep_window",
            "is " + std::to_string(timing.lockstep_window()) + ", must be in [1, 32]");
  for (int i = 0; i < timing.lockstep_consumers_size(); ++i) {
    p.Require(!timing.lockstep_consumers(i).empty(),
              "timing.lockstep_consumers[" + std::to_string(i) + "]",
              "must not be empty");
  }
  return p.Take();
}

void CheckScenario(const config::Scenario& scenario, const std::string& source_name) {
  const auto problems = ValidateScenario(scenario);
  if (problems.empty()) return;
  std::string message = source_name + ": invalid scenario:";
  for (const auto& problem : problems) message += "\n  " + problem;
  throw ConfigError(message);
}

}  // namespace reloc
