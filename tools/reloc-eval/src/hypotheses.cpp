#include "hypotheses.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace reloc::evaluation {

std::string HypothesesCsvHeader() {
  return "scheme,seq,hypothesis,chosen,x_m,y_m,theta_rad,inliers,scorings,preference,"
         "robot_error_m,heading_error_rad,matched,matched_refined_final";
}

std::string HypothesisRows(const std::string& prefix,
                           const std::string& scheme,
                           std::uint64_t seq,
                           const relocator::IncrementalRansac& relocator,
                           std::int64_t chosen,
                           const Pose2& robot_in_local,
                           const Pose2& true_robot_in_world) {
  const auto& options = relocator.options();
  const double final_radius =
      options.final_radius_m() > 0.0 ? options.final_radius_m() : options.inlier_radius_m();
  std::ostringstream rows;
  rows << std::setprecision(10);
  for (std::size_t k = 0; k < relocator.hypothesis_count(); ++k) {
    const auto h = relocator.hypothesis(k);
    const Pose2 robot = h.global_from_local * robot_in_local;
    std::uint32_t fitted = 0;
    const Pose2 refined = relocator.Refine(h.global_from_local, &fitted);
    rows << prefix << scheme << ',' << seq << ',' << k << ','
         << (static_cast<std::int64_t>(k) == chosen ? 1 : 0) << ',' << h.global_from_local.x()
         << ',' << h.global_from_local.y() << ',' << h.global_from_local.theta() << ',' << h.inliers
         << ',' << h.scorings << ',' << h.preference << ','
         << (robot.translation() - true_robot_in_world.translation()).norm() << ','
         << std::abs(NormalizeAngle(robot.theta() - true_robot_in_world.theta())) << ','
         << relocator.CountWithin(h.global_from_local, options.inlier_radius_m()) << ','
         << relocator.CountWithin(refined, final_radius) << '\n';
  }
  return rows.str();
}

}  // namespace reloc::evaluation
