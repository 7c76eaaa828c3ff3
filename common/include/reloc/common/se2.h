#pragma once
// Rigid transforms of the plane, SE(2). A Pose2 named `a_from_b` maps coordinates in frame b to
// frame a: p_a = R(theta) p_b + t. Composition reads right to left like the names:
// a_from_c = a_from_b * b_from_c.

#include <Eigen/Core>
#include <cmath>

namespace reloc {

inline constexpr double kDegToRad = M_PI / 180.0;

// Wraps an angle to [-pi, pi).
inline double NormalizeAngle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * M_PI;
  double wrapped = std::fmod(angle_rad + M_PI, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped - M_PI;
}

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x_m, double y_m, double theta_rad)
      : translation_(x_m, y_m), theta_rad_(NormalizeAngle(theta_rad)) {}
  Pose2(const Eigen::Vector2d& translation, double theta_rad)
      : translation_(translation), theta_rad_(NormalizeAngle(theta_rad)) {}

  double x() const { return translation_.x(); }
  double y() const { return translation_.y(); }
  double theta() const { return theta_rad_; }
  const Eigen::Vector2d& translation() const { return translation_; }
  // Every component a finite number (a NaN or infinite heading stays non-finite once wrapped).
  bool IsFinite() const {
    return std::isfinite(translation_.x()) && std::isfinite(translation_.y()) &&
           std::isfinite(theta_rad_);
  }

  Eigen::Matrix2d Rotation() const {
    const double c = std::cos(theta_rad_);
    const double s = std::sin(theta_rad_);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    return r;
  }

  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const {
    return Rotation() * point + translation_;
  }
  Pose2 operator*(const Pose2& other) const {
    return Pose2(Rotation() * other.translation_ + translation_, theta_rad_ + other.theta_rad_);
  }
  Pose2 Inverse() const { return Pose2(-(Rotation().transpose() * translation_), -theta_rad_); }

 private:
  Eigen::Vector2d translation_ = Eigen::Vector2d::Zero();
  double theta_rad_ = 0.0;
};

// An axis-aligned rectangle, closed on all sides.
struct Box2 {
  double min_x_m = 0.0;
  double min_y_m = 0.0;
  double max_x_m = 0.0;
  double max_y_m = 0.0;

  bool Contains(const Eigen::Vector2d& p) const {
    return p.x() >= min_x_m && p.x() <= max_x_m && p.y() >= min_y_m && p.y() <= max_y_m;
  }
  bool Contains(const Box2& other) const {
    return other.min_x_m >= min_x_m && other.max_x_m <= max_x_m && other.min_y_m >= min_y_m &&
           other.max_y_m <= max_y_m;
  }
  double Width() const { return max_x_m - min_x_m; }
  double Height() const { return max_y_m - min_y_m; }
  double Area() const { return Width() * Height(); }
};

}  // namespace reloc
