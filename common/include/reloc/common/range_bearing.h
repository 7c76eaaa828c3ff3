#pragma once
// The range-bearing measurement model of a 2-D landmark m seen from a robot pose x = (x, y,
// theta): h(x, m) = (|m - t|, atan2(m - t) - theta), with its Jacobians. The SEIF's update, its
// data association and the batch reference all linearize with this one function.

#include <Eigen/Core>
#include <cmath>

#include "reloc/common/se2.h"
#include "reloc/common/types.h"

namespace reloc {

struct RangeBearingModel {
  Eigen::Vector2d predicted;            // (range_m, bearing_rad), bearing not wrapped
  Eigen::Matrix<double, 2, 3> h_robot;  // dh / dx
  Eigen::Matrix2d h_landmark;           // dh / dm
  double range_m = 0.0;
};

// False when the landmark is on the robot (the bearing is undefined there).
inline bool LinearizeRangeBearing(const Eigen::Vector3d& robot,
                                  const Eigen::Vector2d& landmark,
                                  RangeBearingModel* model) {
  const Eigen::Vector2d d = landmark - robot.head<2>();
  const double q2 = d.squaredNorm();
  if (!(q2 > 1e-12)) return false;
  const double r = std::sqrt(q2);
  model->range_m = r;
  model->predicted = Eigen::Vector2d(r, std::atan2(d.y(), d.x()) - robot(2));
  model->h_robot << -d.x() / r, -d.y() / r, 0.0, d.y() / q2, -d.x() / q2, -1.0;
  model->h_landmark << d.x() / r, d.y() / r, -d.y() / q2, d.x() / q2;
  return true;
}

// z - h, with the bearing difference wrapped to [-pi, pi).
inline Eigen::Vector2d RangeBearingInnovation(const RangeBearing& z, const RangeBearingModel& m) {
  return Eigen::Vector2d(z.range_m - m.predicted(0),
                         NormalizeAngle(z.bearing_rad - m.predicted(1)));
}

}  // namespace reloc
