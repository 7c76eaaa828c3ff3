#pragma once
// A static 2-D point set with radius and nearest-neighbour queries, over nanoflann's k-d tree.
// Built once (a world's landmarks, a global map); queries are read-only and thread-safe.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

namespace reloc {

class PointIndex2d {
 public:
  explicit PointIndex2d(std::vector<Eigen::Vector2d> points);
  ~PointIndex2d();
  PointIndex2d(const PointIndex2d&) = delete;
  PointIndex2d& operator=(const PointIndex2d&) = delete;

  // Indices of all points within `radius_m` of `center` (inclusive), in no particular order.
  void RadiusSearch(const Eigen::Vector2d& center,
                    double radius_m,
                    std::vector<std::size_t>* indices) const;

  // Index of the point nearest to `center`, and its squared distance; false when empty.
  bool Nearest(const Eigen::Vector2d& center, std::size_t* index, double* squared_distance) const;

  // Indices of the (at most) k points nearest to `center`, nearest first.
  void KNearest(const Eigen::Vector2d& center,
                std::size_t k,
                std::vector<std::size_t>* indices) const;

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

 private:
  struct Tree;
  std::vector<Eigen::Vector2d> points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace reloc
