#include "reloc/common/scenario.h"

#include <algorithm>
#include <cmath>

#include "reloc/common/text_proto.h"

namespace reloc {
namespace {

constexpr std::size_t kMaxScenarioBytes = 16u << 20;

}  // namespace

config::Scenario ParseScenarioText(const std::string& text, const std::string& source_name) {
  config::Scenario scenario;
  ParseTextProto(text, source_name, "scenario", &scenario);
  return scenario;
}

config::Scenario ReadScenarioFile(const std::string& path) {
  return ParseScenarioText(ReadTextFile(path, "scenario", kMaxScenarioBytes), path);
}

config::Scenario LoadScenario(const std::string& path) {
  config::Scenario scenario = ReadScenarioFile(path);
  CheckScenario(scenario, path);
  return scenario;
}

double PathLength(const config::Path& path) {
  double length = 0.0;
  config::Vec2 previous = path.start();
  auto add = [&](const config::Vec2& next) {
    length += std::hypot(next.x_m() - previous.x_m(), next.y_m() - previous.y_m());
    previous = next;
  };
  for (const auto& waypoint : path.waypoints()) add(waypoint);
  add(path.goal());
  return length;
}

std::uint32_t ViewpointCount(const config::Path& path) {
  // A small tolerance so that 200 m / 0.5 m gives 400, not 399, under rounding.
  return static_cast<std::uint32_t>(std::floor(PathLength(path) / path.step_m() + 1e-9));
}

std::string TimingModeName(config::Timing::Mode mode) {
  switch (mode) {
    case config::Timing::LOCKSTEP:
      return "lockstep";
    case config::Timing::REALTIME:
      return "realtime";
    case config::Timing::FREE:
      return "free";
  }
  return "unknown";
}

config::Vec2 FleetOffset(const config::Scenario& scenario) {
  config::Vec2 offset;
  offset.set_x_m(scenario.fleet().offset().has_x_m() || scenario.fleet().offset().has_y_m()
                     ? scenario.fleet().offset().x_m()
                     : 6.0);
  offset.set_y_m(scenario.fleet().offset().y_m());
  return offset;
}

config::Path RobotPath(const config::Scenario& scenario, std::uint32_t robot) {
  config::Path path = scenario.path();
  const config::Vec2 offset = FleetOffset(scenario);
  const double k = robot >= 1 ? static_cast<double>(robot - 1) : 0.0;
  const auto shift = [&](config::Vec2* p) {
    p->set_x_m(p->x_m() + k * offset.x_m());
    p->set_y_m(p->y_m() + k * offset.y_m());
  };
  shift(path.mutable_start());
  shift(path.mutable_goal());
  for (auto& w : *path.mutable_waypoints()) shift(&w);
  return path;
}

RunInfo MakeRunInfo(const config::Scenario& scenario,
                    std::uint64_t run_id,
                    std::vector<RobotRun> robots,
                    bool finished) {
  RunInfo info;
  info.stamp = StampedSeq{run_id, 0, 0, 0};
  info.scenario_name = scenario.name();
  info.seed = scenario.seed();
  info.change_ratio = scenario.change().ratio();
  std::sort(robots.begin(), robots.end(), [](const RobotRun& a, const RobotRun& b) {
    return a.robot < b.robot;
  });
  for (const auto& robot : robots) info.viewpoint_count += robot.viewpoint_count;
  info.robots = std::move(robots);
  info.mode = TimingModeName(scenario.timing().mode());
  info.finished = finished;
  return info;
}

}  // namespace reloc
