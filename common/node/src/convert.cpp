#include "reloc/node/convert.h"

namespace reloc {

msg::Header ToIdl(const StampedSeq& stamp) {
  msg::Header header;
  header.run_id(stamp.run_id);
  header.robot(stamp.robot);
  header.seq(stamp.seq);
  header.stamp_ns(stamp.stamp_ns);
  return header;
}

StampedSeq FromIdl(const msg::Header& header) {
  return StampedSeq{header.run_id(), header.seq(), header.stamp_ns(), header.robot()};
}

msg::Pose2 ToIdl(const Pose2& pose) {
  msg::Pose2 out;
  out.x_m(pose.x());
  out.y_m(pose.y());
  out.theta_rad(pose.theta());
  return out;
}

Pose2 FromIdl(const msg::Pose2& pose) { return Pose2(pose.x_m(), pose.y_m(), pose.theta_rad()); }

msg::Odometry ToIdl(const OdometryStep& odometry) {
  msg::Odometry out;
  out.header(ToIdl(odometry.stamp));
  out.dx_m(odometry.prev_from_current.x());
  out.dy_m(odometry.prev_from_current.y());
  out.dtheta_rad(odometry.prev_from_current.theta());
  out.sigma_forward_m(odometry.sigma_forward_m);
  out.sigma_lateral_m(odometry.sigma_lateral_m);
  out.sigma_theta_rad(odometry.sigma_theta_rad);
  return out;
}

OdometryStep FromIdl(const msg::Odometry& odometry) {
  OdometryStep out;
  out.stamp = FromIdl(odometry.header());
  out.prev_from_current = Pose2(odometry.dx_m(), odometry.dy_m(), odometry.dtheta_rad());
  out.sigma_forward_m = odometry.sigma_forward_m();
  out.sigma_lateral_m = odometry.sigma_lateral_m();
  out.sigma_theta_rad = odometry.sigma_theta_rad();
  return out;
}

namespace {

std::vector<msg::RangeBearing> ReturnsToIdl(const std::vector<RangeBearing>& returns) {
  std::vector<msg::RangeBearing> out(returns.size());
  for (std::size_t i = 0; i < returns.size(); ++i) {
    out[i].range_m(returns[i].range_m);
    out[i].bearing_rad(returns[i].bearing_rad);
  }
  return out;
}

std::vector<RangeBearing> ReturnsFromIdl(const std::vector<msg::RangeBearing>& returns) {
  std::vector<RangeBearing> out(returns.size());
  for (std::size_t i = 0; i < returns.size(); ++i) {
    out[i] = RangeBearing{returns[i].range_m(), returns[i].bearing_rad()};
  }
  return out;
}

}  // namespace

msg::Scan ToIdl(const Scan& scan) {
  msg::Scan out;
  out.header(ToIdl(scan.stamp));
  out.max_range_m(scan.max_range_m);
  out.returns(ReturnsToIdl(scan.returns));
  return out;
}

Scan FromIdl(const msg::Scan& scan) {
  return Scan{FromIdl(scan.header()), scan.max_range_m(), ReturnsFromIdl(scan.returns())};
}

msg::Features ToIdl(const Features& features) {
  msg::Features out;
  out.header(ToIdl(features.stamp));
  out.max_range_m(features.max_range_m);
  out.returns(ReturnsToIdl(features.returns));
  out.scan_indices(features.scan_indices);
  return out;
}

Features FromIdl(const msg::Features& features) {
  return Features{FromIdl(features.header()),
                  features.max_range_m(),
                  ReturnsFromIdl(features.returns()),
                  features.scan_indices()};
}

msg::LocalMap ToIdl(const LocalMap& map) {
  msg::LocalMap out;
  out.header(ToIdl(map.stamp));
  out.map_id(map.map_id);
  out.robot_in_local(ToIdl(map.robot_in_local));
  out.features().resize(map.features.size());
  for (std::size_t i = 0; i < map.features.size(); ++i) {
    auto& f = out.features()[i];
    f.id(map.features[i].id);
    f.x_m(map.features[i].position_m.x());
    f.y_m(map.features[i].position_m.y());
    f.first_seq(map.features[i].first_seq);
  }
  out.observed_ids(map.observed_ids);
  return out;
}

msg::LocalMap ToIdl(const LocalMap& map, const LocalMapDelta& delta) {
  msg::LocalMap out = ToIdl(map);
  out.delta(delta.delta);
  out.base_seq(delta.base_seq);
  out.removed_ids(delta.removed_ids);
  out.feature_count(delta.feature_count);
  return out;
}

LocalMapDelta DeltaOf(const msg::LocalMap& map) {
  LocalMapDelta out;
  out.delta = map.delta();
  out.base_seq = map.base_seq();
  out.removed_ids = map.removed_ids();
  out.feature_count = map.feature_count();
  return out;
}

LocalMap FromIdl(const msg::LocalMap& map) {
  LocalMap out;
  out.stamp = FromIdl(map.header());
  out.map_id = map.map_id();
  out.robot_in_local = FromIdl(map.robot_in_local());
  out.features.reserve(map.features().size());
  for (const auto& f : map.features()) {
    out.features.push_back(
        LocalMapFeature{f.id(), Eigen::Vector2d(f.x_m(), f.y_m()), f.first_seq()});
  }
  out.observed_ids = map.observed_ids();
  return out;
}

msg::GroundTruth ToIdl(const GroundTruth& truth) {
  msg::GroundTruth out;
  out.header(ToIdl(truth.stamp));
  out.robot_in_world(ToIdl(truth.robot_in_world));
  out.returns().resize(truth.returns.size());
  for (std::size_t i = 0; i < truth.returns.size(); ++i) {
    auto& r = out.returns()[i];
    r.landmark_id(truth.returns[i].landmark_id);
    r.map_index(truth.returns[i].map_index);
    r.object_id(truth.returns[i].object_id);
    r.changed(truth.returns[i].changed);
  }
  return out;
}

GroundTruth FromIdl(const msg::GroundTruth& truth) {
  GroundTruth out;
  out.stamp = FromIdl(truth.header());
  out.robot_in_world = FromIdl(truth.robot_in_world());
  out.returns.resize(truth.returns().size());
  for (std::size_t i = 0; i < truth.returns().size(); ++i) {
    const auto& r = truth.returns()[i];
    out.returns[i] = TrueReturn{r.landmark_id(), r.map_index(), r.object_id(), r.changed()};
  }
  return out;
}

msg::GlobalMap ToIdl(const GlobalMap& map) {
  msg::GlobalMap out;
  out.header(ToIdl(map.stamp));
  out.mapped_area().min_x_m(map.mapped_area.min_x_m);
  out.mapped_area().min_y_m(map.mapped_area.min_y_m);
  out.mapped_area().max_x_m(map.mapped_area.max_x_m);
  out.mapped_area().max_y_m(map.mapped_area.max_y_m);
  out.landmarks().resize(map.landmarks.size());
  for (std::size_t i = 0; i < map.landmarks.size(); ++i) {
    out.landmarks()[i].x_m(map.landmarks[i].x());
    out.landmarks()[i].y_m(map.landmarks[i].y());
  }
  return out;
}

GlobalMap FromIdl(const msg::GlobalMap& map) {
  GlobalMap out;
  out.stamp = FromIdl(map.header());
  const auto& area = map.mapped_area();
  out.mapped_area = Box2{area.min_x_m(), area.min_y_m(), area.max_x_m(), area.max_y_m()};
  out.landmarks.reserve(map.landmarks().size());
  for (const auto& p : map.landmarks()) out.landmarks.emplace_back(p.x_m(), p.y_m());
  return out;
}

msg::RunInfo ToIdl(const RunInfo& info) {
  msg::RunInfo out;
  out.header(ToIdl(info.stamp));
  out.scenario_name(info.scenario_name);
  out.seed(info.seed);
  out.change_ratio(info.change_ratio);
  out.viewpoint_count(info.viewpoint_count);
  out.robots().reserve(info.robots.size());
  for (const auto& robot : info.robots) {
    msg::RobotRun r;
    r.robot(robot.robot);
    r.viewpoint_count(robot.viewpoint_count);
    out.robots().push_back(r);
  }
  out.mode(info.mode);
  out.finished(info.finished);
  return out;
}

RunInfo FromIdl(const msg::RunInfo& info) {
  RunInfo out;
  out.stamp = FromIdl(info.header());
  out.scenario_name = info.scenario_name();
  out.seed = info.seed();
  out.change_ratio = info.change_ratio();
  out.viewpoint_count = info.viewpoint_count();
  out.robots.reserve(info.robots().size());
  for (const auto& robot : info.robots()) {
    out.robots.push_back(RobotRun{robot.robot(), robot.viewpoint_count()});
  }
  out.mode = info.mode();
  out.finished = info.finished();
  return out;
}

msg::Estimate ToIdl(const Estimate& e, const std::string& scheme) {
  msg::Estimate out;
  out.scheme(scheme);
  out.header(ToIdl(e.stamp));
  out.state(static_cast<msg::RelocationState>(static_cast<std::uint8_t>(e.state)));
  out.valid(e.valid);
  out.global_from_local(ToIdl(e.global_from_local));
  out.raw_global_from_local(ToIdl(e.raw_global_from_local));
  out.robot_in_global(ToIdl(e.robot_in_global));
  out.best_ratio(e.best_ratio);
  out.best_preference(e.best_preference);
  out.false_alarms(e.false_alarms);
  out.best_inliers(e.best_inliers);
  out.best_scorings(e.best_scorings);
  out.refined_inliers(e.refined_inliers);
  out.best_id(e.best_id);
  out.hypotheses(static_cast<std::uint32_t>(e.hypotheses));
  out.features(static_cast<std::uint32_t>(e.features));
  out.new_features(static_cast<std::uint32_t>(e.new_features));
  out.queued_features(static_cast<std::uint32_t>(e.queued_features));
  out.new_hypotheses(static_cast<std::uint32_t>(e.new_hypotheses));
  out.pairs_scored(static_cast<std::uint32_t>(e.pairs_scored));
  out.generation_ms(e.generation_ms);
  out.compute_ms(e.compute_ms);
  out.group_sizes(e.group_sizes);
  out.group_draws(e.group_draws);
  return out;
}

Estimate FromIdl(const msg::Estimate& m) {
  Estimate e;
  e.stamp = FromIdl(m.header());
  e.state = static_cast<RelocationState>(static_cast<std::uint8_t>(m.state()));
  e.valid = m.valid();
  e.global_from_local = FromIdl(m.global_from_local());
  e.raw_global_from_local = FromIdl(m.raw_global_from_local());
  e.robot_in_global = FromIdl(m.robot_in_global());
  e.best_ratio = m.best_ratio();
  e.best_preference = m.best_preference();
  e.false_alarms = m.false_alarms();
  e.best_inliers = m.best_inliers();
  e.best_scorings = m.best_scorings();
  e.refined_inliers = m.refined_inliers();
  e.best_id = m.best_id();
  e.hypotheses = m.hypotheses();
  e.features = m.features();
  e.new_features = m.new_features();
  e.queued_features = m.queued_features();
  e.new_hypotheses = m.new_hypotheses();
  e.pairs_scored = m.pairs_scored();
  e.generation_ms = m.generation_ms();
  e.compute_ms = m.compute_ms();
  e.group_sizes = m.group_sizes();
  e.group_draws = m.group_draws();
  return e;
}

}  // namespace reloc
