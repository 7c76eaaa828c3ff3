#pragma once
// A batch least-squares reference for the SEIF (full SLAM by Gauss-Newton over every pose and
// landmark, on the same odometry, features and data association): what a filter could at best
// reach with these measurements. Evaluation only.

#include <Eigen/Core>
#include <vector>

#include "reloc/common/types.h"

namespace reloc::eval {

struct Observation {
  std::size_t pose;  // index of the viewpoint's pose (1-based: pose 0 is the fixed start)
  int landmark;
  RangeBearing z;
};

struct BatchProblem {
  std::vector<OdometryStep> odometry;  // odometry[i] takes pose i to pose i+1
  std::vector<Observation> observations;
  std::vector<Eigen::Vector2d> landmarks;  // initial guesses (e.g. the SEIF's)
  std::vector<Pose2> poses;  // initial guesses 0..n (e.g. the SEIF's); empty: dead reckoning
  double range_sigma_m = 0.01;
  double bearing_sigma_rad = 0.0087;
  double min_translation_sigma_m = 0.001;
  double min_rotation_sigma_rad = 0.0005;
};

struct BatchSolution {
  std::vector<Pose2> poses;  // 0..n, pose 0 the start
  std::vector<Eigen::Vector2d> landmarks;
  int iterations = 0;
  bool converged = false;  // the last step was below 1e-6 (false also when the solve failed)
};

BatchSolution SolveBatch(const BatchProblem& problem, int max_iterations = 15);

}  // namespace reloc::eval
